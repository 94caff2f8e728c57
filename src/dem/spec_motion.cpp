// Study keys of prescribed wall motion: programmes and time tables (see spec_motion.hpp).
#include "dem/spec_motion.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "tdk/core/error.hpp"
#include "tdk/io/csv.hpp"

namespace tdk::dem {
namespace {

Eigen::Vector3d eig3(const std::vector<double>& v) {
  return v.size() == 3 ? Eigen::Vector3d(v[0], v[1], v[2]) : Eigen::Vector3d::Zero();
}

// One column of a motion-table CSV in whichever of its units the header names; empty (zeros) when
// the column is optional and absent.
std::vector<double> csv_column(const io::CsvData& d, const std::string& stem, const std::vector<Unit>& allowed,
                               bool required) {
  for (const Unit& u : allowed) {
    const std::string name = stem + "_" + std::string(u.suffix);
    if (!d.has_column(name)) continue;
    std::vector<double> v = d.numbers(name);
    for (double& x : v) x *= u.to_si;
    return v;
  }
  if (required) {
    std::string names;
    for (const Unit& u : allowed) names += (names.empty() ? "" : " or ") + stem + "_" + std::string(u.suffix);
    std::string have;
    for (const auto& h : d.header) have += (have.empty() ? "" : ", ") + h;
    throw InputError(Problem{d.file, 1, 0, "", fmt::format("no column {} (the header has: {})", names, have),
                             "name each column with its unit, e.g. t_s,x_mm,y_mm,z_mm,angle_deg"});
  }
  return std::vector<double>(d.row_count(), 0.0);
}

std::vector<MotionRow> rows_of(const std::vector<double>& t, const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& z, const std::vector<double>& a) {
  std::vector<MotionRow> rows(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) rows[k] = {t[k], Eigen::Vector3d(x[k], y[k], z[k]), a[k]};
  return rows;
}

}  // namespace

std::optional<PrescribedMotion> parse_prescribed_motion(io::Section& s, const Eigen::Vector3d& pivot,
                                                        const std::filesystem::path& base) {
  std::vector<io::Section> segs = s.sections("segment");
  const bool inline_table = s.has("motion_table"), file_table = s.has("motion_table_file");
  const int given = (segs.empty() ? 0 : 1) + (inline_table ? 1 : 0) + (file_table ? 1 : 0);
  if (given == 0) return std::nullopt;
  if (given > 1) {
    for (const char* k : {"segment", "motion_table", "motion_table_file", "rotation_axis"}) s.accept(k);
    s.problem(file_table ? "motion_table_file" : "motion_table",
              "give one motion: a programme ([[...segment]]), an inline motion_table or a motion_table_file");
    return std::nullopt;
  }

  // --- Programme: segments of constant velocity and angular velocity ---
  if (!segs.empty()) {
    std::vector<MotionSegment> out;
    for (auto& g : segs) {
      MotionSegment m;
      m.duration = g.quantity("duration_s", units::s, std::nullopt, io::Bounds::positive());
      m.velocity = eig3(g.quantities("velocity_mm_per_s", units::mm_per_s, std::vector<double>{0, 0, 0}, {}, 3, 3));
      m.omega =
          eig3(g.quantities("angular_velocity_r_per_min", units::r_per_min, std::vector<double>{0, 0, 0}, {}, 3, 3));
      out.push_back(m);
    }
    PrescribedMotion pm = PrescribedMotion::programme(std::move(out), pivot);
    for (const auto& e : pm.validate()) s.problem("segment", e);
    return pm;
  }

  // --- Time table, inline or from a CSV ---
  const Eigen::Vector3d axis = eig3(s.numbers("rotation_axis", std::vector<double>{0, 0, 1}, {}, 3, 3));
  if (axis.norm() == 0.0) s.problem("rotation_axis", "must not be zero");
  std::vector<MotionRow> rows;
  const std::string key = inline_table ? "motion_table" : "motion_table_file";
  if (inline_table) {
    io::Section t = s.section("motion_table");
    const std::vector<double> ts = t.quantities("t_s", units::s, std::nullopt, {}, 1);
    const std::vector<double> zero(ts.size(), 0.0);
    auto col = [&](const char* k, Unit u) {
      std::vector<double> v = t.quantities(k, u, zero);
      if (v.size() != ts.size()) {
        t.problem(k, fmt::format("{} values for {} times in t_s: give one per time", v.size(), ts.size()));
        v = zero;
      }
      return v;
    };
    const auto x = col("x_mm", units::mm), y = col("y_mm", units::mm), z = col("z_mm", units::mm);
    const auto a = col("angle_deg", units::deg);
    rows = rows_of(ts, x, y, z, a);
  } else {
    std::filesystem::path f = s.string("motion_table_file");
    if (f.is_relative()) f = base / f;
    try {
      const io::CsvData d = io::read_csv(f);
      const auto t = csv_column(d, "t", {units::s, units::ms}, true);
      const auto x = csv_column(d, "x", {units::mm, units::m}, false);
      const auto y = csv_column(d, "y", {units::mm, units::m}, false);
      const auto z = csv_column(d, "z", {units::mm, units::m}, false);
      const auto a = csv_column(d, "angle", {units::deg, units::rad}, false);
      rows = rows_of(t, x, y, z, a);
      if (rows.empty()) s.problem(key, fmt::format("{}: the motion table has no rows", f.string()));
    } catch (const InputError& e) {
      for (const auto& p : e.problems()) s.problem(key, p.str());
      return std::nullopt;
    }
  }
  PrescribedMotion pm = PrescribedMotion::table(std::move(rows), axis, pivot);
  for (const auto& e : pm.validate()) s.problem(key, e);
  return pm;
}

}  // namespace tdk::dem

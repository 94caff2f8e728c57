// The bonded-particle keys of a [dem] study (bond materials per material pair, chains of
// bonded spheres for roots and fibres, bonds between touching particles or from a CSV, local
// damping) and the time-step check against the bonds' stiffness. See docs/dem.md, "Bonds".
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>

#include <fmt/format.h>

#include "spec_internal.hpp"
#include "tdk/dem/bonds.hpp"
#include "tdk/io/csv.hpp"

namespace tdk::dem {
namespace {

Vec3 vec3(const std::vector<double>& v) { return v.size() == 3 ? Vec3{v[0], v[1], v[2]} : Vec3{}; }

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

// Adds bond (i, j) once; false when it was there already.
bool add_bond(DemSpec& d, PairSet& seen, std::uint32_t i, std::uint32_t j) {
  if (!seen.insert({std::min(i, j), std::max(i, j)}).second) return false;
  d.bonds.push_back({i, j});
  return true;
}

std::string pair_text(const Model& m, int a, int b) {
  return fmt::format("'{}' and '{}'", m.materials[static_cast<std::size_t>(a)].name,
                     m.materials[static_cast<std::size_t>(b)].name);
}

// ---- [[dem.bond_pair]]: the bond material of a pair of particle materials ----
void parse_bond_pairs(io::Section& s, const std::map<std::string, int>& mats, Model& m) {
  const std::size_t nm = m.materials.size();
  m.bonded.of_pair.assign(nm * nm, -1);
  m.bonded.nm = nm;
  for (auto bs : s.sections("bond_pair")) {
    const auto names = bs.strings("materials");
    BondMaterial mat;
    // Potyondy & Cundall 2004: bond moduli, radius multiplier lambda, strengths sigma_c and tau_c.
    mat.youngs_modulus = bs.quantity("youngs_modulus_MPa", units::MPa, std::nullopt, io::Bounds::positive());
    mat.shear_modulus =
        bs.quantity("shear_modulus_MPa", units::MPa, mat.youngs_modulus / 2.6, io::Bounds::positive());  // nu = 0.3
    mat.radius_multiplier = bs.number("radius_multiplier", 1.0, io::Bounds::positive());
    constexpr double kNone = std::numeric_limits<double>::infinity();
    mat.tensile_strength = bs.quantity("tensile_strength_MPa", units::MPa, kNone, io::Bounds::positive());
    mat.shear_strength = bs.quantity("shear_strength_MPa", units::MPa, kNone, io::Bounds::positive());
    mat.damping_ratio = bs.number("damping_ratio", 0.0, io::Bounds::non_negative());
    if (names.size() != 2) {
      bs.problem("materials", "expected two material names", "materials = [\"root\", \"root\"]");
      continue;
    }
    const int a = material_index(bs, "materials", names[0], mats), b = material_index(bs, "materials", names[1], mats);
    if (a < 0 || b < 0) continue;
    if (m.bonded.material(a, b)) {
      bs.problem("materials", fmt::format("bond material for {} given twice", pair_text(m, a, b)));
      continue;
    }
    set_bond_material(m.bonded, nm, a, b, mat);
  }
}

// ---- [[dem.chain]]: spheres along a polyline, bonded in sequence (a root or a fibre) ----
void parse_chain(io::Section& cs, std::size_t index, const std::map<std::string, int>& mats, DemSpec& d,
                 PairSet& seen) {
  Model& m = d.model;
  const std::string name = cs.string("name", fmt::format("chain{}", index));
  const int mat = material_index(cs, "material", cs.string("material"), mats);
  const std::vector<double> pts = cs.quantities("points_mm", units::mm, std::nullopt, {}, 6);
  const double r = cs.quantity("radius_mm", units::mm, std::nullopt, io::Bounds::positive());
  const double spacing = cs.quantity("spacing_mm", units::mm, 2.0 * r, io::Bounds::positive());  // defaults are SI
  const Vec3 v0 = vec3(cs.quantities("velocity_m_per_s", units::m_per_s, std::vector<double>{0, 0, 0}, {}, 3, 3));
  const bool bonded = cs.boolean("bond", true);
  const bool clamp_first = cs.boolean("clamp_first", false);
  const bool drive_last = cs.has("last_velocity_mm_per_s");
  const Vec3 v_last =
      vec3(cs.quantities("last_velocity_mm_per_s", units::mm_per_s, std::vector<double>{0, 0, 0}, {}, 3, 3));
  const Vec3 f_last = vec3(cs.quantities("last_force_N", units::N, std::vector<double>{0, 0, 0}, {}, 3, 3));
  if (pts.size() % 3 != 0) {
    cs.problem("points_mm", fmt::format("{} numbers are not whole points (x, y, z each)", pts.size()),
               "points_mm = [x0, y0, z0, x1, y1, z1, ...]");
    return;
  }
  if (mat < 0 || !(r > 0.0) || !(spacing > 0.0) || pts.size() < 6) return;
  if (spacing < 2.0 * r * (1.0 - 1e-12)) {
    cs.problem("spacing_mm", fmt::format("spacing {:g} mm < 2 radius_mm = {:g} mm: neighbours would overlap and start "
                                         "pre-stressed (the contact acts in parallel with the bond)",
                                         spacing * 1e3, 2e3 * r));
    return;
  }
  if (bonded && !m.bonded.material(mat, mat)) {
    cs.problem("material", fmt::format("no bond material for {}", pair_text(m, mat, mat)),
               fmt::format("add [[dem.bond_pair]] materials = [\"{0}\", \"{0}\"]",
                           m.materials[static_cast<std::size_t>(mat)].name));
    return;
  }

  // Spheres at arc length 0, spacing, 2 spacing, ... along the polyline (a corner makes the chord
  // between two neighbours a little shorter than the spacing; the bond takes the actual distance).
  std::vector<Vec3> p;
  for (std::size_t k = 0; k + 2 < pts.size(); k += 3) p.push_back({pts[k], pts[k + 1], pts[k + 2]});
  double total = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) total += norm(p[k] - p[k - 1]);
  const long count = static_cast<long>(std::floor(total / spacing * (1.0 + 1e-12))) + 1;
  if (count < 2) {
    cs.problem("points_mm",
               fmt::format("the polyline ({:g} mm) is shorter than one spacing ({:g} mm)", total * 1e3, spacing * 1e3));
    return;
  }
  const std::uint32_t base = static_cast<std::uint32_t>(d.particles.size());
  std::size_t seg = 0;
  double seg_start = 0.0;
  for (long k = 0; k < count; ++k) {
    const double s = std::min(total, static_cast<double>(k) * spacing);
    while (seg + 2 < p.size() && seg_start + norm(p[seg + 1] - p[seg]) < s) {
      seg_start += norm(p[seg + 1] - p[seg]);
      ++seg;
    }
    const double len = norm(p[seg + 1] - p[seg]);
    const double u = len > 0.0 ? std::clamp((s - seg_start) / len, 0.0, 1.0) : 0.0;
    ParticleInit pi;
    pi.x = p[seg] + u * (p[seg + 1] - p[seg]);
    pi.radius = r;
    pi.material = mat;
    pi.v = v0;
    d.particles.push_back(pi);
    if (bonded && k > 0)
      add_bond(d, seen, base + static_cast<std::uint32_t>(k - 1), base + static_cast<std::uint32_t>(k));
  }
  const std::uint32_t last = base + static_cast<std::uint32_t>(count - 1);
  if (clamp_first) m.bonded.holds.push_back({name + "_first", base, d.particles[base].x, Vec3{}});
  if (drive_last) m.bonded.holds.push_back({name + "_last", last, d.particles[last].x, v_last});
  if (norm2(f_last) > 0.0) m.bonded.loads.push_back({last, f_last});
}

// ---- [[dem.bonds]]: bonds between touching particles, or listed in a CSV ----
void parse_bond_set(io::Section& bs, const std::map<std::string, int>& mats, const std::filesystem::path& base,
                    DemSpec& d, PairSet& seen) {
  const Model& m = d.model;
  const std::string kind = bs.choice("kind", {"touching", "csv"});
  const std::uint32_t n = static_cast<std::uint32_t>(d.particles.size());
  if (kind == "csv") {
    // Columns i, j: particle indices in study order (the [[dem.particles]] tables, then the chains), from 0.
    std::filesystem::path f = bs.string("file");
    if (f.is_relative()) f = base / f;
    try {
      const io::CsvData csv = io::read_csv(f);
      const auto ci = csv.numbers("i"), cj = csv.numbers("j");
      for (std::size_t row = 0; row < ci.size(); ++row) {
        const std::string at = fmt::format("{} line {}", f.string(), csv.line_of_row[row]);
        const double a = ci[row], b = cj[row];
        bool ok = true;
        for (double q : {a, b})
          if (!(q >= 0.0 && q < static_cast<double>(n) && q == std::floor(q))) {
            bs.problem("file",
                       fmt::format("{}: particle {:g} does not exist (the study has {} particles, numbered from 0)", at,
                                   q, n));
            ok = false;
          }
        if (!ok) continue;
        const auto i = static_cast<std::uint32_t>(a), j = static_cast<std::uint32_t>(b);
        if (i == j) {
          bs.problem("file", fmt::format("{}: particle {} bonded to itself", at, i));
          continue;
        }
        const int ma = d.particles[i].material, mb = d.particles[j].material;
        if (!m.bonded.material(ma, mb)) {
          bs.problem("file",
                     fmt::format("{}: no bond material for {} (particles {} and {})", at, pair_text(m, ma, mb), i, j),
                     "add a [[dem.bond_pair]] for these materials");
          continue;
        }
        add_bond(d, seen, i, j);
      }
    } catch (const InputError& e) {
      for (const auto& pr : e.problems()) bs.problem("file", pr.str());
    }
    return;
  }
  // Touching: gap at most gap_fraction (r_i + r_j), both centres inside the box when one is given,
  // both particles of the named materials when named (else any pair that has a bond material).
  const double gap = bs.number("gap_fraction", 0.01, io::Bounds{0.0, 1.0, false, false});
  const bool boxed = bs.has("min_mm") || bs.has("max_mm");
  const Vec3 lo = vec3(bs.quantities("min_mm", units::mm, std::vector<double>{-1e9, -1e9, -1e9}, {}, 3, 3));
  const Vec3 hi = vec3(bs.quantities("max_mm", units::mm, std::vector<double>{1e9, 1e9, 1e9}, {}, 3, 3));
  const auto names = bs.strings("materials", std::vector<std::string>{});
  int ma = -1, mb = -1;
  if (!names.empty()) {
    if (names.size() != 2) {
      bs.problem("materials", "expected two material names", "materials = [\"soil\", \"soil\"]");
      return;
    }
    ma = material_index(bs, "materials", names[0], mats);
    mb = material_index(bs, "materials", names[1], mats);
    if (ma < 0 || mb < 0) return;
    if (!m.bonded.material(ma, mb)) {
      bs.problem("materials", fmt::format("no bond material for {}", pair_text(m, ma, mb)),
                 fmt::format("add [[dem.bond_pair]] materials = [\"{}\", \"{}\"]", names[0], names[1]));
      return;
    }
  }
  const auto inside = [&](const Vec3& x) {
    return !boxed || (x.x >= lo.x && x.y >= lo.y && x.z >= lo.z && x.x <= hi.x && x.y <= hi.y && x.z <= hi.z);
  };
  std::vector<Vec3> x(n);
  std::vector<double> r(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    x[k] = d.particles[k].x;
    r[k] = d.particles[k].radius;
  }
  long made = 0;
  for (const auto& [i, j] : touching_pairs(x, r, gap)) {
    const int a = d.particles[i].material, b = d.particles[j].material;
    if (ma >= 0 && !((a == ma && b == mb) || (a == mb && b == ma))) continue;
    if (!m.bonded.material(a, b) || !inside(x[i]) || !inside(x[j])) continue;
    ++made;
    add_bond(d, seen, i, j);
  }
  if (made == 0)
    bs.problem("kind", "no touching pair of particles to bond here", "check gap_fraction, the box and the materials");
}

}  // namespace

void parse_bonded(io::Section& s, const std::map<std::string, int>& mats, const std::filesystem::path& base,
                  DemSpec& d) {
  Model& m = d.model;
  m.bonded.local_damping = s.number("local_damping", 0.0, io::Bounds{0.0, 1.0, false, true});
  parse_bond_pairs(s, mats, m);
  PairSet seen;
  std::size_t k = 0;
  for (auto cs : s.sections("chain")) parse_chain(cs, k++, mats, d, seen);
  for (auto bs : s.sections("bonds")) parse_bond_set(bs, mats, base, d, seen);
}

void check_bond_time_step(const DemSpec& d, io::Section& s, std::vector<std::string>& warnings) {
  if (d.bonds.empty()) return;
  const std::size_t n = d.particles.size();
  std::vector<Vec3> x(n);
  std::vector<double> r(n), mass(n);
  std::vector<int> mat(n);
  for (std::size_t k = 0; k < n; ++k) {
    const ParticleInit& p = d.particles[k];
    x[k] = p.x;
    r[k] = p.radius;
    mat[k] = p.material;
    mass[k] = d.model.materials[static_cast<std::size_t>(p.material)].density * 4.0 / 3.0 * std::numbers::pi *
              std::pow(p.radius, 3);
  }
  const double tb = bond_oscillation_time(d.model, d.bonds, x, r, mass, mat);
  const double dt = d.model.dt;
  if (dt > 0.8 * tb && !d.allow_large_time_step)
    s.problem(
        "time_step_s",
        fmt::format(
            "time step {:g} s exceeds 80 % of the shortest bond oscillation time sqrt(m*/K) = {:.3g} s: the bonds "
            "would be unstable",
            dt, tb),
        fmt::format("use time_step_s <= {:.3g} (20 % of it), or set allow_large_time_step = true", 0.2 * tb));
  else if (dt > 0.3 * tb)
    warnings.push_back(fmt::format(
        "time step is {:.0f} % of the shortest bond oscillation time {:.3g} s (more than 30 %)", 100 * dt / tb, tb));
}

}  // namespace tdk::dem

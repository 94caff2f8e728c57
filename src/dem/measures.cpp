// Bulk measures of a DEM run's final state: solid fraction, coordination, heap angle of repose.
#include "tdk/dem/measures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace tdk::dem {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

nlohmann::json angle_json(double rad) {
  return std::isfinite(rad) ? nlohmann::json(rad * kDeg) : nlohmann::json(nullptr);
}

// The fitted line of a flank over the bins it used (mm), for the figure.
void add_flank(plot::Figure& f, const dem::HeapProfile& p, const dem::HeapFlank& fl, const std::string& label) {
  if (!std::isfinite(fl.angle) || fl.bins.empty()) return;
  double s0 = p.s[static_cast<std::size_t>(fl.bins.front())], s1 = s0;
  for (int b : fl.bins) {
    s0 = std::min(s0, p.s[static_cast<std::size_t>(b)]);
    s1 = std::max(s1, p.s[static_cast<std::size_t>(b)]);
  }
  const std::vector<double> s = {s0 * 1e3, s1 * 1e3};
  const std::vector<double> h = {(fl.intercept + fl.slope * s0) * 1e3, (fl.intercept + fl.slope * s1) * 1e3};
  f.line(s, h, fmt::format("{} {:.1f}°", label, fl.angle * kDeg), plot::Style{"#d62728", 2.2, "", "", 4.0, 1.0});
}

}  // namespace

BulkMeasures take_bulk_measures(const dem::BulkMeasureSpec& spec, const dem::State& s) {
  BulkMeasures out;
  out.json = nlohmann::json::object();
  // --- Solid fraction and coordination in the box ---
  if (spec.region) {
    const dem::SolidFraction f = dem::solid_fraction(s.x, s.r, spec.region_lo, spec.region_hi);
    const dem::Coordination c = dem::coordination(s.x, s.r, spec.region_lo, spec.region_hi, spec.contact_gap);
    out.json["solid_fraction"] = f.fraction;
    out.json["region_particles"] = f.particles;
    out.json["region_volume_mm3"] = f.region_volume * 1e9;
    out.json["coordination"] = c.mean;
    out.json["coordination_without_rattlers"] = c.mean_without_rattlers;
    out.json["coordination_particles"] = c.particles;
    out.json["rattlers"] = c.rattlers;
    out.text += fmt::format(
        "  solid fraction {:.4f} in the measuring box ({} spheres reach it); coordination {:.2f} "
        "({:.2f} without {} rattlers)\n",
        f.fraction, f.particles, c.mean, c.mean_without_rattlers, c.rattlers);
  }
  // --- Heap profile and angle of repose ---
  if (spec.heap) {
    const dem::HeapProfile p = dem::fit_heap(s.x, s.r, spec.heap_spec);
    const bool radial = spec.heap_spec.profile == dem::HeapSpec::Profile::kRadial;
    out.json["repose_angle_deg"] = angle_json(p.angle);
    out.json["heap_height_mm"] = p.height * 1e3;
    out.json["heap_crest_mm"] = p.crest_s * 1e3;
    if (!radial) {
      out.json["repose_left_deg"] = angle_json(p.left.angle);
      out.json["repose_right_deg"] = angle_json(p.right.angle);
    }
    if (!p.message.empty()) out.json["heap_message"] = p.message;
    out.text +=
        std::isfinite(p.angle)
            ? fmt::format(
                  "  angle of repose {:.1f}° (heap height {:.1f} mm{})\n", p.angle * kDeg, p.height * 1e3,
                  radial ? "" : fmt::format(", flanks {:.1f}° and {:.1f}°", p.left.angle * kDeg, p.right.angle * kDeg))
            : fmt::format("  angle of repose: not measured ({})\n", p.message);
    // Profile table: bin centre, surface height, which flank fitted it.
    std::vector<int> used(p.s.size(), 0);
    for (int b : p.left.bins) used[static_cast<std::size_t>(b)] = -1;
    for (int b : p.right.bins) used[static_cast<std::size_t>(b)] = 1;
    Table t({radial ? "r_mm" : "x_mm", "surface_height_mm", "fitted_flank"});
    std::vector<double> ss, hh, fs, fh;
    for (std::size_t b = 0; b < p.s.size(); ++b) {
      if (std::isnan(p.h[b])) continue;
      t.add_row({p.s[b] * 1e3, p.h[b] * 1e3, std::string(used[b] < 0 ? "left" : used[b] > 0 ? "right" : "")});
      (used[b] ? fs : ss).push_back(p.s[b] * 1e3);
      (used[b] ? fh : hh).push_back(p.h[b] * 1e3);
    }
    out.heap_table = t;
    plot::Figure f;
    f.title = "Heap profile and fitted flank";
    f.xlabel = radial ? "distance from the heap axis r (mm)" : "x (mm)";
    f.ylabel = "surface height above the floor (mm)";
    // One mm on x as long as one on y, so the slope looks as steep as it is; the frame spans the
    // heap (bins above 10 % of H, plus 15 %), leaving out spheres that rolled far away.
    f.equal_aspect = true;
    double lo = 0.0, hi = 0.0;
    bool first = true;
    for (std::size_t b = 0; b < p.s.size(); ++b)
      if (p.h[b] >= 0.1 * p.height) {
        lo = first ? p.s[b] : std::min(lo, p.s[b]);
        hi = first ? p.s[b] : std::max(hi, p.s[b]);
        first = false;
      }
    if (!first && hi > lo) {
      const double pad = 0.15 * (hi - lo) + spec.heap_spec.bin_width;
      f.xmin = (radial ? std::max(0.0, lo - pad) : lo - pad) * 1e3;
      f.xmax = (hi + pad) * 1e3;
      f.ymin = 0.0;
      f.ymax = 1.45 * p.height * 1e3;
      f.width = 720;
      f.height = std::clamp(110.0 + 590.0 * (*f.ymax - *f.ymin) / (*f.xmax - *f.xmin), 280.0, 640.0);
      f.legend = plot::LegendPos::kUpperRight;
    }
    f.scatter(ss, hh, "surface (not fitted)", plot::Style{"#7f7f7f", 1.0, "", "o", 3.0, 1.0});
    f.scatter(
        fs, fh,
        fmt::format("fitted band {:.0f}–{:.0f} % of H", 100 * spec.heap_spec.fit_from, 100 * spec.heap_spec.fit_to),
        plot::Style{"#1f77b4", 1.0, "", "o", 3.5, 1.0});
    add_flank(f, p, p.left, "left flank");
    add_flank(f, p, p.right, radial ? "flank" : "right flank");
    out.heap_figure = f;
  }
  return out;
}

}  // namespace tdk::dem

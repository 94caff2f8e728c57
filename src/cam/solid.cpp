// The cylindrical cam's barrel with its grooves, as a closed triangle mesh (tdk/cam/solid.hpp).
#include "tdk/cam/solid.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"

namespace tdk::cam {
namespace {

// A developed wall (x = arc length at the mean radius, y = axial) as z(θ), θ = x / r_m, sampled at
// `stations` equal angles by periodic linear interpolation.
std::vector<double> wall_at(const std::vector<double>& x, const std::vector<double>& y, double rm, int stations) {
  const std::size_t n = x.size() - 1;  // the last point repeats the first one turn later
  for (std::size_t k = 0; k < n; ++k)
    if (!(x[k + 1] > x[k]))
      throw RuntimeError(
          "cam solid: a developed groove wall folds back (the centreline bends tighter than half the groove "
          "width): no end mill of that width can cut the groove");
  std::vector<double> z(static_cast<std::size_t>(stations));
  std::size_t k = 0;
  for (int i = 0; i < stations; ++i) {
    double t = units::kTwoPi * i / stations;
    while (t < x[0] / rm) t += units::kTwoPi;  // the wall's first point may lie after θ = 0
    while (t >= x[0] / rm + units::kTwoPi) t -= units::kTwoPi;
    k = 0;
    while (k + 1 < n && x[k + 1] / rm <= t) ++k;
    const double t0 = x[k] / rm, t1 = x[k + 1] / rm;
    const double f = (t - t0) / (t1 - t0);
    z[static_cast<std::size_t>(i)] = y[k] + f * (y[k + 1] - y[k]);
  }
  return z;
}

}  // namespace

BarrelSpec parse_barrel(io::Section s) {
  BarrelSpec b;
  b.bore_diameter = s.quantity("bore_diameter_mm", units::mm, b.bore_diameter, io::Bounds::positive());
  b.land = s.quantity("land_mm", units::mm, b.land, io::Bounds::positive());
  b.stations = static_cast<int>(s.integer("stations", b.stations, 24, 4000));
  return b;
}

Barrel barrel_solid(const CamGeometry& g, const BarrelSpec& b) {
  const double ro = outer_radius(g), ri = inner_radius(g), rb = 0.5 * b.bore_diameter, rm = mean_radius(g);
  if (!(rb > 0.0) || !(rb < ri))
    throw InputError(tdk::Problem{"", 0, 0, "bore_diameter_mm",
                                  fmt::format("a bore of {:.2f} mm does not fit inside the groove bottom (Ø{:.2f} mm)",
                                              b.bore_diameter * 1e3, 2e3 * ri),
                                  "give a bore between 0 and the groove bottom's diameter"});
  const GrooveCurves cv = groove_curves(g, static_cast<std::size_t>(b.samples));
  const int n = b.stations;
  const std::vector<double> lo = wall_at(cv.wall_x_lo, cv.wall_y_lo, rm, n);
  const std::vector<double> hi = wall_at(cv.wall_x_hi, cv.wall_y_hi, rm, n);
  const double h = g.lift, w = g.groove_width;
  const int grooves = g.grooves;
  Barrel out;
  out.length = grooves * (h + w) + (grooves + 1) * b.land;
  out.mesh.name = out.loft.name = "cylindrical cam";
  // The profile in (r, z) at each station, counter-clockwise: the bore's foot, the outer surface up
  // through every groove's notch, the bore's head.
  const std::size_t m = 4 + 4 * static_cast<std::size_t>(grooves);
  for (int i = 0; i < n; ++i) {
    const double th = units::kTwoPi * i / n, c = std::cos(th), s = std::sin(th);
    using RZ = std::array<double, 2>;
    std::vector<RZ> prof = {RZ{rb, 0.0}, RZ{ro, 0.0}};
    for (int k = 0; k < grooves; ++k) {
      const double base = b.land + k * (h + w + b.land) + 0.5 * w;
      const bool follows_s = (grooves - 1 - k) % 2 == 0;
      const auto at = static_cast<std::size_t>(i);
      const double zl = follows_s ? base + lo[at] : base + h - hi[at];
      const double zh = follows_s ? base + hi[at] : base + h - lo[at];
      for (const RZ& p : {RZ{ro, zl}, RZ{ri, zl}, RZ{ri, zh}, RZ{ro, zh}}) prof.push_back(p);
    }
    prof.push_back(RZ{ro, out.length});
    prof.push_back(RZ{rb, out.length});
    out.loft.rings.resize(prof.size());
    for (std::size_t j = 0; j < prof.size(); ++j) {
      const auto& [r, z] = prof[j];
      out.mesh.vertices.push_back({r * c, r * s, z});
      out.loft.rings[j].push_back({r * c, r * s, z});
    }
  }
  // Quads between neighbouring stations, two triangles each, outward (θ̂ × the profile's tangent).
  auto id = [&](std::size_t i, std::size_t j) {
    return static_cast<std::uint32_t>((i % static_cast<std::size_t>(n)) * m + j % m);
  };
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i)
    for (std::size_t j = 0; j < m; ++j) {
      out.mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      out.mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return out;
}

}  // namespace tdk::cam

// Cylindrical cam geometry and profile (seed 001, §2.1).
#include "tdk/cam/cylindrical_cam.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"

namespace tdk::cam {

using kinematics::MotionLaw;
using tdk::units::kPi;

double mean_radius(const CamGeometry& g) { return 0.5 * g.outer_diameter - 0.5 * g.groove_depth; }
double outer_radius(const CamGeometry& g) { return 0.5 * g.outer_diameter; }
double inner_radius(const CamGeometry& g) { return 0.5 * g.outer_diameter - g.groove_depth; }

double spacing_for_lift(const CamGeometry& g, double s) { return g.min_spacing + 2.0 * s; }
double lift_for_spacing(const CamGeometry& g, double spacing) { return 0.5 * (spacing - g.min_spacing); }
std::pair<double, double> spacing_range(const CamGeometry& g) { return {g.min_spacing, g.min_spacing + 2.0 * g.lift}; }

kinematics::MotionProgram profile(const CamGeometry& g) {
  kinematics::MotionProgram p(0.0);
  p.rise(g.lift, g.rise_angle, g.rise_law, "rise");
  p.fall(g.lift, 2.0 * kPi - g.rise_angle, g.return_law, "return");
  return p;
}

double angle_for_lift(const CamGeometry& g, double s) {
  TDK_ASSERT(g.lift > 0.0);
  const double q = std::clamp(s / g.lift, 0.0, 1.0);
  if (g.rise_law == MotionLaw::kHarmonic) {
    // seed 001: s = 6.25(1 − cos φ) ⇒ φ = acos(1 − s/6.25), scaled to the rise angle.
    return g.rise_angle / kPi * std::acos(1.0 - 2.0 * q);
  }
  // The ends exactly: a full rise ends at the rise angle, not where S(u) first rounds to 1.
  if (q <= 0.0) return 0.0;
  if (q >= 1.0) return g.rise_angle;
  // Bisection on the lower half only, where S(u) is small and resolved to its relative precision:
  // S is flat near u = 1 (poly4567 to its third derivative), so there S(u) = q cannot be told
  // from S(u) = 1 within a few 1e-5 of u. An odd-symmetric law, S(1 − u) = 1 − S(u), gives the
  // upper half from the lower: u(q) = 1 − u(1 − q), with 1 − q formed from (h − s) exactly.
  const bool upper = q > 0.5;
  const double p = upper ? std::clamp((g.lift - s) / g.lift, 0.0, 0.5) : q;
  double lo = 0.0, hi = 0.5;
  for (int i = 0; i < 64 && hi - lo > 0.0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    if (kinematics::evaluate(g.rise_law, mid).s < p)
      lo = mid;
    else
      hi = mid;
  }
  const double u = 0.5 * (lo + hi);
  return g.rise_angle * (upper ? 1.0 - u : u);
}

double pressure_angle(const CamGeometry& g, double phi, double r) {
  const kinematics::ProgramPoint p = profile(g).at(phi);
  return std::atan(std::abs(p.v) / r);
}

std::vector<PressureAnglePeak> pressure_angle_peaks(const CamGeometry& g) {
  // The slope peak of each segment: C_v·h/β, where S' peaks (u = 1/2 for every law here).
  const kinematics::LawPeaks kr = kinematics::peaks(g.rise_law);
  const kinematics::LawPeaks kf = kinematics::peaks(g.return_law);
  const double ret = 2.0 * kPi - g.rise_angle;
  const double slope_r = kr.v * g.lift / g.rise_angle;
  const double slope_f = kf.v * g.lift / ret;
  const bool rise_wins = slope_r >= slope_f;
  const double slope = rise_wins ? slope_r : slope_f;
  const double phi = rise_wins ? 0.5 * g.rise_angle : g.rise_angle + 0.5 * ret;
  std::vector<PressureAnglePeak> out;
  for (double r : {mean_radius(g), outer_radius(g), inner_radius(g)}) out.push_back({r, std::atan(slope / r), phi});
  return out;
}

GrooveCurves groove_curves(const CamGeometry& g, std::size_t n) {
  TDK_ASSERT(n >= 3);
  const kinematics::MotionProgram prof = profile(g);
  const double rm = mean_radius(g), ro = outer_radius(g), ri = inner_radius(g);
  const double hw = 0.5 * g.groove_width;
  GrooveCurves c;
  for (std::size_t i = 0; i < n; ++i) {
    const double phi = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n - 1);
    const kinematics::ProgramPoint p = prof.at(phi);
    c.phi.push_back(phi);
    c.s.push_back(p.s);
    c.x_mean.push_back(rm * phi);
    c.x_outer.push_back(ro * phi);
    c.x_inner.push_back(ri * phi);
    // Unit normal of the developed centreline (x = r_m φ, y = s): (−dy/dx, 1)/‖·‖, dy/dx = v/r_m.
    const double slope = p.v / rm;
    const double norm = std::sqrt(1.0 + slope * slope);
    const double nx = -slope / norm, ny = 1.0 / norm;
    c.wall_x_lo.push_back(rm * phi - hw * nx);
    c.wall_y_lo.push_back(p.s - hw * ny);
    c.wall_x_hi.push_back(rm * phi + hw * nx);
    c.wall_y_hi.push_back(p.s + hw * ny);
    c.cx.push_back(rm * std::cos(phi));
    c.cy.push_back(rm * std::sin(phi));
    c.cz.push_back(p.s);
    c.alpha_mean.push_back(std::atan(std::abs(p.v) / rm));
    c.alpha_outer.push_back(std::atan(std::abs(p.v) / ro));
    c.alpha_inner.push_back(std::atan(std::abs(p.v) / ri));
  }
  return c;
}

}  // namespace tdk::cam

#pragma once
// Noncircular gear pairs from a prescribed transmission-ratio function (Litvin & Fuentes 2004,
// "Gear Geometry and Applied Theory", ch. 7; Litvin et al. 2009, "Noncircular Gears"). External
// mesh of a driver (angle δ1) and a driven gear (angle δ2) at a fixed centre distance a:
//   i(δ1) = dδ1/dδ2,  r1 = a/(1 + i),  r2 = a·i/(1 + i),  δ2 = ∫ dδ1 / i.
// The ratio is sampled at M equally spaced driver angles δ1_j = 2πj/M over one driver turn.
#include <string>
#include <vector>

namespace tdk::gears {

/// Polar pitch curve r(θ) of one gear, sampled at angles θ_j of its own body (rad), one turn.
struct PitchCurve {
  std::vector<double> theta;  ///< body angles, rad, increasing, θ_0 = 0, size M
  std::vector<double> r;      ///< pitch radius, m
  std::vector<double> dr;     ///< dr/dθ, m/rad
  std::vector<double> d2r;    ///< d²r/dθ², m/rad²
  double turn = 0.0;          ///< total body angle after the driver's full turn (2π when closed), rad

  /// Curvature κ_j = (r² + 2r′² − r r″)/(r² + r′²)^{3/2}, 1/m; > 0 convex (pitch-curve standard form).
  std::vector<double> curvature() const;
  /// Angle ν_j between the tangent and the normal to the radius, tan ν = r′/r, rad.
  std::vector<double> slope_angle() const;
  /// Perimeter ∫ √(r² + r′²) dθ over one turn, m.
  double perimeter() const;
  /// Points (x, y) in the gear's body frame, m.
  void points(std::vector<double>& x, std::vector<double>& y) const;
};

struct PitchPair {
  double center_distance = 0.0;  ///< a, m
  PitchCurve driver, driven;
  /// Arc length rolled on each curve from the start to sample j; equal for a correct mesh, m.
  std::vector<double> driver_arc, driven_arc;
};

/// Builds the pair from ratio samples i_j > 0 (driver speed / driven speed) at δ1_j = 2πj/M and
/// centre distance `a` > 0 (m). Precondition: M ≥ 8, all i_j > 0. The driven curve is closed when
/// mean(1/i) = 1 (then driven.turn = 2π); otherwise driven.turn says by how much it is not.
PitchPair pitch_pair(const std::vector<double>& ratio, double a);

/// Driven angle δ2(δ1_j) = ∫_0^{δ1_j} dδ1/i, cumulative trapezoid on the periodic grid, size M + 1
/// (the last entry is the value after one full driver turn).
std::vector<double> driven_angle(const std::vector<double>& ratio);

/// Periodic central difference of samples f_j on a uniform grid of spacing h.
std::vector<double> periodic_derivative(const std::vector<double>& f, double h);

/// Gear-cutting check of one pitch curve with module m_n (m) and tooth count z: the pitch perimeter
/// must equal π·m·z; convex parts must have a radius of curvature of at least m·z_min/2 with
/// z_min = 2/sin²α_n (rack-cutter undercut limit, Litvin & Fuentes 2004, §7.9); concave parts are listed.
struct CuttingCheck {
  double module = 0.0;  ///< m
  int teeth = 0;
  double perimeter_error = 0.0;     ///< perimeter − π m z, m
  double min_convex_radius = 0.0;   ///< smallest radius of curvature on convex parts, m
  double undercut_limit = 0.0;      ///< m z_min / 2, m
  bool undercut = false;            ///< min_convex_radius < undercut_limit
  double min_concave_radius = 0.0;  ///< smallest |radius of curvature| on concave parts, m (0: none)
  std::vector<std::pair<double, double>> concave_ranges;  ///< [θ_start, θ_end] of concave parts, rad
};
/// The tooth count is the integer nearest perimeter/(π·module) (at least 1).
CuttingCheck cutting_check(const PitchCurve& c, double module, double pressure_angle_rad);

/// Closed form: a driver ellipse (semi-major axis `semi_major`, eccentricity e) turning about a focus
/// meshes with an identical ellipse at a = 2·semi_major (Litvin & Fuentes 2004, §7.3):
/// r1 = p/(1 − e cos δ1), p = semi_major(1 − e²); i = (1 + e² − 2e cos δ1)/(1 − e²);
/// δ2 = 2 atan(((1 + e)/(1 − e)) tan(δ1/2)).
double ellipse_ratio(double e, double delta1);
double ellipse_driver_radius(double semi_major, double e, double delta1);
double ellipse_driven_angle(double e, double delta1);

}  // namespace tdk::gears

#pragma once
// The cylindrical (barrel) cam of seed 001's adjustable-spacing end-effector: geometry, the groove
// profile as a motion programme over the cam angle, pressure angle along the profile at any radius,
// and the groove curves on the cylinder and developed flat (for CSV, SVG and DXF).
//
// Seed 001, §2.1: outer diameter D = 25 mm, groove depth 5 mm, width 12 mm, two opposite-hand
// grooves, lift h = 12.5 mm, a Ø12 mm ball follower, harmonic law (seed 001, eq. (1)): rise over 0–180°,
// return over 180–360°. Mean radius r_m = D/2 − depth/2 = 10 mm, and seed 001, eq. (1)'s x = r_m·φ is the
// arc length on the mean cylinder.
#include <string>
#include <vector>

#include "tdk/kinematics/motion_law.hpp"
#include "tdk/kinematics/motion_program.hpp"

namespace tdk::cam {

/// Geometry of the cam (SI units). Every field is validated by the study parser.
struct CamGeometry {
  double outer_diameter = 0.025;          ///< D, m (seed: 25 mm)
  double groove_depth = 0.005;            ///< m (seed: 5 mm); < D/2
  double groove_width = 0.012;            ///< m (seed: 12 mm); ≥ ball diameter
  int grooves = 2;                        ///< grooves, one follower each (seed: 2, opposite hand)
  double lift = 0.0125;                   ///< h, follower lift, m (seed: 12.5 mm)
  double rise_angle = 3.141592653589793;  ///< cam angle of the rise, rad (seed: π); return over 2π − rise
  kinematics::MotionLaw rise_law = kinematics::MotionLaw::kHarmonic;  ///< seed: harmonic (seed 001, eq. (1))
  kinematics::MotionLaw return_law = kinematics::MotionLaw::kHarmonic;
  double ball_diameter = 0.012;                      ///< follower ball, m (seed: Ø12 mm)
  double min_spacing = 0.025;                        ///< finger spacing at s = 0, m (seed: 25 mm; range 25–50 mm)
  double pressure_angle_limit = 0.5235987755982988;  ///< [φ], rad (seed: 30°)
};

/// r_m = D/2 − depth/2 (seed 001, §2.1, Fig. 3), m.
double mean_radius(const CamGeometry& g);
/// D/2, m.
double outer_radius(const CamGeometry& g);
/// Radius of the groove bottom, D/2 − depth, m.
double inner_radius(const CamGeometry& g);

/// Finger spacing for a follower position s: two fingers on opposite-hand grooves move apart by
/// 2s, so spacing = min_spacing + 2s (seed 001: 25 + 2s, 25–50 mm). m.
double spacing_for_lift(const CamGeometry& g, double s);
/// Follower position for a spacing, m (not range-checked; see spacing_range).
double lift_for_spacing(const CamGeometry& g, double spacing);
/// [min_spacing, min_spacing + 2h], m.
std::pair<double, double> spacing_range(const CamGeometry& g);

/// The groove profile: follower displacement s(φ) over one revolution (rise, then return), m over rad.
kinematics::MotionProgram profile(const CamGeometry& g);

/// Cam angle on the rise where the follower is at s (0 ≤ s ≤ h), rad. For the harmonic law this is
/// φ = (β/π)·acos(1 − 2s/h), i.e. acos(1 − s/6.25) for the seed; other laws by bisection on the
/// lower half of the monotone rise and odd symmetry for the upper half (to about 1e-16 of the rise
/// angle; s = 0 and s = h give 0 and the rise angle exactly).
double angle_for_lift(const CamGeometry& g, double s);

/// Pressure angle at cam angle φ and radius r: tan α = |ds/dφ| / r (the follower moves parallel to
/// the axis; the groove's slope on the cylinder of radius r is ds/(r·dφ)). rad.
double pressure_angle(const CamGeometry& g, double phi, double r);

/// Largest pressure angle over the profile at one radius, and where.
struct PressureAnglePeak {
  double radius = 0.0;  ///< m
  double angle = 0.0;   ///< rad
  double phi = 0.0;     ///< cam angle where it occurs, rad
};
/// Peaks at the mean, outer and inner radius (in that order), from the closed-form slope peaks.
std::vector<PressureAnglePeak> pressure_angle_peaks(const CamGeometry& g);

/// The groove centreline and walls, developed flat and on the cylinder. Developed coordinates:
/// x = r·φ (m of arc length at radius r), y = s (m, axial). Walls are the centreline offset by
/// ±width/2 along its normal in the developed plane at r_m.
struct GrooveCurves {
  std::vector<double> phi;                                         ///< rad, 0 … 2π
  std::vector<double> s;                                           ///< axial follower position, m
  std::vector<double> x_mean, x_outer, x_inner;                    ///< developed arc length at r_m, D/2, r_inner, m
  std::vector<double> wall_x_lo, wall_y_lo, wall_x_hi, wall_y_hi;  ///< developed walls at r_m, m
  std::vector<double> cx, cy, cz;                                  ///< 3-D centreline on the mean cylinder, m (z axial)
  std::vector<double> alpha_mean, alpha_outer, alpha_inner;        ///< pressure angle, rad
};
/// `n` ≥ 3 points over one revolution, ends included.
GrooveCurves groove_curves(const CamGeometry& g, std::size_t n);

}  // namespace tdk::cam

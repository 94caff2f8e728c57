// The cylindrical cam of seed 001: geometry, pressure angle, schedules, forces and contact stress,
// against closed forms and the acceptance figures of design-equations.md (parts A and B).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tdk/cam/contact.hpp"
#include "tdk/cam/cylindrical_cam.hpp"
#include "tdk/cam/forces.hpp"
#include "tdk/cam/schedule.hpp"
#include "tdk/core/units.hpp"

namespace tdk::cam {
namespace {

constexpr double kPi = std::numbers::pi;
using units::to_deg;
using units::to_mm;
using units::to_rad;

// Printed figures are compared to half a unit of their last printed decimal.
constexpr double kHalf2 = 0.005;    // two decimals
constexpr double kHalf4 = 0.00005;  // four decimals

TEST(CylindricalCam, SeedGeometryAndEquationOne) {
  const CamGeometry g;  // the seed's cam
  EXPECT_NEAR(to_mm(mean_radius(g)), 10.00, kHalf2);
  const auto p = profile(g);
  EXPECT_NEAR(to_mm(p.at(kPi).s), 12.50, kHalf2);  // s(10π) of eq. (1)
  // Eq. (1) at an arbitrary x: s = 6.25(1 − cos(x/10)), x in mm at r_m = 10 mm.
  for (double x_mm : {3.0, 17.0, 40.0, 55.0})
    EXPECT_NEAR(to_mm(p.at(x_mm / 10.0).s), 6.25 * (1 - std::cos(x_mm / 10.0)), 1e-12);
  // Max slope ds/dx = 0.625.
  EXPECT_NEAR(std::tan(pressure_angle_peaks(g)[0].angle), 0.625, 1e-12);
  EXPECT_EQ(spacing_range(g).first, 0.025);
  EXPECT_NEAR(spacing_range(g).second, 0.050, 1e-15);
}

TEST(CylindricalCam, CamAnglesOfTheSeedsTrays) {
  const CamGeometry g;
  // φ = acos(1 − s/6.25): 53.13 / 101.54 / 180.00° at s = 2.5 / 7.5 / 12.5 mm (design-equations row 2).
  EXPECT_NEAR(to_deg(angle_for_lift(g, 0.0025)), 53.13, kHalf2);
  EXPECT_NEAR(to_deg(angle_for_lift(g, 0.0075)), 101.54, kHalf2);
  EXPECT_NEAR(to_deg(angle_for_lift(g, 0.0125)), 180.00, kHalf2);
  // Other laws invert by bisection: the profile at the returned angle gives s back (to 1e-12 m).
  CamGeometry c = g;
  c.rise_law = kinematics::MotionLaw::kCycloidal;
  for (double s : {0.001, 0.004, 0.0111}) EXPECT_NEAR(profile(c).at(angle_for_lift(c, s)).s, s, 1e-12);
}

TEST(CylindricalCam, PressureAngleAtThreeRadii) {
  const CamGeometry g;
  const auto pk = pressure_angle_peaks(g);
  // Acceptance B: 32.01° at r_m, 26.57° at r = 12.5, 39.81° at r = 7.5 (limit 30°).
  EXPECT_NEAR(to_deg(pk[0].angle), 32.01, kHalf2);
  EXPECT_NEAR(to_deg(pk[1].angle), 26.57, kHalf2);
  EXPECT_NEAR(to_deg(pk[2].angle), 39.81, kHalf2);
  EXPECT_GT(pk[0].angle, g.pressure_angle_limit);
  // The closed-form peaks bound the sampled curves and are reached at φ = 90° (721 samples hit it).
  const auto c = groove_curves(g, 721);
  double m = 0;
  for (double a : c.alpha_mean) m = std::max(m, a);
  EXPECT_NEAR(m, pk[0].angle, 1e-12);
  EXPECT_NEAR(pressure_angle(g, kPi / 2, mean_radius(g)), pk[0].angle, 1e-12);
}

TEST(CylindricalCam, GrooveWallsLieHalfAWidthFromTheCentreline) {
  const CamGeometry g;
  const auto c = groove_curves(g, 361);
  for (std::size_t i = 0; i < c.phi.size(); i += 17) {
    const double dx = c.wall_x_hi[i] - c.x_mean[i], dy = c.wall_y_hi[i] - c.s[i];
    EXPECT_NEAR(std::hypot(dx, dy), 0.5 * g.groove_width, 1e-15);
    EXPECT_NEAR(std::hypot(c.cx[i], c.cy[i]), mean_radius(g), 1e-15);
  }
}

TEST(Schedule, SeedMovesTimesVelocitiesAndAccelerations) {
  const CamGeometry g;
  ScheduleSpec s;
  s.cam_speed = 15 * units::r_per_min.to_si;
  const double spacing[][2] = {{0.030, 0.040}, {0.040, 0.050}, {0.030, 0.050}};
  const double times[] = {0.538, 0.872, 1.410};  // design-equations.md row 2, three decimals
  for (int i = 0; i < 3; ++i) {
    s.from_spacing = spacing[i][0];
    s.to_spacing = spacing[i][1];
    const Schedule r = plan_schedule(g, s);
    EXPECT_NEAR(r.move_time, times[i], 0.0005);
  }
  // 72 → 50 reaches φ = 180°, where the harmonic law's acceleration peaks: 0.0154 m/s² (row 3).
  s.from_spacing = 0.040;
  s.to_spacing = 0.050;
  const Schedule r = plan_schedule(g, s);
  EXPECT_NEAR(r.peaks.a, 0.0154, kHalf4);
  // It starts at full speed: v jumps from 0 to 9.62 mm/s (row 4).
  EXPECT_NEAR(to_mm(r.joints.front().dv), 9.62, kHalf2);
  EXPECT_EQ(r.joints.front().continuity, 0);
  // Peak speed of the harmonic law at 15 r/min: h/2·ω = 9.817 mm/s (row 3), reached on 128 → 50 at φ = 90°.
  s.from_spacing = 0.030;
  EXPECT_NEAR(to_mm(plan_schedule(g, s).peaks.v), 9.817, 0.0005);
}

TEST(Schedule, TimeHistoryMatchesTheClosedFormAndItsFiniteDifferences) {
  const CamGeometry g;
  ScheduleSpec s;
  s.from_spacing = 0.030;
  s.to_spacing = 0.040;
  s.dwell = 0.5;
  const Schedule r = plan_schedule(g, s);
  const double w = s.cam_speed, phi0 = r.phi_from;
  // During the move: s(t) = 6.25(1 − cos(φ0 + ωt)) mm, independently of the programme.
  for (double t : {0.05, 0.2, 0.41}) {
    EXPECT_NEAR(to_mm(r.motion.at(t).s), 6.25 * (1 - std::cos(phi0 + w * t)), 1e-12);
    EXPECT_NEAR(to_mm(r.motion.at(t).v), 6.25 * w * std::sin(phi0 + w * t), 1e-12);
  }
  // Central differences of s and v (h = 1e-6 s: truncation ~h²·s'''/6 ≈ 1e-15 m/s; rounding
  // ~1e-16·s/h ≈ 1e-12 m/s); 1e-9 m/s and 1e-7 m/s² bound both with room.
  const double h = 1e-6;
  for (double t : {0.1, 0.3, 0.7, 1.2, 1.5}) {
    const auto m = r.motion.at(t - h), p = r.motion.at(t + h), c = r.motion.at(t);
    EXPECT_NEAR((p.s - m.s) / (2 * h), c.v, 1e-9) << t;
    EXPECT_NEAR((p.v - m.v) / (2 * h), c.a, 1e-7) << t;
  }
  // The return brings the follower back to where it started.
  EXPECT_NEAR(r.motion.at(r.motion.length()).s, r.s_from, 1e-15);
}

TEST(Forces, PaperGammaReproducesTheAcceptanceFigures) {
  ForceInputs in;  // μ = 0.25, μ′ = 0.05, G = 4.55 N
  const ForceResult f = cam_forces(to_rad(38.7), in, 2, 0.010, 0.025);
  EXPECT_NEAR(f.N, 0.3645, kHalf4);
  EXPECT_NEAR(f.T, 0.2990, kHalf4);
  EXPECT_NEAR(f.torque_legacy_2TD * 1e3, 14.95, kHalf2);
  // The paper's 14.76 is within 1.5% of it (rounding).
  EXPECT_LT(std::abs(f.torque_legacy_2TD * 1e3 - 14.76) / 14.76, 0.015);
  // Friction angle arctan 0.25 = 14.04°.
  EXPECT_NEAR(to_deg(std::atan(in.mu)), 14.04, kHalf2);
}

TEST(Forces, ArctanSlopeGivesTheCorrectedTorques) {
  ForceInputs in;
  EXPECT_NEAR(to_deg(slope_angle(0.625, SlopeAngle::kArctan)), 32.01, kHalf2);
  EXPECT_NEAR(to_deg(slope_angle(0.625, SlopeAngle::kLegacyArcsin)), 38.68, kHalf2);
  const ForceResult f = cam_forces(slope_angle(0.625, SlopeAngle::kArctan), in, 2, 0.010, 0.025);
  EXPECT_NEAR(f.torque_legacy_2TD * 1e3, 11.80, kHalf2);  // 2TD at γ = 32.01°
  EXPECT_NEAR(f.torque * 1e3, 4.72, kHalf2);              // 2·T·r_m
  // Equilibrium of eq. (2) holds: N cos γ − F_k − f sin γ = 0 and T − N sin γ − f cos γ = 0.
  EXPECT_NEAR(f.N * std::cos(f.gamma) - f.Fk - f.f * std::sin(f.gamma), 0.0, 1e-15);
  EXPECT_NEAR(f.T - f.N * std::sin(f.gamma) - f.f * std::cos(f.gamma), 0.0, 1e-15);
  // Inertia adds m·a to F_k; past γ = arccot μ the groove locks.
  in.acceleration = 7.59;
  EXPECT_NEAR(cam_forces(0.5, in, 2, 0.01, 0.025).inertia, 4.55 / 9.80665 * 7.59, 1e-12);
  EXPECT_TRUE(cam_forces(std::atan(1 / 0.25) + 1e-6, in, 2, 0.01, 0.025).self_locking);
  const DriveCheck d = drive_check(f, kPi / 2, 2.0);
  EXPECT_NEAR(d.torque_required, 2.0 * f.torque, 1e-18);
  EXPECT_NEAR(d.power, d.torque_required * kPi / 2, 1e-18);
}

TEST(Contact, HertzPointContactMatchesTheTextbookAtAnIndependentPoint) {
  // Steel ball R = 10 mm on a steel flat, F = 100 N, E = 210 GPa, ν = 0.3 (not the seed's inputs).
  // Textbook forms (Johnson 1985, §4.2): p₀ = (6FE*²/(π³R²))^(1/3) and F = (4/3)E*√R·δ^(3/2).
  const Material st{"steel", 210e9, 0.3, 7850, 1e9};
  const double Es = effective_modulus(st, st);
  EXPECT_NEAR(Es, 210e9 / (2 * (1 - 0.09)), 1e-3);
  const HertzPoint h = hertz_sphere_on_flat(100.0, 0.010, Es);
  EXPECT_NEAR(h.p0, std::cbrt(6 * 100.0 * Es * Es / (kPi * kPi * kPi * 0.01 * 0.01)), 1e-6 * h.p0);
  EXPECT_NEAR(100.0, 4.0 / 3.0 * Es * std::sqrt(0.010) * std::pow(h.delta, 1.5), 1e-9);
  EXPECT_NEAR(h.p0 / 1e9, 1.371, 0.0005);  // 1.371 GPa, hand-computed
}

TEST(Contact, SeedMaterialsPointAndLegacyLineContact) {
  const double Es = effective_modulus(seed001_resin(), seed001_steel());
  EXPECT_NEAR(Es / 1e6, 3141, 0.5);
  // Acceptance B: p₀ = 26.8 MPa at N = 0.365 N (the N of γ = 38.7°).
  const ForceResult f = cam_forces(to_rad(38.7), ForceInputs{}, 2, 0.010, 0.025);
  EXPECT_NEAR(hertz_sphere_on_flat(f.N, 0.006, Es).p0 / 1e6, 26.8, 0.05);
  EXPECT_NEAR(hertz_sphere_on_flat(0.455 * 7.59 + f.N, 0.006, Es).p0 / 1e6, 58.7, 0.05);
  // Acceptance A, legacy line contact: m = 0.455 kg (G/10), b = 5 mm, ρ = 6 mm → 10.73 / 9.04 / 7.47 MPa.
  const double acc[] = {7.59, 5.39, 3.68}, sig[] = {10.73, 9.04, 7.47};
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(line_contact_stress_legacy(0.455 * acc[i], 0.005, 0.006, Es) / 1e6, sig[i], kHalf2);
  // With m = G/9.8 instead: 10.84 / 9.13 / 7.55 (design-equations row 5).
  EXPECT_NEAR(line_contact_stress_legacy(4.55 / 9.8 * 7.59, 0.005, 0.006, Es) / 1e6, 10.84, kHalf2);
}

}  // namespace
}  // namespace tdk::cam

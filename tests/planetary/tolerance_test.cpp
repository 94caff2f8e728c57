// The backlash model of the tolerance study: the arm's torque about the planet centre against its
// closed form for a translating arm (constant ratio), the flank changes at the torque's zeros, and
// the Monte Carlo against the constant-lag case it reduces to when the load keeps one flank.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sample_design.hpp"
#include "tdk/planetary/buildable.hpp"
#include "tdk/planetary/metrics.hpp"
#include "tdk/planetary/train.hpp"

using namespace tdk;
using namespace tdk::planetary;
using test_designs::sample_design;

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
PlantingSpec planting() {
  PlantingSpec s;
  s.surface_y = -0.2;  // below the path's lowest point's neighbourhood, so every metric is defined
  s.tray_edge = Vec2(0.3, 0.2);
  return s;
}
}  // namespace

TEST(FlankLoad, TranslatingArmTorqueMatchesTheClosedForm) {
  // I ≡ 1: the arm keeps its direction θ20 (no angular acceleration) while the planet centre runs on
  // a circle at ω: M_P = m f L2 [−ω² L1 sin(θ1 − θ20) + g cos θ20], θ1 = θ10 − α. At 90 r/min the
  // inertia term outweighs gravity, so the torque changes sign twice per turn.
  const TrainDesign d = sample_design({0.0, 0.0}, 3600);
  const double w = 1.5 * kTwoPi;
  const Trajectory t = trajectory_from_ratio(d, w);
  ToleranceSpec ts;
  ts.arm_mass = 0.8;
  ts.arm_cg_fraction = 0.4;
  const FlankLoad f = flank_load(d, t, ts);
  const double amp = ts.arm_mass * ts.arm_cg_fraction * d.L2;
  for (std::size_t j = 0; j < t.alpha.size(); j += 7) {
    const double th1 = d.theta10 - t.alpha[j];
    const double closed = amp * (-w * w * d.L1 * std::sin(th1 - d.theta20) + ts.gravity * std::cos(d.theta20));
    EXPECT_NEAR(f.torque[j], closed, 1e-12) << j;
  }
  // Zeros: sin(θ1 − θ20) = g cos θ20 / (ω² L1) (|·| < 1 here: two flank changes per turn).
  const double sz = ts.gravity * std::cos(d.theta20) / (w * w * d.L1);
  ASSERT_LT(std::abs(sz), 1.0);
  ASSERT_EQ(f.change_alpha.size(), 2u);
  for (double base : {std::asin(sz), std::numbers::pi - std::asin(sz)}) {
    // α = θ10 − θ20 − base (mod 2π)
    double a = std::fmod(d.theta10 - d.theta20 - base, kTwoPi);
    if (a < 0) a += kTwoPi;
    const double e = std::min(std::abs(f.change_alpha[0] - a), std::abs(f.change_alpha[1] - a));
    EXPECT_LT(e, 1e-6) << a;  // linear interpolation between 0.1° samples
  }
  // ψ′ > 0 and the carrier turns clockwise (direction −1): the planet turns anticlockwise relative to
  // the carrier, so a positive torque loads the drive flank.
  for (std::size_t j = 0; j < t.alpha.size(); ++j) EXPECT_EQ(f.flank[j], f.torque[j] >= 0.0 ? 1 : -1);
}

TEST(ToleranceStudy, WithoutErrorsEveryRunIsTheNominalDesign) {
  const TrainDesign dd = sample_design({0.3, -0.2, 0.1, 0.05}, 3600, true);
  const TrainGears g = build_gears(dd);
  const Trajectory t = trajectory_from_gears(dd, g, kTwoPi);
  ToleranceSpec ts;
  ts.runs = 7;
  ts.backlash = 0.0;
  ts.center_distance_error = 0.0;
  const ToleranceResult r = tolerance_study(dd, g, t, planting(), ts);
  const Metrics m = compute_metrics(dd, g, t, planting());
  EXPECT_LT(r.planting_depth.std, 1e-15);  // the mean of equal numbers, rounded
  EXPECT_DOUBLE_EQ(r.planting_depth.mean, m.planting_depth);
  EXPECT_EQ(r.pushing_angle.min, r.pushing_angle.max);
  EXPECT_NEAR(r.uprightness.mean, m.uprightness, 1e-15);
  EXPECT_EQ(r.nominal_gap, 0.0);
}

TEST(ToleranceStudy, OneLoadedFlankIsAConstantLagOfHalfTheGap) {
  // Gravity far above the inertia terms, with the arm's centre of mass to the right of the planet
  // (cos θ20 > 0): the torque keeps its sign, the drive flank carries the load all cycle and the
  // planet lags by δ = j/(2 r̄2) + j/(2 r̄4) everywhere: the constant-lag retrace.
  TrainDesign d = sample_design({0.3, -0.2}, 3600, true);
  d.theta20 = 0.0;  // the arm points along +x and swings less than 90° either way
  const TrainGears g = build_gears(d);
  const Trajectory t = trajectory_from_gears(d, g, kTwoPi);
  ToleranceSpec ts;
  ts.runs = 3;
  ts.center_distance_error = 0.0;
  ts.gravity = 1e5;
  const ToleranceResult r = tolerance_study(d, g, t, planting(), ts);
  ASSERT_TRUE(r.load.change_alpha.empty());
  ASSERT_EQ(r.load.flank[0], 1);
  double r2 = 0.0, r4 = 0.0;
  for (double v : g.stage1.driven.r) r2 += v / static_cast<double>(g.stage1.driven.r.size());
  for (double v : g.stage2.driven.r) r4 += v / static_cast<double>(g.stage2.driven.r.size());
  const double delta = 0.5 * (ts.backlash / r2 + ts.backlash / r4);
  EXPECT_NEAR(r.nominal_gap, 2 * delta, 1e-15);
  const Metrics m = compute_metrics(d, g, retrace(d, t, -delta, 0.0), planting());
  EXPECT_DOUBLE_EQ(r.planting_depth.mean, m.planting_depth);
  EXPECT_DOUBLE_EQ(r.pushing_angle.mean, m.pushing_angle);
  EXPECT_LT(r.planting_depth.std, 1e-15);  // the mean of equal numbers, rounded
}

TEST(ToleranceStudy, CentreDistanceErrorsOpenTheBacklashAndSpreadTheMetrics) {
  const TrainDesign d = sample_design({0.3, -0.2, 0.1, 0.05}, 3600, true);
  const TrainGears g = build_gears(d);
  const Trajectory t = trajectory_from_gears(d, g, kTwoPi);
  ToleranceSpec ts;
  ts.runs = 50;
  const ToleranceResult a = tolerance_study(d, g, t, planting(), ts);
  EXPECT_GT(a.planting_depth.std, 0.0);
  EXPECT_LE(a.planting_depth.min, a.planting_depth.mean);
  EXPECT_GE(a.planting_depth.max, a.planting_depth.mean);
  // Deterministic: the same seed gives the same bits; another seed other draws.
  const ToleranceResult b = tolerance_study(d, g, t, planting(), ts);
  EXPECT_EQ(a.planting_depth.mean, b.planting_depth.mean);
  EXPECT_EQ(a.hole_width.std, b.hole_width.std);
  ts.seed = 2;
  const ToleranceResult c = tolerance_study(d, g, t, planting(), ts);
  EXPECT_NE(a.planting_depth.mean, c.planting_depth.mean);
}

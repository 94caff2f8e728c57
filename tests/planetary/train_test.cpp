// The gear train against closed forms: constant ratio (circular planetary), closure, arc lengths,
// forward kinematics through the gears against the ratio law.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sample_design.hpp"
#include "tdk/planetary/buildable.hpp"
#include "tdk/planetary/metrics.hpp"
#include "tdk/planetary/train.hpp"

using namespace tdk;
using namespace tdk::planetary;
constexpr double kTwoPi = 2 * std::numbers::pi;

using test_designs::sample_design;

TEST(PlanetaryTrain, ConstantRatioMovesLikeACircularPlanetaryTrain) {
  // I ≡ 1: circular gears, the arm keeps its direction (pure translation on a circle of radius L1).
  TrainDesign d = sample_design({0.0, 0.0}, 720);
  const TrainGears g = build_gears(d);
  EXPECT_NEAR(g.ks, 1.0, 1e-13);                                        // a mean of 720 terms: 720 ε of rounding
  for (double r : g.stage1.driver.r) EXPECT_NEAR(r, d.a12 / 2, 1e-15);  // r1 = a/(1 + 1)
  const Trajectory t = trajectory_from_gears(d, g, kTwoPi);
  for (std::size_t j = 0; j < t.x.size(); j += 17) {
    const double a = t.alpha[j];
    // Closed form: q = A + L1 u(θ10 − α) + L2 u(θ20); RK4 over exact circles is exact to rounding.
    EXPECT_NEAR(t.x[j], d.A.x() + d.L1 * std::cos(d.theta10 - a) + d.L2 * std::cos(d.theta20), 1e-12);
    EXPECT_NEAR(t.y[j], d.A.y() + d.L1 * std::sin(d.theta10 - a) + d.L2 * std::sin(d.theta20), 1e-12);
    EXPECT_NEAR(t.phi[j], d.theta20 + d.clamp_offset, 1e-12);
    // Speed: the clamp moves with the planet centre, |v| = ω L1.
    EXPECT_NEAR(std::hypot(t.vx[j], t.vy[j]), kTwoPi * d.L1, 1e-9);
  }
}

TEST(PlanetaryTrain, GearsCloseAndMeshingArcsMatch) {
  TrainDesign d = sample_design({0.3, -0.2, 0.1, 0.05}, 3600);
  const TrainGears g = build_gears(d);
  // Gear 2 and the planet each turn exactly once per carrier turn (1e-9 of a turn).
  EXPECT_NEAR(g.stage1.driven.turn / kTwoPi, 1.0, 1e-9);
  EXPECT_NEAR(g.stage2.driven.turn / kTwoPi, 1.0, 1e-9);
  // k_s = 1 would not close gear 2 (Cauchy–Schwarz: mean I^(−1/2) < 1).
  EXPECT_LT(g.gear2_turn_ks1, kTwoPi - 1e-3);
  // Rolled arcs agree (O(h²) trapezoid on the driven gear's non-uniform grid: 1e-6 relative).
  for (const auto* p : {&g.stage1, &g.stage2}) {
    const double per = p->driver.perimeter();
    for (std::size_t j = 0; j < p->driver_arc.size(); j += 360)
      EXPECT_NEAR(p->driver_arc[j], p->driven_arc[j], 1e-6 * per);
    // Centre distance: r1 + r2 = a at every sample (algebraic).
    for (std::size_t j = 0; j < p->driver.r.size(); j += 97)
      EXPECT_NEAR(p->driver.r[j] + p->driven.r[j], p->center_distance, 1e-15);
  }
}

TEST(PlanetaryTrain, KinematicsThroughTheGearsMatchTheRatioLaw) {
  TrainDesign d = sample_design({0.3, -0.2, 0.1, 0.05}, 3600);
  const TrainGears g = build_gears(d);
  const Trajectory tg = trajectory_from_gears(d, g, kTwoPi);
  const Trajectory tr = trajectory_from_ratio(d, kTwoPi);
  double worst = 0.0;
  for (std::size_t j = 0; j < tg.x.size(); ++j)
    worst = std::max(worst, std::hypot(tg.x[j] - tr.x[j], tg.y[j] - tr.y[j]));
  // Rolling the interpolated pitch curves (RK4, cubic splines, 3600 steps) reproduces ψ to ~1e-7 rad,
  // i.e. 0.2 m × 1e-7 = 2e-8 m; 1e-6 m (1 µm) leaves room and is far below any tolerance.
  EXPECT_LT(worst, 1e-6);
}

TEST(PlanetaryTrain, VelocityIsTheDerivativeOfPosition) {
  TrainDesign d = sample_design({0.3, -0.2}, 3600);
  const Trajectory t = trajectory_from_ratio(d, kTwoPi);
  const double h = kTwoPi / 3600 / kTwoPi;  // time step at ω = 2π
  for (std::size_t j = 1; j + 1 < t.x.size(); j += 300) {
    // Central difference, O(h²) with h = 2.8e-4 s: 1e-5 m/s.
    EXPECT_NEAR((t.x[j + 1] - t.x[j - 1]) / (2 * h), t.vx[j], 1e-5);
    EXPECT_NEAR((t.vy[j + 1] - t.vy[j - 1]) / (2 * h), t.ay[j], 1e-2);
  }
}

TEST(PlanetaryMetrics, DepthAndHoleWidthOfACircularDipAreItsSagittaAndChord) {
  // Constant ratio: the clamp moves on a circle of radius L1. With the machine at rest the hole
  // width (x-extent of the path below the surface) is the chord at that depth.
  TrainDesign d = sample_design({0.0, 0.0}, 3600);
  d.pose_alpha = std::vector<double>(10, 0.0);
  const TrainGears g = build_gears(d);
  const Trajectory t = trajectory_from_ratio(d, kTwoPi);
  PlantingSpec s;
  s.surface_y = d.A.y() + d.L2 * std::sin(d.theta20) - 0.9 * d.L1;  // 0.1 L1 above the lowest point
  s.forward_speed = 0.0;
  const Metrics m = compute_metrics(d, g, t, s);
  EXPECT_NEAR(m.planting_depth, 0.1 * d.L1, 1e-6);  // sampled minimum within L1(1 − cos(π/3600)) ≈ 3e-8
  // Static chord of a circle at depth 0.1 L1: 2 L1 sin(acos(0.9)); sampling error ≤ one step (1.6e-4 m).
  EXPECT_NEAR(m.hole_width, 2 * d.L1 * std::sin(std::acos(0.9)), 2e-4);
}

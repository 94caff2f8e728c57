// The path metrics against hand computations (a circular clamp path), the seedling-box distance
// case by case, the requirement violation used by the search, and the search enforcing a
// requirement that the unconstrained optimum violates.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sample_design.hpp"
#include "tdk/core/units.hpp"
#include "tdk/planetary/buildable.hpp"
#include "tdk/planetary/metrics.hpp"

using namespace tdk;
using namespace tdk::planetary;

namespace {
constexpr double kPi = std::numbers::pi;
}

TEST(SeedlingBox, SignedDistanceToTheQuarterPlaneCaseByCase) {
  PlantingSpec s;
  s.tray_angle = kPi / 2;  // a vertical face: the box is {x ≥ 0, y ≥ 0} for the edge at the origin
  const Vec2 e(0.0, 0.0);
  EXPECT_NEAR(tray_distance(s, e, Vec2(-0.003, 0.004)), 0.003, 1e-15);   // in front of the face
  EXPECT_NEAR(tray_distance(s, e, Vec2(-0.003, -0.004)), 0.005, 1e-15);  // nearest the edge: 3-4-5
  EXPECT_NEAR(tray_distance(s, e, Vec2(0.001, -0.002)), 0.002, 1e-15);   // below the lower edge
  EXPECT_NEAR(tray_distance(s, e, Vec2(0.002, 0.005)), -0.002, 1e-15);   // inside: 2 mm behind the face
  // At the seed's 55°: edge + 3u + 4n is 4 in front, edge − 3u + 4n is 5 from the edge.
  s.tray_angle = units::to_rad(55.0);
  const Vec2 u(std::cos(s.tray_angle), std::sin(s.tray_angle)), n(-u.y(), u.x());
  const Vec2 e2(0.2, 0.05);
  EXPECT_NEAR(tray_distance(s, e2, e2 + 0.003 * u + 0.004 * n), 0.004, 1e-15);
  EXPECT_NEAR(tray_distance(s, e2, e2 - 0.003 * u + 0.004 * n), 0.005, 1e-15);
  EXPECT_NEAR(tray_distance(s, e2, e2 + 0.010 * u - 0.004 * n), -0.004, 1e-15);
}

TEST(PathMetrics, CircularPathAgainstHandComputation) {
  // x = R sin α, y = −R cos α (lowest at α = 0), clamp angle φ = 0.2 + α/2, m = 3600 samples.
  const std::size_t m = 3600;
  const double R = 0.1;
  std::vector<double> x(m), y(m), phi(m);
  for (std::size_t j = 0; j < m; ++j) {
    const double a = 2 * kPi * static_cast<double>(j) / m;
    x[j] = R * std::sin(a);
    y[j] = -R * std::cos(a);
    phi[j] = 0.2 + 0.5 * a;
  }
  PlantingSpec s;
  s.forward_speed = 0.0;  // static: the hole is the circle's chord
  const double ts = units::to_rad(30.0);
  s.surface_y = -R * std::cos(ts);
  s.tray_angle = kPi / 2;
  s.tray_edge = Vec2(R + 0.01, -0.05);
  PoseSamples js;
  js.pick = 900;       // α = 90°
  js.pick_end = 1200;  // α = 120°
  js.hole_a = js.hole_b = 0;
  js.pick_start = 3000;  // α = 300°
  Metrics mt;
  path_metrics(x.data(), y.data(), phi.data(), m, js, s, 2 * kPi, mt);
  // Samples hit exactly: 1e-12 is rounding of sin/cos.
  EXPECT_NEAR(mt.picking_angle, 0.2 + kPi / 4, 1e-12);
  EXPECT_NEAR(mt.picking_depth, 2 * R * std::sin(units::to_rad(15.0)), 1e-12);  // chord over 30°
  EXPECT_NEAR(mt.lowest_y, -R, 1e-15);
  EXPECT_NEAR(mt.pushing_angle, 0.2, 1e-15);
  EXPECT_NEAR(mt.angle_difference, 0.2 - (0.2 + kPi / 4), 1e-12);
  EXPECT_NEAR(mt.planting_depth, R * (1 - std::cos(ts)), 1e-15);
  // Seedling axis: normal to the face at picking (the face is at 90° here, so the axis is at 0°), then
  // turned with the clamp by φ(lowest) − φ(q1) = 0.2 − (0.2 + π/4) = −45°: 45° to the ground.
  EXPECT_NEAR(mt.uprightness, kPi / 4, 1e-12);
  // Hole: chord 2R sin 30° = R; the crossings are interpolated on 0.1° steps: error ≤ R h²/8 ≈ 4e-8 m.
  EXPECT_NEAR(mt.hole_width, R, 1e-7);
  // Box {x ≥ R + 10 mm, y ≥ −50 mm}: on α ∈ [120°, 300°] the closest point is α = 120° (y = 50 mm).
  EXPECT_NEAR(mt.tray_clearance, R + 0.01 - R * std::sin(units::to_rad(120.0)), 1e-12);
  // The seed's tray (55°) and a seedling turned by −57° (Table 2: q1 2.39°, q6 −54.61°): 88°.
  s.tray_angle = units::to_rad(55.0);
  for (std::size_t j = 0; j < m; ++j) phi[j] = units::to_rad(2.39);
  phi[0] = units::to_rad(-54.61);  // the lowest point
  path_metrics(x.data(), y.data(), phi.data(), m, js, s, 2 * kPi, mt);
  EXPECT_NEAR(units::to_deg(mt.uprightness), 90.0 - 2.0, 1e-9);
  // q3 between samples: half a sample later, the chord ends on the midpoint of samples 1200 and
  // 1201 (at radius R cos(0.05°), direction 120.05°); a quarter earlier, a quarter of the way back.
  js.pick_end_offset = 0.5;
  path_metrics(x.data(), y.data(), phi.data(), m, js, s, 2 * kPi, mt);
  const double am = units::to_rad(120.05), rm = R * std::cos(units::to_rad(0.05));
  EXPECT_NEAR(mt.picking_depth, std::hypot(rm * std::sin(am) - x[900], -rm * std::cos(am) - y[900]), 1e-12);
  js.pick_end_offset = -0.25;
  path_metrics(x.data(), y.data(), phi.data(), m, js, s, 2 * kPi, mt);
  const double xq = 0.75 * x[1200] + 0.25 * x[1199], yq = 0.75 * y[1200] + 0.25 * y[1199];
  EXPECT_NEAR(mt.picking_depth, std::hypot(xq - x[900], yq - y[900]), 1e-12);
}

TEST(PathMetrics, HoleWidthOnTheDynamicPathAddsTheDrift) {
  // A V-shaped dip: y = |α − π| k − d below the surface 0; x = 0 (the clamp only moves vertically),
  // so the dynamic hole is the machine's travel while the clamp is below the surface: v · Δt.
  const std::size_t m = 720;
  std::vector<double> x(m, 0.0), y(m), phi(m, 0.0);
  const double depth = 0.02, k = 0.1;  // m, m per rad
  for (std::size_t j = 0; j < m; ++j) y[j] = k * std::abs(2 * kPi * static_cast<double>(j) / m - kPi) - depth;
  PlantingSpec s;
  s.surface_y = 0.0;
  s.forward_speed = 0.6;
  const double omega = 2 * kPi;  // 1 s per turn
  Metrics mt;
  path_metrics(x.data(), y.data(), phi.data(), m, PoseSamples{0, 10, 0, 0, 700}, s, omega, mt);
  // Below the surface for |α − π| < d/k = 0.2 rad, i.e. 0.4 rad of carrier turn = 0.4/ω s.
  // Linear interpolation is exact on a V (y linear between samples).
  EXPECT_NEAR(mt.hole_width, 0.6 * 0.4 / omega, 1e-12);
  EXPECT_NEAR(mt.planting_depth, depth, 1e-15);
}

TEST(Requirements, ViolationCountsOnlyTheEnforcedOnesWithTheirMargin) {
  Metrics m;
  m.picking_angle = units::to_rad(2.0);
  m.pushing_angle = units::to_rad(45.0);
  m.angle_difference = units::to_rad(43.0);
  m.picking_depth = 0.035;
  m.planting_depth = 0.020;
  m.hole_width = 0.010;
  m.uprightness = units::to_rad(80.0);
  m.tray_clearance = 0.003;
  m.gearbox_radius = 0.12;
  Requirements r;
  r.pushing_angle_min = units::to_rad(50.0);                 // exact (the defaults are printed to 1e-10 rad)
  const double w = 1e-3 / units::deg.to_si;                  // 1 mm per degree
  EXPECT_EQ(requirement_violation(m, r, w, 0.0, 0.0), 0.0);  // nothing enforced
  r.enforce = 1u << kPushingAngle;
  EXPECT_NEAR(requirement_violation(m, r, w, 0.0, 0.0), 5e-3, 1e-15);  // 5° short: 5 mm
  EXPECT_NEAR(requirement_violation(m, r, w, units::to_rad(0.25), 0.0), 5.25e-3, 1e-15);
  r.enforce |= 1u << kPickingDepth;
  EXPECT_NEAR(requirement_violation(m, r, w, 0.0, 0.0), 5e-3 + 5e-3, 1e-15);
  r.enforce = 1u << kPlantingDepth | 1u << kHoleWidth | 1u << kUprightness | 1u << kTrayClearance | 1u << kPickingAngle;
  EXPECT_EQ(requirement_violation(m, r, w, 0.0, 0.0), 0.0);  // all of these hold
  // A 4 mm margin bites on the clearance only (3 mm): 1 mm; planting depth 20 mm stays inside 19 … 21.
  EXPECT_NEAR(requirement_violation(m, r, w, 0.0, 0.004), 0.001, 1e-15);
  const CheckList c = requirement_checks(m, r);
  ASSERT_NE(c.find("planetary.uprightness"), nullptr);
  EXPECT_TRUE(c.find("planetary.uprightness")->pass);
  EXPECT_NE(c.find("planetary.tray_clearance")->note.find("enforced"), std::string::npos);
  EXPECT_FALSE(c.find("planetary.pushing_angle")->pass);
  EXPECT_EQ(c.find("planetary.pushing_angle")->note.find("enforced"), std::string::npos);
}

TEST(Requirements, TheSearchMeetsAnEnforcedBoundTheFreeOptimumMisses) {
  // Poses from a known mechanism (reachable exactly); the free search's clamp at q1 has the known
  // mechanism's angle. Enforcing a picking-angle window that excludes it must move the design into
  // the window (with the search's margin), at a price in pose error.
  const TrainDesign d = test_designs::sample_design({0.3, -0.2}, 3600);
  const auto psi = relative_rotation(d.inv_ratio);
  std::vector<Pose> q;
  for (int j : {0, 400, 850, 1300, 1700, 2100, 2600, 3000, 3400})
    q.push_back(clamp_pose(d, 2 * kPi * j / 3600, psi[static_cast<std::size_t>(j)]));
  BuildableOptions o;
  o.harmonics = 2;
  o.max_gearbox_radius = 1.0;
  o.max_below_lowest = 1.0;
  o.max_slope = 1.4;
  o.ratio_min = 0.1;
  o.ratio_max = 10.0;
  o.samples = 180;
  o.final_samples = 720;
  o.generations = 150;
  o.starts = 1;
  o.planting.picking_pose = 0;
  o.planting.picking_end_pose = 2;
  o.planting.hole_pose_a = 4;
  o.planting.hole_pose_b = 5;
  o.planting.picking_start_pose = 8;
  o.planting.planting_pose = 5;
  const double phi1 = q[0].phi;
  o.requirements.picking_angle_min = phi1 + units::to_rad(3.0);
  o.requirements.picking_angle_max = phi1 + units::to_rad(10.0);
  o.requirements.enforce = 1u << kPickingAngle;
  const BuildableResult r = synthesize_buildable(q, o);
  EXPECT_EQ(r.requirement_penalty, 0.0);
  EXPECT_GE(r.search_metrics.picking_angle, o.requirements.picking_angle_min);
  EXPECT_LE(r.search_metrics.picking_angle, o.requirements.picking_angle_max);
  // The clamp angle at q1 is now ≥ 3° off the pose: the angle error there is at least 3°.
  EXPECT_GE(std::abs(r.residuals[0].angle_error), units::to_rad(3.0) - 1e-9);
}

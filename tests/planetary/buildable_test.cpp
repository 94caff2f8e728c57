// Buildable synthesis: poses from a known mechanism recovered exactly, noisy poses within the noise,
// the reported Table 2 design checked as a certificate, and the objective against a direct evaluation.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"
#include "tdk/optim/random.hpp"
#include "tdk/planetary/buildable.hpp"

using namespace tdk;
using namespace tdk::planetary;

namespace {
struct Known {
  TrainDesign d;
  std::vector<double> f = {0.3, -0.2, 0.1, 0.05};
  std::vector<Pose> q;
};
Known known(double noise) {
  Known k;
  k.d.A = Vec2(-0.05, 0.02);
  k.d.L1 = 0.09;
  k.d.L2 = 0.2;
  k.d.theta10 = 0.3;
  k.d.theta20 = -1.1;
  k.d.clamp_offset = 0.5;
  k.d.inv_ratio = inv_ratio_from_fourier(k.f, 3600);
  const auto psi = relative_rotation(k.d.inv_ratio);
  std::uint64_t n = 0;
  for (int j : {0, 400, 850, 1300, 1700, 2100, 2600, 3000, 3400}) {
    Pose p = clamp_pose(k.d, 2 * std::numbers::pi * j / 3600, psi[static_cast<std::size_t>(j)]);
    p.x += noise * (2 * optim::counter_uniform(5, 0, n++) - 1);
    p.y += noise * (2 * optim::counter_uniform(5, 0, n++) - 1);
    k.q.push_back(p);
  }
  return k;
}
BuildableOptions loose() {
  BuildableOptions o;
  o.harmonics = 2;
  o.max_gearbox_radius = 1.0;  // the known mechanism is not bound by the seed's limits
  o.max_below_lowest = 1.0;
  o.max_slope = 1.4;
  o.ratio_min = 0.1;
  o.ratio_max = 10.0;
  o.planting.picking_start_pose = 8;  // nine poses: the last one starts the working stroke
  return o;
}
}  // namespace

TEST(BuildableSynthesis, KnownMechanismIsRecoveredToMachinePrecision) {
  const Known k = known(0.0);
  // Start 1 mm / 0.01 rad / 0.01 off in every variable.
  TrainDesign d = k.d;
  d.A += Vec2(1e-3, -1e-3);
  d.L1 += 1e-3;
  d.L2 -= 1e-3;
  d.theta10 += 0.01;
  d.theta20 -= 0.01;
  d.clamp_offset += 0.01;
  std::vector<double> f = k.f;
  for (double& v : f) v += 0.01;
  const BuildableResult r = refine_design(k.q, d, f, loose());
  // Machine precision for 0.2 m lengths after ~10 Gauss–Newton steps: 1e-10 m.
  EXPECT_LT(r.max_position_error, 1e-10);
  EXPECT_LT(r.max_angle_error, 1e-9);
  EXPECT_NEAR(r.design.L1, k.d.L1, 1e-9);
  EXPECT_NEAR(r.design.A.x(), k.d.A.x(), 1e-9);
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(r.fourier[i], k.f[i], 1e-7);
}

TEST(BuildableSynthesis, NoisyPosesAreFittedWithinTheNoise) {
  const double noise = 0.5e-3;  // ±0.5 mm uniform on x and y
  const Known k = known(noise);
  const BuildableResult r = refine_design(k.q, k.d, k.f, loose());
  // The true mechanism misses each pose by at most √2 × 0.5 mm; the fit can only do better.
  EXPECT_LE(r.objective, std::sqrt(2.0) * noise + 1e-12);
  EXPECT_NEAR(r.design.L1, k.d.L1, 2e-3);  // parameters stay within a few noise levels
}

TEST(BuildableSynthesis, AMetricPoseThatDoesNotExistIsAnInputErrorNamingItsKey) {
  // Nine poses, and the default q10 as the start of the working stroke: refused, never read past the end.
  const Known k = known(0.0);
  BuildableOptions o = loose();
  o.planting.picking_start_pose = 9;
  try {
    (void)refine_design(k.q, k.d, k.f, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].key, "planting.picking_start_pose");
    EXPECT_NE(e.problems()[0].message.find("there are 9 poses"), std::string::npos) << e.problems()[0].message;
  }
}

TEST(BuildableSynthesis, TheReportedTable2DesignIsACertificateBelow17point5mm) {
  // The design `tdk planetary synth examples/seed002_buildable.toml` reports (seed 1), as written in
  // its design.toml; re-evaluated here with the seed's constraints (defaults).
  TrainDesign d;
  d.A = Vec2(units::from_mm(-124.60375139557111), units::from_mm(-134.43198500723463));
  d.L1 = units::from_mm(92.031529951611816);
  d.L2 = units::from_mm(271.69568199354893);
  d.theta10 = units::to_rad(15.31179612143174);
  d.theta20 = units::to_rad(36.603546848218521);
  d.clamp_offset = units::to_rad(-39.213569106131551);
  const std::vector<double> f = {-0.070022122636189746, -0.23087496180984504,  0.49978204630425171,
                                 0.095096696638933775,  -0.046634238082144598, -0.071918048629650302,
                                 0.21976550166408901,   0.13647526775463534};
  const BuildableOptions o;
  const BuildableResult r = evaluate_design(table2_poses(), d, f, o);
  EXPECT_LT(units::to_mm(r.objective), 17.5);   // the target (notes' best: 17.1 mm)
  EXPECT_GT(units::to_mm(r.objective), 12.98);  // the notes' lower bound over every ratio function
  EXPECT_LE(r.penalty, 0.0);                    // every constraint holds
  EXPECT_GE(r.ratio_min, 0.4);
  EXPECT_LE(r.ratio_max, 2.5);
  EXPECT_LE(r.max_slope, units::to_rad(30.0));
  EXPECT_LT(r.gearbox_radius, 0.150);
}

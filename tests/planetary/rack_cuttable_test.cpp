// The tooth checks as constraints of the buildable search (`buildable.rack_cuttable`): the search's
// own curvature of the four pitch curves (exact derivatives of the ratio's harmonics) against the
// curvature of the pitch curves the gears are built with (tdk::gears, sampled and differentiated on
// their own grids), and a synthesis of the paper's requirements study whose gears then pass the
// rack's checks: convex everywhere, no radius of curvature below m·h_a*/sin²α.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "common/paths.hpp"
#include "sample_design.hpp"
#include "tdk/gears/noncircular.hpp"
#include "tdk/io/study.hpp"
#include "tdk/planetary/buildable.hpp"
#include "tdk/planetary/study.hpp"
#include "tdk/planetary/study_run.hpp"
#include "tdk/planetary/train.hpp"

using namespace tdk;
using namespace tdk::planetary;

namespace {
// Largest and smallest curvature (1/m) over the four pitch curves of the built gears.
std::pair<double, double> built_curvature(const TrainGears& g) {
  double kmax = -std::numeric_limits<double>::infinity(), kmin = std::numeric_limits<double>::infinity();
  for (const gears::PitchCurve* c : pitch_curves(g))
    for (double k : c->curvature()) kmax = std::max(kmax, k), kmin = std::min(kmin, k);
  return {kmax, kmin};
}
}  // namespace

TEST(RackCuttable, TheSearchsCurvatureIsTheBuiltGearsCurvature) {
  // Five ratio laws; the last two (strong second and third harmonics) give some gear a concave part.
  const std::vector<std::vector<double>> laws = {{0.3, 0.1, 0.05, -0.02},
                                                 {0.45, -0.2, 0.1, 0.08, -0.04, 0.03},
                                                 {0.2, 0.1, 0.05, 0.02, 0.12, -0.1},
                                                 {0.5, 0.0, 0.0, 0.3, 0.25, 0.0},
                                                 {0.3, 0.0, 0.0, 0.0, 0.0, 0.3}};
  io::Study poses = io::Study::parse(test_designs::kTable2Poses, "poses.toml");
  const std::vector<Pose> q = parse_study(poses).poses;
  int concave = 0;
  for (const auto& f : laws) {
    BuildableOptions o;
    o.harmonics = static_cast<int>(f.size() / 2);
    o.final_samples = 3600;
    o.min_curvature_radius = 1.0;  // the ratios then read the curvature itself, 1/m
    TrainDesign d = test_designs::sample_design(f, o.final_samples, true);
    d.a12 = o.a12;
    const BuildableResult r = evaluate_design(q, d, f, o);
    const auto [kmax, kmin] = built_curvature(build_gears(r.design));
    concave += kmin < 0.0;
    // The built curves are sampled on each gear's own grid (stage 2 resampled) and differentiated
    // numerically; the search's derivatives are exact on the carrier grid.
    EXPECT_NEAR(r.curvature_ratio_max, kmax, 2e-3 * std::abs(kmax));
    EXPECT_NEAR(r.curvature_ratio_min, kmin, 2e-3 * std::abs(kmax));
  }
  EXPECT_EQ(concave, 2);  // both signs of the smallest curvature are compared
}

TEST(RackCuttable, ASynthesisOfThePapersRequirementsGivesGearsARackCanCut) {
  io::Study st = io::Study::load(std::filesystem::path(TDK_SOURCE_DIR) / "examples/seed002_requirements.toml",
                                 {{"buildable.rack_cuttable", "true"},
                                  {"buildable.generations", "150"},
                                  {"buildable.starts", "1"},
                                  {"requirements.price", "false"},
                                  {"tolerance.runs", "5"}});
  const StudySpec s = parse_study(st);
  const double sa = std::sin(s.gears.pressure_angle);
  const double limit = s.gears.module * s.teeth.cut.tooth.addendum / (sa * sa);
  EXPECT_NEAR(s.build.min_curvature_radius, limit, 1e-15);
  EXPECT_NEAR(limit, 1.5e-3 / std::pow(std::sin(20.0 * std::numbers::pi / 180.0), 2), 1e-12);  // the study's m, α
  const SynthesisRun r = synthesize(s);
  EXPECT_LE(r.search.curvature_ratio_max, 1.0);
  EXPECT_GT(r.search.curvature_ratio_min, 0.0);
  // Through the gears as they are built and cut (the independent path).
  for (const auto& c : r.design.cutting) {
    EXPECT_TRUE(c.concave_ranges.empty());
    EXPECT_GE(c.min_convex_radius, limit * (1.0 - 1e-3));
    EXPECT_FALSE(c.undercut);
  }
  // The generated teeth: no gear undercut, none concave; the verdict follows from the checks.
  const DesignVerdict& v = r.verdict();
  int tooth_checks = 0;
  for (const auto& c : v.checks) {
    if (c.id != CheckId::kTooth) continue;
    ++tooth_checks;
    const std::string& id = c.check.id;
    if (id.find(".undercut") != std::string::npos || id.find(".concave") != std::string::npos ||
        id.find(".outline") != std::string::npos) {
      EXPECT_TRUE(c.check.pass) << id << ": " << c.check.note;
    }
  }
  EXPECT_GT(tooth_checks, 0);
}

TEST(RackCuttable, TheSameStudyWithoutTheKeyLeavesTheCurvatureFree) {
  io::Study st = io::Study::load(std::filesystem::path(TDK_SOURCE_DIR) / "examples/seed002_requirements.toml");
  EXPECT_EQ(parse_study(st).build.min_curvature_radius, 0.0);
}

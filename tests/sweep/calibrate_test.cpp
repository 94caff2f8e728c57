// tdk dem calibrate on a hidden truth: the virtual repose test is run once with parameters only this
// test knows (sliding friction 0.43, rolling friction 0.07); the calibration sees only the two
// measured figures (angle of repose, solid fraction) and the parameter ranges, and must find
// parameters that reproduce both figures within their stated uncertainty. The parameter error is
// recorded, not asserted: sliding and rolling friction both steepen the heap, so one heap cannot
// tell them apart (the ridge of equal repose angles), which is what a calibration paper reports too.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "common/paths.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/sweep/calibrate.hpp"

namespace tdk::sweep {
namespace {

namespace fs = std::filesystem;

TEST(Calibration, RecoversParametersThatReproduceAHiddenTruth) {
  // About 30 DEM runs of 500 spheres: a minute of CPU optimised, far more under the sanitizers.
  if (std::getenv("TDK_SANITIZED")) GTEST_SKIP() << "DEM calibration is too slow under the sanitizers";
  const fs::path d = fs::temp_directory_path() / ("tdk_calibrate_test_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  io::write_file_atomic(d / "test.toml",
                        io::read_file(fs::path(TDK_SOURCE_DIR) / "examples" / "dem_calibrate_repose.toml"));

  // The truth: the hidden parameters, measured as a laboratory measures, the mean of three heaps
  // (three packings: the single-heap spread is about 0.8° and 0.01 here).
  double repose = 0, phi = 0;
  for (int seed : {101, 102, 103}) {
    const fs::path o = d / ("truth" + std::to_string(seed));
    const std::string cmd = std::string("'") + TDK_CLI_PATH + "' dem run '" + (d / "test.toml").string() +
                            "' --set 'dem.pair[0].friction=0.43' --set 'dem.pair[0].rolling_friction=0.07' --seed " +
                            std::to_string(seed) + " -q -o '" + o.string() + "' > /dev/null 2>&1";
    ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0);
    const auto truth = nlohmann::json::parse(io::read_file(o / "summary.json"));
    repose += truth["measures"]["repose_angle_deg"].get<double>() / 3;
    phi += truth["measures"]["solid_fraction"].get<double>() / 3;
  }

  CalibrationPlan c;
  c.file = (d / "calibration.toml").string();
  c.base_study = d / "test.toml";
  c.noun = "dem";
  c.verb = "run";
  c.seed = 7;
  c.verify_runs = 3;
  c.ascent_steps = 3;
  // Uncertainties: about twice the spread of this small heap over packings (0.8° and 0.01 per run).
  c.targets = {Target{"repose", "/measures/repose_angle_deg", "deg", repose, 1.5},
               Target{"solid_fraction", "/measures/solid_fraction", "", phi, 0.02}};
  Factor mu_s, mu_r;
  mu_s.name = "mu_s";
  mu_s.key = "dem.pair[0].friction";
  mu_s.low = 0.2;
  mu_s.high = 0.8;
  mu_r.name = "mu_r";
  mu_r.key = "dem.pair[0].rolling_friction";
  mu_r.low = 0.01;
  mu_r.high = 0.2;
  c.parameters = {mu_s, mu_r};
  LaunchOptions launch;
  launch.executable = TDK_CLI_PATH;
  launch.workers = 2;
  const CalibrationResult r = calibrate(c, d / "out", launch, RunOptions{});

  EXPECT_EQ(r.summary.status, Status::kConverged) << r.summary.message;
  ASSERT_EQ(r.verified_mean.size(), 2u);
  EXPECT_NEAR(r.verified_mean[0], repose, 1.5);
  EXPECT_NEAR(r.verified_mean[1], phi, 0.02);
  EXPECT_FALSE(r.selected.empty());
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GE(r.optimum[i], c.parameters[i].low);
    EXPECT_LE(r.optimum[i], c.parameters[i].high);
  }
  RecordProperty("mu_s_error", std::to_string(r.optimum[0] - 0.43));
  RecordProperty("mu_r_error", std::to_string(r.optimum[1] - 0.07));
  std::printf(
      "hidden truth mu_s 0.43, mu_r 0.07 -> calibrated %.3f, %.3f (repose %.2f deg, phi %.4f; verified %.2f, %.4f)\n",
      r.optimum[0], r.optimum[1], repose, phi, r.verified_mean[0], r.verified_mean[1]);
  fs::remove_all(d);
}

}  // namespace
}  // namespace tdk::sweep

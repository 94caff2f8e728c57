// The [dem] study section: a valid study parses; bad input (unknown material pair, a time step
// above the stability limit, a particle larger than the cell grid allows) is an input error naming
// the key; the CLI exits 2 and writes nothing. `tdk dem bench` prints the benchmark JSON.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/dem_study.hpp"
#include "tdk/core/error.hpp"
#include "tdk/dem/spec.hpp"
#include "tdk/io/atomic_file.hpp"

namespace tdk::dem {
namespace {

const std::string kStudy = tdk::test::dem_header({.time_step_s = 1e-5,
                                                  .duration_s = 0.01,
                                                  .domain_min_mm = {-10, -10, 0},
                                                  .domain_max_mm = {10, 10, 40},
                                                  .restitution = 0.3,
                                                  .soil_pair_keys = "rolling = \"cdt\"\nrolling_friction = 0.1\n",
                                                  .dem_keys = "impact_speed_m_per_s = 0.5\n"}) +
                           R"([[dem.particles]]
kind = "lattice"
material = "soil"
min_mm = [-8, -8, 2]
max_mm = [8, 8, 20]
radius_mm = 1

[[dem.wall]]
name = "floor"
point_mm = [0, 0, 0]
normal = [0, 0, 1]
material = "steel"
)";

std::vector<Problem> problems_of(const std::string& text, io::Overrides o = {}) {
  io::Study st = io::Study::parse(text, "t.toml", o);
  DemSpec d = parse_dem_spec(st.root(), ".", 1);
  validate_dem_spec(d, st.root());
  try {
    st.finish();
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

bool mentions(const std::vector<Problem>& ps, const std::string& key, const std::string& text) {
  for (const auto& p : ps)
    if (p.key == key && p.message.find(text) != std::string::npos) return true;
  return false;
}

TEST(DemSpec, ParsesAValidStudyIntoSiUnits) {
  io::Study st = io::Study::parse(kStudy, "t.toml");
  DemSpec d = parse_dem_spec(st.root(), ".", 1);
  const auto w = validate_dem_spec(d, st.root());
  EXPECT_TRUE(w.empty()) << (w.empty() ? "" : w.front());
  EXPECT_NO_THROW(st.finish());
  EXPECT_DOUBLE_EQ(d.model.skin, 3e-4);
  EXPECT_DOUBLE_EQ(d.model.materials[0].youngs_modulus, 5e6);
  EXPECT_EQ(d.model.pair(0, 0).rolling, RollingModel::kCdt);
  EXPECT_EQ(d.model.pair(0, 1).rolling, RollingModel::kNone);
  EXPECT_EQ(d.model.combo, ModelCombo::kMixed);
  EXPECT_GT(d.particles.size(), 100u);
}

TEST(DemSpec, RefusesAnUnknownMaterialPair) {
  std::string text = kStudy;
  const auto at = text.find("[[dem.pair]]\nmaterials = [\"soil\", \"steel\"]");
  text.erase(at, std::string("[[dem.pair]]\nmaterials = [\"soil\", \"steel\"]\nrestitution = 0.3\n").size());
  EXPECT_TRUE(mentions(problems_of(text), "dem.pair", "no contact parameters for materials 'soil' and 'steel'"));
}

TEST(DemSpec, RefusesATimeStepAboveTheRayleighTime) {
  // T_R of a 1 mm soil sphere is 9.5e-5 s.
  EXPECT_TRUE(
      mentions(problems_of(kStudy, {{"dem.time_step_s", "2e-4"}}), "dem.time_step_s", "exceeds the Rayleigh time"));
  EXPECT_TRUE(problems_of(kStudy, {{"dem.time_step_s", "2e-4"}, {"dem.allow_large_time_step", "true"}}).empty());
}

TEST(DemSpec, WarnsAboveTwentyPercentOfTheRayleighTime) {
  io::Study st = io::Study::parse(kStudy, "t.toml", {{"dem.time_step_s", "3e-5"}});
  DemSpec d = parse_dem_spec(st.root(), ".", 1);
  const auto w = validate_dem_spec(d, st.root());
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w[0].find("Rayleigh"), std::string::npos);
}

TEST(DemSpec, RefusesAParticleLargerThanTheGridAllows) {
  EXPECT_TRUE(mentions(problems_of(kStudy, {{"dem.domain_max_mm", "[10, 10, 1.5]"}}), "dem.domain_min_mm",
                       "cell grid cannot hold it"));
}

using tdk::test::run_tdk;

TEST(DemCli, BadStudyExitsTwoAndWritesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "tdk_dem_cli_bad";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  io::write_file_atomic(dir / "bad.toml", kStudy);
  const auto out = dir / "out";
  const auto r =
      run_tdk({"dem", "run", (dir / "bad.toml").string(), "--set", "dem.time_step_s=1e-3", "-q", "-o", out.string()});
  EXPECT_EQ(r.rc, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}

TEST(DemCli, RunWritesFramesSeriesAndCheckpoint) {
  const auto dir = std::filesystem::temp_directory_path() / "tdk_dem_cli_run";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  io::write_file_atomic(dir / "s.toml", kStudy);
  const auto out = dir / "out";
  const auto r = run_tdk({"dem", "run", (dir / "s.toml").string(), "--set", "dem.output_interval_s=0.005", "-q",
                          "--json", "-o", out.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["steps"], 1000);
  for (const char* f : {"particles.pvd", "particles_000002.vtp", "contacts_000001.vtp", "timeseries.csv", "energy.svg",
                        "checkpoint.bin", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  // Continue from the checkpoint for another 0.01 s: the study tag matches, so it runs.
  EXPECT_EQ(run_tdk({"dem", "run", (dir / "s.toml").string(), "--set", "dem.duration_s=0.02", "-q", "-o",
                     (dir / "out2").string(), "--restart", (out / "checkpoint.bin").string()})
                .rc,
            0);
  std::filesystem::remove_all(dir);
}

// A run cut at 0.005 s and continued into the same folder to 0.01 s writes the time series of the
// straight 0.01 s run, byte for byte: the rows before the checkpoint are kept, none is repeated.
TEST(DemCli, ARestartIntoTheSameFolderContinuesTheTimeSeries) {
  const auto dir = std::filesystem::temp_directory_path() / "tdk_dem_cli_continue";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  io::write_file_atomic(dir / "s.toml", kStudy);
  const auto run = [&](std::vector<std::string> more) {
    std::vector<std::string> a = {"dem", "run", (dir / "s.toml").string(), "-q", "--set", "dem.write_contacts=false"};
    a.insert(a.end(), more.begin(), more.end());
    return run_tdk(a).rc;
  };
  ASSERT_EQ(run({"-o", (dir / "straight").string()}), 0);
  ASSERT_EQ(run({"--duration_s", "0.005", "-o", (dir / "cut").string()}), 0);
  ASSERT_EQ(run({"-o", (dir / "cut").string(), "--restart", (dir / "cut" / "checkpoint.bin").string()}), 0);
  const std::string straight = io::read_file(dir / "straight" / "timeseries.csv");
  EXPECT_EQ(io::read_file(dir / "cut" / "timeseries.csv"), straight);
  EXPECT_GT(std::count(straight.begin(), straight.end(), '\n'), 10);
  const auto a = nlohmann::json::parse(io::read_file(dir / "straight" / "summary.json"));
  const auto b = nlohmann::json::parse(io::read_file(dir / "cut" / "summary.json"));
  EXPECT_EQ(a["state_hash"], b["state_hash"]);
  EXPECT_EQ(b["status"], "completed");
  std::filesystem::remove_all(dir);
}

// A blow-up stops the run cleanly: exit 1, the series so far and a summary that says "failed".
TEST(DemCli, ABlowUpWritesTheSeriesAndAFailedSummary) {
  const auto dir = std::filesystem::temp_directory_path() / "tdk_dem_cli_blowup";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string study = kStudy;
  const std::string at = "radius_mm = 1\n";
  study.replace(study.find(at), at.size(), at + "velocity_m_per_s = [400, 0, 0]\n");  // 4 mm per 10 us step, all alike
  io::write_file_atomic(dir / "s.toml", study);
  const auto r = run_tdk({"dem", "run", (dir / "s.toml").string(), "-q", "-o", (dir / "out").string()});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("blow-up"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(io::read_file(dir / "out" / "summary.json"));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["message"].get<std::string>().find("no checkpoint"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "timeseries.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "run.json"));
  std::filesystem::remove_all(dir);
}

TEST(DemCli, BenchPrintsTheBenchmarkFigures) {
  const auto dir = std::filesystem::temp_directory_path() / "tdk_dem_cli_bench";
  std::filesystem::remove_all(dir);
  const auto r = run_tdk({"dem", "bench", "--steps", "3", "--json", "-q", "-o", dir.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"particle_steps_per_s", "threads", "steps", "particles", "contacts_per_particle"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["particles"], 20000);
  EXPECT_NEAR(j["contacts_per_particle"].get<double>(), 4.4, 0.05);  // the README's settled bed
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tdk::dem

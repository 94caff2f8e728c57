// The `tdk feed` verbs end to end through the CLI: exit codes, JSON on stdout, nothing written on
// an input error, the clear message naming file and key.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/paths.hpp"

namespace {

namespace fs = std::filesystem;

using tdk::test::CliRun;

// `tdk ARGS` through the shared runner (posix_spawn, no shell); `tag` names the test's run.
CliRun cli(const std::string& args, const std::string& /*tag*/) { return tdk::test::run_tdk(args); }

const std::string kStudy = std::string(TDK_SOURCE_DIR) + "/examples/seed003_feed.toml";

fs::path fresh(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("tdk_feed_out_" + tag);
  fs::remove_all(p);
  return p;
}

TEST(FeedCli, LimitsOfThePaperDesignFailAndExit3) {
  const fs::path o = fresh("limits");
  const CliRun r = cli("feed limits " + kStudy + " -q --json -o " + o.string(), "limits");
  EXPECT_EQ(r.rc, 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["all_pass"].get<bool>());
  EXPECT_TRUE(fs::exists(o / "limits.csv"));
  EXPECT_TRUE(fs::exists(o / "audit.csv"));
}

TEST(FeedCli, InsideTheRecomputedWindowsLimitsPass) {
  const CliRun r =
      cli("feed check " + kStudy + " -q --conveyor_speed_mm_per_s 90 --interval_s 8.5 -o " + fresh("check").string(),
          "check");
  EXPECT_EQ(r.rc, 0) << r.out << r.err;
}

TEST(FeedCli, AuditPrintsPaperComputedDifferenceAndReason) {
  const CliRun r = cli("feed audit " + kStudy + " -q --json -o " + fresh("audit").string(), "audit");
  EXPECT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("audit"));
  bool found = false;
  for (const auto& row : j["audit"]["rows"])
    if (row["id"] == "linkage.slot_upper_min_mm") {
      found = true;
      EXPECT_NEAR(row["computed"].get<double>(), 14.64, 0.005);
      EXPECT_EQ(row["verdict"], "differs");
    }
  EXPECT_TRUE(found) << j.dump();
}

TEST(FeedCli, NegativeFrictionIsExit2AndWritesNothing) {
  const fs::path o = fresh("neg");
  const CliRun r = cli("feed simulate " + kStudy + " -q --friction_belt -0.3 -o " + o.string(), "neg");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("block.friction_belt"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(o));
}

TEST(FeedCli, TiltSteeperThanTheBeltHoldsIsExit2ForTheSimulationAndAFailedLimit) {
  const fs::path o = fresh("tilt");
  const CliRun r = cli("feed simulate " + kStudy + " -q --tilt_deg 40 -o " + o.string(), "tilt");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("device.tilt_deg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("arctan"), std::string::npos) << r.err;  // the hint names the bound
  EXPECT_FALSE(fs::exists(o));
  const CliRun l = cli("feed limits " + kStudy + " -q --tilt_deg 40 --json -o " + fresh("tilt_l").string(), "tilt_l");
  EXPECT_EQ(l.rc, 3);
}

TEST(FeedCli, MoreBlocksThanFitIsExit2ForTheSimulationAndAFailedLimit) {
  const fs::path o = fresh("many");
  const CliRun r = cli("feed simulate " + kStudy + " -q --blocks_per_row 9 -o " + o.string(), "many");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("device.blocks_per_row"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(o));
  const CliRun l =
      cli("feed limits " + kStudy + " -q --blocks_per_row 9 --json -o " + fresh("many_l").string(), "many_l");
  EXPECT_EQ(l.rc, 3);
  const auto j = nlohmann::json::parse(l.out);
  bool seen = false;
  for (const auto& c : j["checks"])
    if (c["id"] == "lateral.blocks_per_row") {
      seen = true;
      EXPECT_FALSE(c["pass"].get<bool>());
    }
  EXPECT_TRUE(seen);
}

TEST(FeedCli, SimulateIsTheSameAtOneAndTwoThreads) {
  const std::string base = "feed simulate " + kStudy + " -q --json --replicates 20 --seed 9 ";
  const CliRun a = cli(base + "-j 1 -o " + fresh("j1").string(), "j1");
  const CliRun b = cli(base + "-j 2 -o " + fresh("j2").string(), "j2");
  ASSERT_EQ(a.rc, 0) << a.err;
  ASSERT_EQ(b.rc, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
}

TEST(FeedCli, TimingWritesTheDiagram) {
  const fs::path o = fresh("timing");
  const CliRun r =
      cli("feed timing " + kStudy + " -q --interval_s 8 --conveyor_speed_mm_per_s 100 -o " + o.string(), "timing");
  EXPECT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(o / "timing_diagram.svg"));
  EXPECT_TRUE(fs::exists(o / "timing_events.csv"));
}

TEST(FeedCli, AFlagInMetresPerSecondSquaredReplacesTheStudysMillimetreKey) {
  // The study sets lateral_acceleration_mm_per_s2 = 40; the documented flag of the other unit wins.
  const CliRun r = cli(
      "feed limits " + kStudy + " -q --json --lateral_acceleration_m_per_s2 40 -o " + fresh("accel").string(), "accel");
  EXPECT_EQ(r.rc, 3) << r.err;  // 40 m/s² tips every row at d = 0: the d limit fails
  EXPECT_EQ(r.err.find("unknown"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool seen = false;
  for (const auto& c : j["checks"])
    if (c["id"] == "lateral.frame_bottom_height_mm") {
      seen = true;
      EXPECT_FALSE(c["pass"].get<bool>());
    }
  EXPECT_TRUE(seen);
}

TEST(FeedCli, AnInvalidPushLawIsExit2ForTheLimits) {
  const fs::path o = fresh("law");
  const CliRun r = cli("feed limits " + kStudy + " -q --push_law teleport -o " + o.string(), "law");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("device.push_law"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(o));
}

TEST(FeedCli, TheAuditReasonFollowsTheSlotLength) {
  const CliRun r =
      cli("feed audit " + kStudy + " -q --set device.slot_upper_mm=10 -o " + fresh("slot").string(), "slot");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.find("25 mm passes both"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("10 mm passes the paper's bound but not the computed one"), std::string::npos) << r.out;
}

TEST(FeedCli, OneSigtermStopsALongSimulationWithinASecondWithExit130) {
  const fs::path dir = fresh("sigterm");
  // 100000 loads take several seconds uninterrupted; the signal comes after 0.5 s.
  std::vector<std::string> args = {TDK_CLI_PATH, "feed", "simulate",          kStudy, "-q", "--replicates",
                                   "100000",     "-o",   (dir / "o").string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, TDK_CLI_PATH.c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  // Wait until tdk handles SIGTERM (Linux: the SigCgt mask in /proc), so that a slow start under the
  // sanitizers cannot end it by the default action; then let it run into the simulation.
  auto handles_sigterm = [pid] {
    std::ifstream st("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(st, line);)
      if (line.rfind("SigCgt:", 0) == 0) return ((std::stoull(line.substr(7), nullptr, 16) >> (SIGTERM - 1)) & 1u) != 0;
    return false;
  };
  for (int k = 0; k < 500 && !handles_sigterm(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  // One signal stops the run within 1 s (the release build takes ~0.05 s); the sanitizer build, whose
  // every replicate runs ~20 times slower, gets 3 s.
  EXPECT_LT(ms, std::getenv("TDK_SANITIZED") ? 3000.0 : 1000.0);
  EXPECT_FALSE(fs::exists(dir / "o" / "summary.json"));
}
}  // namespace

namespace {

TEST(FeedCli, SweepOverABoxBehnkenDesignFitsQuadraticModels) {
  const fs::path dir = fs::temp_directory_path() / "tdk_feed_bbd_study";
  fs::create_directories(dir);
  const fs::path study = dir / "bbd.toml";
  std::ofstream(study) << "[simulate]\nreplicates = 5\n[sweep]\ndesign = \"box_behnken\"\ncentre_points = 3\n"
                          "factors = [\"device.frame_bottom_height_mm\", \"device.rod_height_mm\", "
                          "\"device.conveyor_speed_mm_per_s\"]\nlabels = [\"d\", \"L_s\", \"v2\"]\n"
                          "low = [5.0, 45.0, 80.0]\nhigh = [25.0, 55.0, 140.0]\n";
  const fs::path o = fresh("bbd");
  const CliRun r = cli("feed sweep " + study.string() + " -q --json -o " + o.string(), "bbd");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"].size(), 15u);  // 12 edge midpoints + 3 centre points
  EXPECT_TRUE(j["simulated"].get<bool>());
  EXPECT_TRUE(j["models"].contains("Y2_percent"));
  EXPECT_TRUE(fs::exists(o / "sweep_doe.toml"));
  EXPECT_TRUE(fs::exists(o / "model_Y1_percent.csv"));

  // `tdk doe analyze` on the file the sweep wrote fits the model the sweep compared with the paper.
  const CliRun d =
      cli("doe analyze " + (o / "sweep_doe.toml").string() + " -q --json -o " + fresh("bbd_doe").string(), "bbd_doe");
  ASSERT_EQ(d.rc, 0) << d.err;
  const auto dj = nlohmann::json::parse(d.out);
  double sweep_x1 = NAN, doe_x1 = NAN;
  for (const auto& t : j["models"]["Y2_percent"]["terms"])
    if (t["term"] == "X1") sweep_x1 = t["simulated_estimate"].get<double>();
  for (const auto& resp : dj["responses"])
    if (resp["name"] == "Y2_percent")
      for (const auto& c : resp["coefficients"])
        if (c["term"] == "X1") doe_x1 = c["estimate"].get<double>();
  // Same data, same engine: only the CSV's decimal print separates them (17 significant digits).
  EXPECT_NEAR(sweep_x1, doe_x1, 1e-9 * (1.0 + std::fabs(doe_x1)));

  // Without --json the terminal shows the comparison with the runs and loads behind it.
  const CliRun t = cli("feed sweep " + study.string() + " -q -o " + fresh("bbd_text").string(), "bbd_text");
  ASSERT_EQ(t.rc, 0) << t.err;
  EXPECT_NE(t.out.find("15 runs × 5 loads"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("X1^2"), std::string::npos) << t.out;
}

}  // namespace

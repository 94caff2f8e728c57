// `tdk planetary` end to end: JSON keys, exit codes, bad input caught with nothing written.
#include <array>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/paths.hpp"
#include "sample_design.hpp"

namespace fs = std::filesystem;

namespace {
struct CliRun {
  int rc = -1;
  std::string out;  // stdout, then stderr
};
CliRun run(const std::string& args) {
  const tdk::test::CliRun r = tdk::test::run_tdk(args);
  return {r.rc, r.out + r.err};
}
fs::path tmp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tdk_planetary_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}
std::string write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}
const char* const kPoses = tdk::planetary::test_designs::kTable2Poses;
const char* const kGivenDesign = tdk::planetary::test_designs::kGivenDesign;
}  // namespace

TEST(PlanetaryCli, PaperMethodPrintsTheOptimumAndExitsThreeForItsDefects) {
  const fs::path out = tmp("paper");
  const CliRun r = run("planetary synth " + std::string(TDK_SOURCE_DIR) + "/examples/seed002_paper.toml --json -q -o " +
                       out.string());
  EXPECT_EQ(r.rc, 3) << r.out;  // finished, but the design has defects
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  // The eq. (5) optimum (notes: 7.3554267e6 mm⁴ at (−87.331, 55.679, −0.193, 47.367) mm).
  EXPECT_NEAR(j["objective"].get<double>(), 7.3554267e6, 0.5);
  EXPECT_NEAR(j["fixed_pivot_mm"][0].get<double>(), -87.331, 5e-4);
  EXPECT_NEAR(j["moving_pivot_mm"][1].get<double>(), 47.367, 5e-4);
  EXPECT_NEAR(j["L1_mm"].get<double>(), 87.5, 0.05);
  EXPECT_NEAR(j["L2_mm"].get<double>(), 199.0, 0.05);
  EXPECT_NEAR(j["paper_point"]["L1_mm"].get<double>(), 83.60, 0.005);
  EXPECT_NEAR(j["paper_point"]["objective_ratio_to_optimum"].get<double>(), 1.8285e7 / 7.3554267e6, 0.001);
  EXPECT_FALSE(j["buildable"].get<bool>());
  EXPECT_GE(j["defects"].size(), 5u);
  EXPECT_TRUE(fs::exists(out / "relative_angles.csv"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST(PlanetaryCli, PosesFromCsvGiveTheSameOptimum) {
  const fs::path d = tmp("csv");
  fs::create_directories(d);
  const std::string csv =
      write(d / "poses.csv",
            "x_mm,y_mm,angle_deg\n198.79,50.80,2.39\n186.00,62.30,13.47\n160.24,71.19,25.14\n"
            "140.31,-70.31,-17.22\n72.66,-177.16,-56.66\n54.77,-196.98,-54.61\n83.31,-178.14,-51.43\n"
            "47.72,-130.50,-30.75\n19.98,-46.52,-17.56\n181.62,32.14,-16.24\n");
  const CliRun r = run("planetary synth --method paper --poses " + csv + " --json -q -o " + (d / "out").string());
  EXPECT_EQ(r.rc, 3) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_NEAR(j["objective"].get<double>(), 7.3554267e6, 0.5);
}

TEST(PlanetaryCli, BadInputIsExitTwoAndWritesNothing) {
  const fs::path d = tmp("bad");
  fs::create_directories(d);
  struct Case {
    const char* name;
    std::string study;
    const char* expect;
  };
  const Case cases[] = {
      {"few_poses",
       "[synthesis]\nmethod = \"paper\"\n[poses]\nx_mm = [1, 50, 100, 20]\ny_mm = [0, 10, -50, 30]\n"
       "angle_deg = [0, 10, 20, 30]\n",
       "at least 5 poses"},
      {"radians",
       "[synthesis]\nmethod = \"paper\"\n[poses]\nx_mm = [198.79, 186.00, 160.24, 140.31, 72.66]\n"
       "y_mm = [50.80, 62.30, 71.19, -70.31, -177.16]\nangle_deg = [0.0417, 0.235, 0.439, -0.3, -0.989]\n",
       "look like radians"},
      {"ratio", std::string(kPoses) + "[buildable]\nratio_min = 1.2\n", "closing gear"},
      {"requirement", std::string(kPoses) + "[requirements]\nplanting_depth_min_mm = 30\nplanting_depth_max_mm = 20\n",
       "no design can meet it"},
      {"unknown_key", std::string(kPoses) + "[buildable]\nratio_minimum = 0.3\n", "ratio_minimum"},
      {"enforce_name", std::string(kPoses) + "[requirements]\nenforce_only = [\"pushing_angle\", \"uprightnes\"]\n",
       "unknown requirement \"uprightnes\""},
      {"price_alone", std::string(kPoses) + "[requirements]\nprice = true\n", "needs some of them enforced"},
      {"split", std::string(kPoses) + "[gears]\nsplit = \"ks1\"\n", "split"},
  };
  for (const auto& c : cases) {
    const std::string f = write(d / (std::string(c.name) + ".toml"), c.study);
    const fs::path out = d / (std::string(c.name) + "_out");
    const CliRun r = run("planetary synth " + f + " -q -o " + out.string());
    EXPECT_EQ(r.rc, 2) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.name << ": " << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
}

TEST(PlanetaryCli, SimulateAGivenDesignWritesTheMetricsAndCadFiles) {
  const fs::path d = tmp("sim");
  fs::create_directories(d);
  const std::string f = write(d / "design.toml", std::string(kPoses) + kGivenDesign + "[tolerance]\nruns = 20\n");
  const fs::path out = d / "out";
  const CliRun r = run("planetary simulate " + f + " --json -q -o " + out.string());
  EXPECT_TRUE(r.rc == 0 || r.rc == 3) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  for (const char* k :
       {"objective", "fixed_pivot_mm", "moving_pivot_mm", "L1_mm", "L2_mm", "buildable", "max_position_error_mm",
        "max_angle_error_deg", "gearbox_radius_mm", "metrics", "requirements", "tolerance", "residuals"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["L1_mm"].get<double>(), 92.0, 1e-9);
  for (const char* file : {"trajectory.csv", "pitch_curves.dxf", "pitch_planet4.xyz", "ratio.csv", "trajectory.svg"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
}

namespace {
const std::string kDesign = std::string(kGivenDesign) + "[tolerance]\nruns = 5\n";
}  // namespace

TEST(PlanetaryCli, PaperSplitKs1IsANamedOptionAndItsGearsDoNotClose) {
  const fs::path d = tmp("ks1");
  fs::create_directories(d);
  // Default: k_s = mean(I^(-1/2)) closes both stages.
  const std::string f0 = write(d / "closing.toml", std::string(kPoses) + kDesign);
  const CliRun r0 = run("planetary simulate " + f0 + " --json -q -o " + (d / "out0").string());
  const auto j0 = nlohmann::json::parse(r0.out.substr(r0.out.find('{')));
  EXPECT_TRUE(j0["gears"]["closes"].get<bool>());
  EXPECT_EQ(j0["gears"]["split"], "closing");
  EXPECT_NEAR(j0["gears"]["gear2_turn_deg"].get<double>(), 360.0, 1e-6);
  // The paper's k_s = 1 from the flag: the ratio is not constant, so gear 2 does not turn once.
  const CliRun r1 = run("planetary simulate " + f0 + " --split legacy_ks1 --json -q -o " + (d / "out1").string());
  EXPECT_EQ(r1.rc, 3) << r1.out;
  const auto j1 = nlohmann::json::parse(r1.out.substr(r1.out.find('{')));
  EXPECT_FALSE(j1["gears"]["closes"].get<bool>());
  EXPECT_FALSE(j1["buildable"].get<bool>());
  EXPECT_DOUBLE_EQ(j1["gears"]["k_s"].get<double>(), 1.0);
  // Gear 2 turns 2π·mean(I^(-1/2)) ≠ 2π (Jensen: mean(√ψ′) < 1 for a non-constant ψ′ of mean 1).
  EXPECT_LT(j1["gears"]["gear2_turn_deg"].get<double>(), 360.0 - 0.1);
  EXPECT_NEAR(j1["gears"]["gear2_turn_deg"].get<double>(), j1["gears"]["gear2_turn_with_ks1_deg"].get<double>(), 1e-6);
  bool reported = false;
  for (const auto& c : j1["requirements"])
    if (c["id"] == "planetary.gear2_closure")
      reported = !c["pass"].get<bool>() && c["note"].get<std::string>().find("does not close") != std::string::npos;
  EXPECT_TRUE(reported);
  const CliRun t1 = run("planetary simulate " + f0 + " --split legacy_ks1 -o " + (d / "out2").string());
  EXPECT_NE(t1.out.find("do NOT close"), std::string::npos) << t1.out;
}

TEST(PlanetaryCli, EnforcedRequirementsThatCannotBeMetExitThreeAndSayWhich) {
  const fs::path d = tmp("enforce");
  fs::create_directories(d);
  // A short search (seconds) with every requirement enforced, one of them out of reach of any design
  // (gearbox radius < 10 mm while the carrier is at least L1_min = 50 mm long).
  const std::string f = write(d / "req.toml", std::string(kPoses) + R"(
[buildable]
harmonics = 2
samples = 90
final_samples = 720
starts = 1
generations = 5
population = 30
[requirements]
enforce = true
gearbox_radius_max_mm = 10
[tolerance]
runs = 5
)");
  const CliRun r = run("planetary synth " + f + " --json -q -o " + (d / "out").string());
  EXPECT_EQ(r.rc, 3) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(j["requirements_enforced"].size(), 9u);
  EXPECT_FALSE(j["requirements_pass"].get<bool>());
  bool hole = false, gearbox = false;
  for (const auto& c : j["requirements"]) {
    if (c["id"] == "planetary.hole_width") hole = c["note"].get<std::string>().find("enforced") != std::string::npos;
    if (c["id"] == "planetary.gearbox_radius" && c["note"].get<std::string>().find("enforced") != std::string::npos)
      gearbox = !c["pass"].get<bool>();
  }
  EXPECT_TRUE(hole);
  EXPECT_TRUE(gearbox);
  const CliRun t = run("planetary synth " + f + " -o " + (d / "out2").string());
  EXPECT_EQ(t.rc, 3);
  EXPECT_NE(t.out.find("failing:"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("gearbox rotation radius"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("no design the search found meets every enforced requirement"), std::string::npos) << t.out;
}

TEST(PlanetaryCli, EnforcingASubsetOfRequirementsCostsNoMoreThanEnforcingAllNine) {
  // Seed 002 with only pushing angle, angle difference and picking depth enforced: every design that
  // meets all nine requirements (17.3 mm, seed002_requirements.toml) is feasible here, so the search
  // must do at least about as well. A fixed-penalty DE stopped at 34 mm on this case; the
  // ε-constrained DE finds 16.7 mm. Under the sanitizers a cut budget checks the same path.
  const fs::path d = tmp("subset");
  fs::create_directories(d);
  std::ifstream in(std::string(TDK_SOURCE_DIR) + "/examples/seed002_requirements.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto replace = [&text](const std::string& a, const std::string& b) {
    const auto p = text.find(a);
    ASSERT_NE(p, std::string::npos) << a;
    text.replace(p, a.size(), b);
  };
  replace("\nenforce = true", "\nenforce_only = [\"pushing_angle\", \"angle_difference\", \"picking_depth\"]");
  replace("\nprice = true", "\nprice = false");
  replace("\nruns = 200", "\nruns = 5");
  const bool sanitized = std::getenv("TDK_SANITIZED") != nullptr;
  const std::string f = write(d / "subset.toml", text);
  const CliRun r = run("planetary synth " + f + " --json -q -o " + (d / "out").string() +
                       (sanitized ? " --set buildable.starts=1 --set buildable.generations=40" : ""));
  ASSERT_TRUE(r.rc == 0 || r.rc == 3) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(j["requirements_enforced"].size(), 3u);
  int enforced = 0;
  for (const auto& c : j["requirements"])
    if (c["note"].get<std::string>().find("enforced") != std::string::npos) {
      ++enforced;
      if (!sanitized) {
        EXPECT_TRUE(c["pass"].get<bool>()) << c.dump();
      }
    }
  EXPECT_EQ(enforced, 3);
  if (sanitized) return;
  // The search's gear-train constraints hold; the train is buildable exactly when its teeth pass too.
  bool teeth_pass = true;
  for (const auto& c : j["requirements"]) {
    const std::string id = c["id"].get<std::string>();
    if (id.rfind("teeth.", 0) == 0) teeth_pass = teeth_pass && c["pass"].get<bool>();
    for (const char* k : {"planetary.gear2_closure", "planetary.planet_closure", "planetary.ratio_min",
                          "planetary.ratio_max", "planetary.pitch_slope", "planetary.path_depth"})
      if (id == k) {
        EXPECT_TRUE(c["pass"].get<bool>()) << c.dump();
      }
  }
  EXPECT_EQ(j["buildable"].get<bool>(), teeth_pass);
  EXPECT_LE(j["objective"].get<double>(), 17.5);
}

TEST(PlanetaryCli, APoseIndexOutOfRangeIsExitTwoWithTheKeyAndWritesNothing) {
  // Once a crash (exit 139): the range check recorded the problem and the value was used as an index.
  const fs::path d = tmp("pose_index");
  const std::string paper = std::string(TDK_SOURCE_DIR) + "/examples/seed002_paper.toml";
  const CliRun r =
      run("planetary synth " + paper + " --set planting.hole_pose_a=1000000000 -q -o " + (d / "a").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("planting.hole_pose_a"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "a"));
  fs::create_directories(d);
  std::ifstream in(paper);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string f = write(d / "in_file.toml", text + "\n[planting]\nhole_pose_b = 1000000000\n");
  const CliRun r2 = run("planetary synth " + f + " -q -o " + (d / "b").string());
  EXPECT_EQ(r2.rc, 2) << r2.out;
  EXPECT_NE(r2.out.find("planting.hole_pose_b"), std::string::npos) << r2.out;
  EXPECT_FALSE(fs::exists(d / "b"));
}

TEST(PlanetaryCli, OneCtrlCStopsTheSearchWithExit130) {
  // The full buildable search runs for a minute; one SIGINT must end it at the next DE generation.
  const fs::path d = tmp("sigint");
  const std::string study = std::string(TDK_SOURCE_DIR) + "/examples/seed002_buildable.toml";
  const std::string out = (d / "out").string();
  const std::string cli = TDK_CLI_PATH;  // found before the fork: the child only execs
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl(cli.c_str(), cli.c_str(), "planetary", "synth", study.c_str(), "-q", "-o", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until tdk has installed its SIGINT handler (Linux: the SigCgt mask in /proc), then give it
  // a moment to be inside the search.
  auto handles_sigint = [pid] {
    std::ifstream st("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(st, line);)
      if (line.rfind("SigCgt:", 0) == 0) return ((std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1u) != 0;
    return false;
  };
  for (int k = 0; k < 500 && !handles_sigint(); ++k) ::usleep(20000);
  ::usleep(300000);
  ::kill(pid, SIGINT);
  int status = 0;
  // A generous bound for the sanitizer build (the release build stops within 0.1 s); without the
  // poll the run would take its full minute.
  pid_t done = 0;
  for (int k = 0; k < 300 && done == 0; ++k) {
    done = ::waitpid(pid, &status, WNOHANG);
    if (done == 0) ::usleep(20000);
  }
  if (done == 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    FAIL() << "still running 6 s after SIGINT";
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(fs::path(out) / "summary.json"));
}

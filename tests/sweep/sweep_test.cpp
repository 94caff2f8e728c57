// tdk sweep: run identities, the bad plans refused before any run, the same results at one worker,
// two workers and two MPI ranks, a run killed from outside given again, failures recorded and left
// out of the analysis, Ctrl-C keeping runs pending, and the screening analysis of a Plackett-Burman
// sweep checked against the results table.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <set>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/paths.hpp"
#include "tdk/core/error.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/io/csv.hpp"
#include "tdk/sweep/runner.hpp"

namespace tdk::sweep {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tdk_sweep_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A base study: the seed-001 cam (each run takes some 20 ms).
fs::path write_base(const fs::path& dir) {
  const fs::path b = dir / "cam.toml";
  io::write_file_atomic(b, io::read_file(fs::path(TDK_SOURCE_DIR) / "examples" / "seed001_cam.toml"));
  return b;
}

std::string plan_text(const std::string& design, const std::string& extra = "") {
  return "[sweep]\nstudy = \"cam.toml\"\ncommand = \"cam run\"\nseed = 5\naccept_exit_3 = true\n" + extra +
         "[design]\nkind = \"" + design +
         "\"\n"
         "[[factor]]\nname = \"D\"\nkey = \"cam.outer_diameter_mm\"\nunit = \"mm\"\nlow = 22.0\nhigh = 30.0\n"
         "[[factor]]\nname = \"n\"\nkey = \"drive.speed_r_per_min\"\nunit = \"r/min\"\nlow = 10.0\nhigh = 30.0\n"
         "[[factor]]\nname = \"mu\"\nkey = \"forces.groove_friction\"\nlow = 0.15\nhigh = 0.35\n"
         "[[response]]\nname = \"torque\"\npath = \"/drive/torque_required_N_mm\"\nunit = \"N mm\"\n";
}

fs::path write_plan(const fs::path& dir, const std::string& text, const std::string& name = "plan.toml") {
  write_base(dir);
  io::write_file_atomic(dir / name, text);
  return dir / name;
}

// Runs the tdk command (the shared runner: an argument vector, no shell); returns its exit code and
// writes its stdout to `log` when one is given.
int tdk(const std::vector<std::string>& args, const fs::path& log = {}) {
  const test::CliRun r = test::run_tdk(args);
  if (!log.empty()) io::write_file_atomic(log, r.out);
  return r.rc;
}

TEST(SweepPlan, RunIdentitiesFollowTheInputNotTheOrder) {
  const fs::path d = fresh_dir("ids");
  const fs::path p = write_plan(d, plan_text("box_behnken"));
  const auto a = expand(load_plan(p));
  const auto b = expand(load_plan(p));
  ASSERT_EQ(a.size(), 15u);  // 12 edge midpoints + 3 centre points
  std::set<std::string> ids;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].seed, b[i].seed);
    ids.insert(a[i].id);
  }
  EXPECT_EQ(ids.size(), a.size()) << "replicated centre points are separate runs";
  // The actual values follow the coding: D at coded +1 is 30 mm.
  for (const auto& r : a)
    if (r.coded[0] == 1.0) {
      EXPECT_DOUBLE_EQ(r.actual[0], 30.0);
    }
  // A change in the base study changes every identity.
  std::ofstream(d / "cam.toml", std::ios::app) << "\n# edited\n";
  const auto c = expand(load_plan(p));
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NE(a[i].id, c[i].id);
}

TEST(SweepPlan, BadPlansAreRefusedNamingTheKey) {
  const fs::path d = fresh_dir("bad");
  auto problem_keys = [&](const std::string& text) {
    const fs::path p = write_plan(d, text, "bad.toml");
    try {
      load_plan(p);
    } catch (const InputError& e) {
      std::string keys;
      for (const auto& pr : e.problems()) keys += pr.key + "|" + pr.message + "\n";
      return keys;
    }
    return std::string("no error");
  };
  std::string t = plan_text("box_behnken");
  std::string missing = t;
  missing.replace(missing.find("forces.groove_friction"), 22, "forces.no_such_key_mm");
  EXPECT_NE(problem_keys(missing).find("key|'forces.no_such_key_mm' is not a key of the base study"), std::string::npos)
      << problem_keys(missing);
  std::string inverted = t;
  inverted.replace(inverted.find("low = 22.0"), 10, "low = 40.0");
  EXPECT_NE(problem_keys(inverted).find("high|high = 30 must exceed low = 40"), std::string::npos)
      << problem_keys(inverted);
  std::string pb = t;
  pb.replace(pb.find("kind = \"box_behnken\""), 20, "kind = \"plackett_burman\"\nruns = 10");
  EXPECT_NE(problem_keys(pb).find("kind|a Plackett-Burman design has 8, 12, 16, 20 or 24 runs"), std::string::npos)
      << problem_keys(pb);
  // Through the command line: exit 2 before any run, nothing written.
  const fs::path p = write_plan(d, missing, "bad.toml");
  EXPECT_EQ(tdk({"sweep", "run", p.string(), "-o", (d / "out").string()}), 2);
  EXPECT_FALSE(fs::exists(d / "out"));
  std::string cmd = t;
  cmd.replace(cmd.find("command = \"cam run\""), 19, "command = \"cam fly\"");
  write_plan(d, cmd, "cmd.toml");
  EXPECT_EQ(tdk({"sweep", "run", (d / "cmd.toml").string(), "-o", (d / "out").string()}), 2);
}

TEST(SweepRun, OneWorkerTwoWorkersAndARerunGiveTheSameTable) {
  const fs::path d = fresh_dir("same");
  const fs::path p = write_plan(d, plan_text("box_behnken"));
  ASSERT_EQ(tdk({"sweep", "run", p.string(), "-j", "1", "-o", (d / "j1").string()}), 0);
  ASSERT_EQ(tdk({"sweep", "run", p.string(), "-j", "2", "-o", (d / "j2").string()}), 0);
  ASSERT_EQ(tdk({"sweep", "collect", p.string(), "-o", (d / "j1").string()}), 0);
  ASSERT_EQ(tdk({"sweep", "collect", p.string(), "-o", (d / "j2").string()}), 0);
  EXPECT_EQ(io::read_file(d / "j1" / "results.csv"), io::read_file(d / "j2" / "results.csv"));
  // A rerun starts nothing: every run is finished.
  ASSERT_EQ(tdk({"sweep", "run", p.string(), "--json", "-o", (d / "j1").string()}, d / "rerun.json"), 0);
  EXPECT_EQ(nlohmann::json::parse(io::read_file(d / "rerun.json"))["started"], 0);
  // The collected table went through `tdk doe analyze`: a quadratic model of the torque.
  EXPECT_TRUE(fs::exists(d / "j1" / "analysis" / "summary.json"));
  // Another plan may not write into this folder.
  const fs::path other = write_plan(d, plan_text("box_behnken"), "other.toml");
  EXPECT_EQ(tdk({"sweep", "run", other.string(), "-o", (d / "j1").string()}), 2);
}

TEST(SweepRun, TwoMpiRanksGiveTheBitsOfOneWorker) {
  if (!mpi_available()) GTEST_SKIP() << "built without MPI";
  // OpenMPI's own code trips the sanitizers (its shared-memory transport reads past buffers it owns).
  if (std::getenv("TDK_SANITIZED")) GTEST_SKIP() << "MPI runs are not checked under the sanitizers";
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const fs::path d = fresh_dir("mpi");
  const fs::path p = write_plan(d, plan_text("box_behnken"));
  ASSERT_EQ(tdk({"sweep", "run", p.string(), "-j", "1", "-o", (d / "j1").string()}), 0);
  ASSERT_EQ(tdk({"sweep", "collect", p.string(), "-o", (d / "j1").string()}), 0);
  // OpenMPI refuses root without these; loopback only (--oversubscribe on a small machine).
  const std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader "
      "mpirun -np 2 --oversubscribe '" +
      TDK_CLI_PATH + "' sweep run '" + p.string() + "' --mpi -o '" + (d / "mpi").string() + "' > /dev/null 2>&1";
  ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0);
  ASSERT_EQ(tdk({"sweep", "collect", p.string(), "-o", (d / "mpi").string()}), 0);
  EXPECT_EQ(io::read_file(d / "j1" / "results.csv"), io::read_file(d / "mpi" / "results.csv"));
}

// A stand-in for the tdk command that misbehaves once: it kills itself (as the OOM killer would)
// the first time it is asked for a run, or sleeps before running (to be interrupted).
fs::path wrapper(const fs::path& dir, const std::string& first_time) {
  const fs::path w = dir / "tdk_wrapper.sh";
  // mkdir is atomic: of two runs started at once, exactly one misbehaves.
  io::write_file_atomic(w, "#!/bin/sh\nif mkdir '" + (dir / "mark").string() + "' 2> /dev/null; then " + first_time +
                               "; fi\nexec '" + TDK_CLI_PATH + "' \"$@\"\n");
  fs::permissions(w, fs::perms::owner_all);
  return w;
}

TEST(SweepRun, ARunKilledFromOutsideIsGivenAgain) {
  const fs::path d = fresh_dir("killed");
  const Plan plan = load_plan(write_plan(d, plan_text("factorial")));
  const auto runs = expand(plan);
  LaunchOptions launch;
  launch.executable = wrapper(d, "kill -9 $$");
  launch.workers = 2;
  const SweepSummary s = run_local(plan, runs, d / "out", launch, RunOptions{});
  EXPECT_EQ(s.done, 8);
  EXPECT_EQ(s.failed, 0);
  int retried = 0;
  for (const auto& r : s.runs) retried += r.attempts == 2;
  EXPECT_EQ(retried, 1);
}

// A level outside a key's valid range is found before any run starts: every run's resolved study
// goes through the capability's own parser in the sweep's process; the message names the plan key
// (the factor's level) and the study key; exit 2, nothing written.
TEST(SweepRun, ALevelOutsideAKeysRangeIsRefusedBeforeAnyRun) {
  const fs::path d = fresh_dir("level");
  std::string t = plan_text("factorial");
  t.replace(t.find("low = 0.15"), 10, "low = -0.05");
  const fs::path p = write_plan(d, t);
  const test::CliRun r = test::run_tdk({"sweep", "run", p.string(), "-o", (d / "out").string()});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("factor[2].low"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("forces.groove_friction"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
  // The same plan within the key's range starts its runs.
  t.replace(t.find("low = -0.05"), 11, "low = 0.15");
  write_plan(d, t);
  EXPECT_EQ(tdk({"sweep", "status", p.string(), "-o", (d / "out2").string(), "-q"}), 0);
}

TEST(SweepRun, AFailedRunIsRecordedAndLeftOutOfTheAnalysis) {
  const fs::path d = fresh_dir("failed");
  // mu from −0.05 to 0.35 on a 2^3 factorial: the four runs at −0.05 are input errors (exit 2).
  std::string t = plan_text("factorial");
  t.replace(t.find("low = 0.15"), 10, "low = -0.05");
  const Plan plan = load_plan(write_plan(d, t));
  const auto runs = expand(plan);
  LaunchOptions launch;
  launch.executable = TDK_CLI_PATH;
  const SweepSummary s = run_local(plan, runs, d / "out", launch, RunOptions{});
  EXPECT_EQ(s.done, 4);
  EXPECT_EQ(s.failed, 4);
  EXPECT_EQ(s.summary.status, Status::kNotConverged);
  for (const auto& r : s.runs)
    if (r.state == RunState::kFailed) {
      EXPECT_EQ(r.exit_code, 2) << r.message;
    }
  const Collected c = collect(plan, runs, d / "out");
  EXPECT_EQ(c.table.size(), 8u);
  EXPECT_EQ(c.done_rows.size(), 4u);
}

TEST(SweepRun, CtrlCLeavesRunsPendingAndTheNextRunFinishesThem) {
  const fs::path d = fresh_dir("cancel");
  const fs::path p = write_plan(d, plan_text("factorial"));
  const Plan plan = load_plan(p);
  const auto runs = expand(plan);
  LaunchOptions launch;
  launch.executable = wrapper(d, "sleep 30");
  std::atomic<bool> cancel{false};
  RunOptions opt;
  opt.cancel = &cancel;
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    cancel = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  const SweepSummary s = run_local(plan, runs, d / "out", launch, opt);
  t.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_EQ(s.summary.status, Status::kCancelled);
  EXPECT_EQ(s.done, 0);
  EXPECT_EQ(s.pending, 8);
  const SweepSummary again = run_local(plan, runs, d / "out", launch, RunOptions{});
  EXPECT_EQ(again.done, 8);
}

TEST(SweepCollect, ScreeningEffectsMatchTheResultsTable) {
  // A Plackett-Burman sweep of three factors (8 runs, the smallest that holds them; 4 dummy
  // columns): each effect must equal the
  // mean torque at +1 minus the mean at −1, computed here from results.csv.
  const fs::path d = fresh_dir("pb");
  const fs::path p = write_plan(d, plan_text("plackett_burman"));
  ASSERT_EQ(tdk({"sweep", "run", p.string(), "-j", "2", "-o", (d / "o").string()}), 0);
  ASSERT_EQ(tdk({"sweep", "collect", p.string(), "-o", (d / "o").string()}), 0);
  const io::CsvData r = io::read_csv(d / "o" / "results.csv");
  const io::CsvData e = io::read_csv(d / "o" / "analysis" / "effects_torque_N_mm.csv");
  const auto y = r.numbers("torque_N_mm");
  const auto effects = e.numbers("effect");
  const char* names[] = {"D", "n", "mu"};
  for (int f = 0; f < 3; ++f) {
    const auto x = r.numbers(std::string(names[f]) + "_coded");
    double plus = 0, minus = 0;
    int n_plus = 0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      (x[i] > 0 ? plus : minus) += y[i];
      n_plus += x[i] > 0;
    }
    ASSERT_EQ(y.size(), 8u);
    ASSERT_EQ(n_plus, 4);
    // Tolerance: results.csv holds shortest round-trip decimals, so the sums agree to round-off.
    EXPECT_NEAR(effects[static_cast<std::size_t>(f)], plus / 4 - minus / 4, 1e-12 * std::abs(plus)) << names[f];
  }
  EXPECT_TRUE(fs::exists(d / "o" / "analysis" / "pareto_torque_N_mm.svg"));
}

TEST(SweepCollect, AResponsePathNoRunHasIsAnInputError) {
  const fs::path d = fresh_dir("path");
  std::string t = plan_text("factorial");
  t.replace(t.find("/drive/torque_required_N_mm"), 27, "/drive/no_such_figure");
  const fs::path p = write_plan(d, t);
  ASSERT_EQ(tdk({"sweep", "run", p.string(), "-o", (d / "o").string()}), 0);
  EXPECT_EQ(tdk({"sweep", "collect", p.string(), "-o", (d / "o").string()}), 2);
}

}  // namespace
}  // namespace tdk::sweep

namespace tdk::sweep {
namespace {

TEST(DoePlan, WritesAPlackettBurmanRunSheet) {
  const fs::path d = fresh_dir("pbplan");
  io::write_file_atomic(d / "pb.toml",
                        "design = \"plackett_burman\"\nruns = 12\nfactors = [\"A\", \"B\", \"C\", \"D\", \"E\"]\n"
                        "units = [\"\", \"\", \"\", \"\", \"\"]\nrandomize = false\n");
  ASSERT_EQ(tdk({"doe", "plan", (d / "pb.toml").string(), "-o", (d / "o").string(), "-q"}), 0);
  const io::CsvData c = io::read_csv(d / "o" / "run_sheet.csv");
  const auto a = c.numbers("A_coded"), b = c.numbers("B_coded");
  ASSERT_EQ(a.size(), 12u);
  // Balanced and orthogonal columns, the published first row (+ + − + + for the first five).
  double sa = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sa += a[i];
    sab += a[i] * b[i];
  }
  EXPECT_EQ(sa, 0.0);
  EXPECT_EQ(sab, 0.0);
  EXPECT_EQ(c.numbers("C_coded")[0], -1.0);
  EXPECT_EQ(c.numbers("D_coded")[0], 1.0);
}

}  // namespace
}  // namespace tdk::sweep

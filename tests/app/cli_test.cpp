// The `tdk` command as users run it (the built binary, TDK_CLI_PATH): --help everywhere, exit
// codes, study-file errors that name file, line and key and write nothing, --json on stdout,
// progress on stderr, SIGINT, and the demo's self-contained report. Capabilities are taken from
// the registry, so every new one is covered without editing this file.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/paths.hpp"
#include "tdk/core/error.hpp"

#include "common/cli.hpp"
#include "tdk/app/capability.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/plot/layout_check.hpp"

namespace fs = std::filesystem;

namespace {

std::string fmt_name(const char* stem, int k) {
  return std::string(stem) + "_" + std::to_string(::getpid()) + "_" + std::to_string(k);
}

using tdk::test::CliRun;
using tdk::test::run_tdk;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / fmt_name(("tdk_cli_" + name).c_str(), 0);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool has_tmp_files(const fs::path& dir) {
  if (!fs::exists(dir)) return false;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

// Registered demo studies whose file is not in examples/ (a capability merged before its study).
std::string missing_demo_files() {
  std::string m;
  for (const auto& c : tdk::app::registry())
    for (const auto& d : c.demo)
      if (!fs::exists(tdk::app::examples_dir() / d.study)) m += " " + d.study;
  return m;
}

}  // namespace

TEST(Cli, HelpExitsZeroForTheRootEveryNounAndEveryVerb) {
  const CliRun root = run_tdk("--help");
  EXPECT_EQ(root.rc, 0) << root.err;
  EXPECT_NE(root.out.find("demo"), std::string::npos);
  EXPECT_EQ(run_tdk("demo --help").rc, 0);
  EXPECT_EQ(run_tdk("--version").rc, 0);
  for (const auto& c : tdk::app::registry()) {
    const CliRun noun = run_tdk(c.name + " --help");
    EXPECT_EQ(noun.rc, 0) << c.name << ": " << noun.err;
    EXPECT_NE(root.out.find(c.name), std::string::npos) << "root help does not list " << c.name;
    for (const auto& v : c.verbs) {
      EXPECT_NE(noun.out.find(v.name), std::string::npos) << c.name << " help does not list " << v.name;
      const CliRun verb = run_tdk(c.name + " " + v.name + " --help");
      EXPECT_EQ(verb.rc, 0) << c.name << " " << v.name << ": " << verb.err;
      for (const auto& f : v.flags)
        EXPECT_NE(verb.out.find("--" + f.name), std::string::npos) << c.name << " " << v.name << " --" << f.name;
      for (const char* g : {"--json", "--out", "--set", "--png", "--progress"})
        EXPECT_NE(verb.out.find(g), std::string::npos) << c.name << " " << v.name << " " << g;
    }
  }
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run_tdk("").rc, 2);
  EXPECT_EQ(run_tdk("no_such_noun").rc, 2);
  EXPECT_EQ(run_tdk("demo --no-such-flag").rc, 2);
  EXPECT_EQ(run_tdk("demo --progress sideways").rc, 2);
  for (const auto& c : tdk::app::registry()) {
    EXPECT_EQ(run_tdk(c.name).rc, 2) << c.name << " without a verb";
    EXPECT_EQ(run_tdk(c.name + " no_such_verb").rc, 2) << c.name;
    for (const auto& v : c.verbs) {
      EXPECT_EQ(run_tdk(c.name + " " + v.name + " --no-such-flag").rc, 2) << c.name << " " << v.name;
      EXPECT_EQ(run_tdk(c.name + " " + v.name + " --set novalue").rc, 2) << c.name << " " << v.name;
    }
  }
}

TEST(Cli, BadStudyFilesExitTwoNameFileLineAndKeyAndWriteNothing) {
  if (tdk::app::registry().empty()) GTEST_SKIP() << "no capability registered yet";
  const fs::path dir = scratch("bad");
  // An unknown key (line 3) and a TOML syntax error (line 2), for every verb that reads a study.
  tdk::io::write_file_atomic(dir / "unknown.toml", "# a study\n\nno_such_key_xyz = 1\n");
  tdk::io::write_file_atomic(dir / "syntax.toml", "# a study\nx = = 1\n");
  for (const auto& c : tdk::app::registry())
    for (const auto& v : c.verbs) {
      if (!v.takes_study) continue;
      const std::string what = c.name + " " + v.name;
      const fs::path out = dir / ("out_" + c.name + "_" + v.name);
      const CliRun u = run_tdk(what + " '" + (dir / "unknown.toml").string() + "' -o '" + out.string() + "'");
      EXPECT_EQ(u.rc, 2) << what << ": " << u.err;
      EXPECT_NE(u.err.find("unknown.toml:3"), std::string::npos) << what << " does not name file and line: " << u.err;
      EXPECT_NE(u.err.find("no_such_key_xyz"), std::string::npos) << what << " does not name the key: " << u.err;
      EXPECT_FALSE(fs::exists(out)) << what << " created its output folder on bad input";
      const CliRun s = run_tdk(what + " '" + (dir / "syntax.toml").string() + "' -o '" + out.string() + "'");
      EXPECT_EQ(s.rc, 2) << what << ": " << s.err;
      EXPECT_NE(s.err.find("syntax.toml:2"), std::string::npos) << what << ": " << s.err;
      EXPECT_FALSE(fs::exists(out)) << what;
      // A missing study file is an input error too.
      EXPECT_EQ(run_tdk(what + " '" + (dir / "missing.toml").string() + "' -o '" + out.string() + "'").rc, 2) << what;
      EXPECT_FALSE(fs::exists(out)) << what;
    }
  fs::remove_all(dir);
}

TEST(Cli, OutOfRangeValueNamesTheKeyAndTheBound) {
  // Through a real capability when it is there: doe plan's centre_points is bounded below by -1.
  const auto* doe = tdk::app::find_capability("doe");
  if (!doe || !tdk::app::find_verb(*doe, "plan")) GTEST_SKIP() << "doe plan not registered";
  const fs::path dir = scratch("range");
  tdk::io::write_file_atomic(dir / "plan.toml",
                             "design = \"box_behnken\"\nfactors = [\"A\", \"B\", \"C\"]\ncentre_points = -5\n"
                             "units = [\"mm\", \"mm\", \"deg\"]\n");
  const CliRun r = run_tdk("doe plan '" + (dir / "plan.toml").string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("plan.toml:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("centre_points"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-1"), std::string::npos) << "the bound is not named: " << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  // A flag overrides the file: the same study with --centre_points 2 runs.
  const CliRun ok = run_tdk("doe plan '" + (dir / "plan.toml").string() + "' --centre_points 2 -q -o '" +
                            (dir / "out").string() + "'");
  EXPECT_EQ(ok.rc, 0) << ok.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
  EXPECT_FALSE(has_tmp_files(dir / "out"));
  fs::remove_all(dir);
}

TEST(Cli, JsonOutputParsesForEveryDemoStudy) {
  if (tdk::app::registry().empty()) GTEST_SKIP() << "no capability registered yet";
  if (const auto m = missing_demo_files(); !m.empty()) GTEST_SKIP() << "demo studies not in examples/ yet:" << m;
  const fs::path dir = scratch("json");
  int n = 0;
  for (const auto& c : tdk::app::registry())
    for (const auto& d : c.demo) {
      if (n >= 6) break;  // a sample keeps the suite fast; tdk demo below runs them all
      const std::string what = c.name + " " + d.verb + " " + d.study;
      const CliRun r = run_tdk(c.name + " " + d.verb + " '" + (tdk::app::examples_dir() / d.study).string() +
                               "' --json -o '" + (dir / d.out_name).string() + "'");
      EXPECT_TRUE(r.rc == 0 || r.rc == 3) << what << ": " << r.err;
      EXPECT_TRUE(nlohmann::json::accept(r.out)) << what << " printed no JSON on stdout:\n" << r.out;
      ++n;
    }
  fs::remove_all(dir);
}

TEST(Cli, DemoWritesASelfContainedReportAndProgressAsJsonLines) {
  if (const auto m = missing_demo_files(); !m.empty()) GTEST_SKIP() << "demo studies not in examples/ yet:" << m;
  const fs::path dir = scratch("demo");
  // Under the sanitizers (about 5x slower) the smoke run: the same studies and code paths with cut
  // search budgets; the optimised build runs the whole demo.
  const bool quick = std::getenv("TDK_SANITIZED") != nullptr;
  const CliRun r = run_tdk(std::string("demo") + (quick ? " --quick" : "") + " --json --progress json -o '" +
                           (dir / "d").string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("failures").get<int>(), 0);
  EXPECT_EQ(j.at("quick").get<bool>(), quick);
  // Progress lines on stderr are JSON objects with a fraction in [0, 1].
  std::istringstream err(r.err);
  int progress_lines = 0;
  for (std::string line; std::getline(err, line);) {
    if (line.rfind("{\"progress\"", 0) != 0) continue;
    const auto p = nlohmann::json::parse(line);
    const double f = p.at("progress").get<double>();
    EXPECT_TRUE(f >= 0 && f <= 1) << line;
    EXPECT_TRUE(p.at("message").is_string());
    ++progress_lines;
  }
  std::size_t studies = 0;
  for (const auto& c : tdk::app::registry()) studies += c.demo.size();
  if (studies > 0) {
    EXPECT_GE(progress_lines, 1);
  }
  // The report: one file, no network references (the SVGs are inlined as data URIs).
  const std::string html = tdk::io::read_file(dir / "d" / "report.html");
  const std::regex url("(https?:)?//[A-Za-z0-9.-]+\\.[a-z]{2,}/");
  std::string rest = html;
  for (std::size_t p; (p = rest.find("http://www.w3.org/2000/svg")) != std::string::npos;) rest.erase(p, 26);
  EXPECT_EQ(rest.find("http://"), std::string::npos);
  EXPECT_EQ(rest.find("https://"), std::string::npos);
  EXPECT_EQ(rest.find("<script src"), std::string::npos);
  EXPECT_EQ(rest.find("<link"), std::string::npos);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_FALSE(has_tmp_files(dir / "d"));
  // Every figure the demo wrote: no text overlaps another or leaves the canvas (from the SVG's own
  // text boxes, measured with the layout's glyph metrics).
  std::size_t svgs = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "d")) {
    if (e.path().extension() != ".svg") continue;
    ++svgs;
    const auto problems = tdk::plot::svg_layout_problems(tdk::io::read_file(e.path()));
    std::string msg;
    for (const auto& p : problems) msg += "\n  " + p;
    EXPECT_TRUE(problems.empty()) << e.path().lexically_relative(dir / "d").string() << msg;
  }
  EXPECT_GE(svgs, studies);
  fs::remove_all(dir);
}

TEST(Cli, SigintExits130AndLeavesNoHalfWrittenFile) {
  std::size_t studies = 0;
  for (const auto& c : tdk::app::registry()) studies += c.demo.size();
  if (studies < 2) GTEST_SKIP() << "needs a demo long enough to interrupt";
  if (const auto m = missing_demo_files(); !m.empty()) GTEST_SKIP() << "demo studies not in examples/ yet:" << m;
  const fs::path dir = scratch("sigint");
  const std::string cli = TDK_CLI_PATH;  // found before the fork: the child only execs
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = (dir / "d").string();
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execl(cli.c_str(), cli.c_str(), "demo", "-q", "-o", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Interrupt once the first study has written something (or after 3 s), as Ctrl-C would.
  for (int k = 0; k < 300 && !fs::exists(dir / "d"); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  const int rc = WEXITSTATUS(st);
  if (rc == 0) GTEST_SKIP() << "the demo finished before the interrupt arrived";
  EXPECT_EQ(rc, 130);
  EXPECT_FALSE(has_tmp_files(dir)) << "a temporary file was left behind";
  EXPECT_FALSE(fs::exists(dir / "d" / "report.html")) << "an interrupted demo wrote its report";
  fs::remove_all(dir);
}

TEST(Demo, ACancelledRunThrowsAndWritesNoReport) {
  // The library side of Ctrl-C, deterministic: with the cancel flag already set, run_demo stops
  // with tdk::Cancelled (the CLI's exit 130) before writing report.html.
  const fs::path dir = scratch("cancel");
  std::atomic<bool> cancel{true};
  tdk::app::Invocation inv;
  inv.out_dir = dir / "d";
  inv.run.cancel = &cancel;
  EXPECT_THROW((void)tdk::app::run_demo(inv), tdk::Cancelled);
  EXPECT_FALSE(fs::exists(dir / "d" / "report.html"));
  fs::remove_all(dir);
}

namespace {

// ---- The command line guides: did-you-mean, help, switches, lists, output folders ----

TEST(Cli, UnknownNounVerbOrFlagGetsADidYouMeanAndTheList) {
  const CliRun verb = run_tdk("cam rnu");
  EXPECT_EQ(verb.rc, 2);
  EXPECT_NE(verb.err.find("did you mean 'run'"), std::string::npos) << verb.err;
  EXPECT_NE(verb.err.find("schedule"), std::string::npos) << "the list of verbs: " << verb.err;
  const CliRun noun = run_tdk("cma run");
  EXPECT_EQ(noun.rc, 2);
  EXPECT_NE(noun.err.find("did you mean 'cam'"), std::string::npos) << noun.err;
  const CliRun flag = run_tdk("cam run --lift 3");
  EXPECT_EQ(flag.rc, 2);
  EXPECT_NE(flag.err.find("did you mean '--lift_mm'"), std::string::npos) << flag.err;
  const CliRun none = run_tdk("cam");
  EXPECT_EQ(none.rc, 2);
  EXPECT_NE(none.err.find("run, schedule, audit"), std::string::npos) << none.err;
}

TEST(Cli, DidYouMeanRanksThePrefixAndTheNearestFirst) {
  using tdk::app::did_you_mean;
  EXPECT_EQ(did_you_mean("lift", {"rise_law", "lift_mm", "outer_diameter_mm"}).front(), "lift_mm");
  EXPECT_EQ(did_you_mean("rnu", {"run", "schedule", "audit"}).front(), "run");
  EXPECT_TRUE(did_you_mean("zzzzzz", {"run", "schedule", "audit"}).empty());
}

TEST(Cli, RootHelpListsEveryNounAndTheGlobalFlags) {
  const CliRun r = run_tdk("--help");
  EXPECT_EQ(r.rc, 0);
  for (const auto& c : tdk::app::registry()) EXPECT_NE(r.out.find(c.name), std::string::npos) << c.name;
  for (const auto& g : tdk::app::global_flags()) EXPECT_NE(r.out.find("--" + g.name), std::string::npos) << g.name;
}

TEST(Cli, ASwitchAloneMeansTrueAndNeverTakesTheNextWord) {
  const fs::path dir = scratch("switch");
  // --randomize alone is true; the next word stays a flag of its own (before, `--coded --model x`
  // took `--model`'s neighbour as the study file).
  const std::string plan = "doe plan --design L4 --factors A,B --json -q --seed 7 ";
  const CliRun on = run_tdk(plan + "--randomize -o " + (dir / "a").string());
  ASSERT_EQ(on.rc, 0) << on.err;
  EXPECT_TRUE(nlohmann::json::parse(on.out)["randomized"].get<bool>());
  const CliRun off = run_tdk(plan + "--randomize=false -o " + (dir / "b").string());
  ASSERT_EQ(off.rc, 0) << off.err;
  EXPECT_FALSE(nlohmann::json::parse(off.out)["randomized"].get<bool>());
  fs::remove_all(dir);
}

TEST(Cli, ListFlagsTakeCommasOrATomlArray) {
  const fs::path dir = scratch("lists");
  const std::string plan = "doe plan --design box_behnken --factors A,B,C --json -q --randomize=false ";
  const CliRun commas = run_tdk(plan + "--low 5,45,80 --high 25,55,140 -o " + (dir / "a").string());
  const CliRun array = run_tdk(plan + "--low '[5,45,80]' --high '[25,55,140]' -o " + (dir / "b").string());
  ASSERT_EQ(commas.rc, 0) << commas.err;
  ASSERT_EQ(array.rc, 0) << array.err;
  EXPECT_EQ(nlohmann::json::parse(commas.out)["run_sheet"], nlohmann::json::parse(array.out)["run_sheet"]);
  EXPECT_EQ(tdk::app::list_value_to_toml("A, B"), "[\"A\", \"B\"]");
  EXPECT_EQ(tdk::app::list_value_to_toml("1,-2.5e3"), "[1, -2.5e3]");
  EXPECT_EQ(tdk::app::list_value_to_toml("[1,2]"), "[1,2]");
  fs::remove_all(dir);
}

TEST(Cli, TwoVerbsOnOneStudyWriteTwoFolders) {
  const fs::path dir = scratch("folders");
  tdk::io::write_file_atomic(dir / "t.toml", "[steps]\nfrom = [\"cn72\"]\nto = [\"cn50\"]\n");
  ASSERT_EQ(run_tdk("tray steps t.toml -q", dir).rc, 0);
  ASSERT_EQ(run_tdk("tray list t.toml -q", dir).rc, 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "t" / "tray-steps" / "steps.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "t" / "tray-list" / "trays.csv"));
  const auto steps = nlohmann::json::parse(tdk::test::read_all(dir / "out" / "t" / "tray-steps" / "summary.json"));
  EXPECT_EQ(steps["capability"], "tray steps");
  fs::remove_all(dir);
}

TEST(Cli, AStudyNamedLikeAShellCommandRunsNothingWithPng) {
  // Before, the PNG writer built a shell command from the output path: this name ran `touch X`.
  const fs::path dir = scratch("inject");
  const std::string name = "s'$(touch X)'.toml";
  tdk::io::write_file_atomic(dir / name, "[steps]\nfrom = [\"cn72\"]\nto = [\"cn50\"]\n");
  const CliRun r = run_tdk({"tray", "steps", name, "--png", "-q"}, dir);
  EXPECT_FALSE(fs::exists(dir / "X")) << "a file name was run as a shell command";
  // rsvg-convert may be missing (exit 1); when it is there, the PNG is written under the odd name.
  if (r.rc == 0) {
    EXPECT_TRUE(fs::exists(dir / "out" / "s'$(touch X)'" / "tray-steps" / "steps.png"));
  }
  fs::remove_all(dir);
}

}  // namespace

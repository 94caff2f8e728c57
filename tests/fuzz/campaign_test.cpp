// The hostile-input campaign's cases as one table: a study (an example, a mutation of one, or a
// file written here) and flags -> the exit code `tdk` must give and a fragment its message must
// hold. Exit codes: 0 ok, 1 runtime or I/O error, 2 usage or input error, 3 finished but failing,
// 130 interrupted. An input error also writes nothing.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "common/paths.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kExamples = fs::path(TDK_TESTDATA_DIR).parent_path().parent_path().parent_path() / "examples";

struct Outcome {
  int rc = -1;
  std::string err;
};

fs::path scratch_dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("tdk_campaign_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

// Starts `tdk ARGS` in `cwd` with stderr to `err_file`, stdout discarded.
pid_t start_tdk(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& err_file) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    const int e = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int o = ::open("/dev/null", O_WRONLY);
    const int i = ::open("/dev/null", O_RDONLY);
    ::dup2(e, 2), ::dup2(o, 1), ::dup2(i, 0);
    std::vector<char*> argv;
    std::string exe = TDK_CLI_PATH;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

Outcome finish(pid_t pid, const fs::path& err_file) {
  int st = 0;
  ::waitpid(pid, &st, 0);
  Outcome r;
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  std::ifstream f(err_file);
  r.err.assign(std::istreambuf_iterator<char>(f), {});
  return r;
}

Outcome run_tdk(const std::vector<std::string>& args, const fs::path& cwd) {
  const fs::path err = cwd / "stderr.txt";
  return finish(start_tdk(args, cwd, err), err);
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string example(const std::string& name) { return (kExamples / name).string(); }

// One case: `args` after `tdk`, with "{dir}" replaced by the case's scratch folder (where `files`
// are written first).
struct Case {
  std::string name;
  std::vector<std::string> args;
  int rc;
  std::string fragment;  // must appear in stderr
  std::vector<std::pair<std::string, std::string>> files = {};
  std::string output = {};  // a file the run must write (in {dir}/out)
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string deep_key(int levels) {
  std::string s = "a";
  for (int i = 1; i < levels; ++i) s += ".a";
  return s + " = 1\n";
}

const std::string kDoeStudy =
    "data = \"runs.csv\"\nfactors = [\"X1\", \"X2\", \"X3\"]\nresponses = [\"Y\"]\ncoded = true\nmodel = \"linear\"\n";
std::string doe_runs(const std::string& tweak_row_5) {
  std::string s = "X1,X2,X3,Y\n";
  const int lv[8][3] = {{-1, -1, -1}, {1, -1, -1}, {-1, 1, -1}, {1, 1, -1},
                        {-1, -1, 1},  {1, -1, 1},  {-1, 1, 1},  {1, 1, 1}};
  for (int r = 0; r < 8; ++r) {
    if (r == 4 && !tweak_row_5.empty()) {
      s += tweak_row_5 + "\n";
      continue;
    }
    s += std::to_string(lv[r][0]) + "," + std::to_string(lv[r][1]) + "," + std::to_string(lv[r][2]) + "," +
         std::to_string(10 + r + (r % 3) * 0.5) + "\n";
  }
  return s + "0,0,0,14\n0,0,0,14.5\n";
}

std::vector<Case> cases() {
  const std::string cam = example("seed001_cam.toml"), feed = example("seed003_feed.toml"),
                    planet = example("seed002_paper.toml"), dem = example("dem_settle.toml");
  return {
      // 1. A dotted key 35,000 levels deep overflowed the TOML parser's stack (exit 139).
      {"deep_dotted_key", {"cam", "run", "{dir}/d.toml"}, 2, "nest", {{"d.toml", deep_key(35000)}}},
      {"deep_table_header",
       {"cam", "run", "{dir}/d.toml"},
       2,
       "nest",
       {{"d.toml", "[" + deep_key(100).substr(0, 199) + "]\n"}}},
      {"deep_set_key", {"cam", "run", cam, "--set", deep_key(100).substr(0, 199) + "=1"}, 2, "levels"},
      // 2. An index that failed its range check was used before the errors were reported.
      {"pose_index_out_of_range",
       {"planetary", "synth", planet, "--set", "planting.hole_pose_a=1000000000"},
       2,
       "hole_pose_a"},
      // 6., 9. A study that is not a regular file, or a folder.
      {"dev_zero_as_study", {"cam", "run", "/dev/zero"}, 2, "not a regular file"},
      {"folder_as_study", {"cam", "run", "{dir}"}, 2, "folder"},
      {"huge_study_file",
       {"cam", "run", "{dir}/big.toml"},
       2,
       "more than",
       {{"big.toml", "# " + std::string(17 << 20, 'x') + "\n"}}},
      // 8. A stray quote merged two runs; 9. duplicated column names.
      {"csv_stray_quote",
       {"doe", "analyze", "{dir}/s.toml"},
       2,
       "quote",
       {{"s.toml", kDoeStudy}, {"runs.csv", doe_runs("-1,-1,1,14\"")}}},
      {"csv_quote_never_closed",
       {"doe", "analyze", "{dir}/s.toml"},
       2,
       "never closed",
       {{"s.toml", kDoeStudy}, {"runs.csv", doe_runs("\"-1,-1,1,14")}}},
      {"csv_duplicate_column",
       {"doe", "analyze", "{dir}/s.toml"},
       2,
       "given twice",
       {{"s.toml", kDoeStudy}, {"runs.csv", "X1,X2,X3,X1,Y\n" + doe_runs("").substr(11)}}},
      {"csv_good_runs",
       {"doe", "analyze", "{dir}/s.toml", "-o", "{dir}/out"},
       0,
       "",
       {{"s.toml", kDoeStudy}, {"runs.csv", doe_runs("")}}},
      // 9. Two schedules whose names map to one file name.
      {"schedule_names_collide",
       {"cam", "run", cam, "--set", "schedule[0].name=a b", "--set", "schedule[1].name=a-b"},
       2,
       "would both write"},
      // 10. Infinite and absurd numbers.
      {"cam_speed_inf", {"cam", "run", cam, "--set", "drive.speed_r_per_min=inf"}, 2, "finite"},
      {"cam_speed_nan", {"cam", "run", cam, "--set", "drive.speed_r_per_min=nan"}, 2, "not a number"},
      {"conveyor_speed_inf", {"feed", "limits", feed, "--set", "device.conveyor_speed_mm_per_s=inf"}, 2, "finite"},
      {"dem_friction_inf", {"dem", "run", dem, "--set", "dem.pair[0].friction=inf"}, 2, "finite"},
      {"dem_duration_inf", {"dem", "run", dem, "--set", "dem.duration_s=inf"}, 2, "finite"},
      {"dem_duration_1e300", {"dem", "run", dem, "--set", "dem.duration_s=1e300"}, 2, "physical"},
      {"bound_inf", {"planetary", "synth", planet, "--set", "paper.bound_mm=inf"}, 2, "finite"},
      {"bound_1e308", {"planetary", "synth", planet, "--set", "paper.bound_mm=1e308"}, 2, "physical"},
      // 12. doe plan: duplicate factors, infinite alpha, low >= high.
      {"plan_duplicate_factors", {"doe", "plan", "--design", "ccd", "--factors", "A,A", "-o", "{dir}/out"}, 2, "twice"},
      {"plan_alpha_inf",
       {"doe", "plan", "--design", "ccd", "--factors", "A,B", "--alpha", "inf", "-o", "{dir}/out"},
       2,
       "finite"},
      {"plan_low_not_below_high",
       {"doe", "plan", "--design", "ccd", "--factors", "A,B", "--low", "[5,5]", "--high", "[5,1]", "-o", "{dir}/out"},
       2,
       "must exceed"},
      // 12. --seed -1 wrapped to 2^64 - 1.
      {"negative_seed", {"cam", "run", cam, "--seed", "-1"}, 2, "seed"},
      // 12. --set and arrays of tables: one entry addressed, the whole array never replaced.
      // (exit 3: the example's cam fails one of its requirements, as without the override)
      {"set_array_entry",
       {"cam", "schedule", cam, "--set", "schedule[1].name=renamed", "-o", "{dir}/out"},
       3,
       "",
       {},
       "schedule_renamed.csv"},
      {"set_array_without_index", {"cam", "run", cam, "--set", "schedule.name=x"}, 2, "schedule[0]"},
      {"set_array_index_too_large", {"cam", "run", cam, "--set", "schedule[99].name=x"}, 2, "no entry [99]"},
      {"set_replaces_table", {"cam", "run", cam, "--set", "drive=5"}, 2, "is a table"},
      // 12. A 10 MB value is not echoed whole.
      {"huge_value_not_echoed",
       {"cam", "run", "{dir}/v.toml"},
       2,
       "more bytes",
       {{"v.toml", "[contact]\nmodel = \"" + std::string(1 << 20, 'x') + "\"\n"}}},
      // 12. An I/O error names the target and the operating system's reason.
      {"output_in_a_file", {"cam", "run", cam, "-o", "{dir}/blocker/out"}, 1, "Not a directory", {{"blocker", "x"}}},
  };
}

class Campaign : public ::testing::TestWithParam<Case> {};

TEST_P(Campaign, ExitCodeAndMessage) {
  const Case& c = GetParam();
  const fs::path dir = scratch_dir() / c.name;
  fs::create_directories(dir);
  for (const auto& [name, text] : c.files) write(dir / name, text);
  std::vector<std::string> args;
  for (std::string a : c.args) {
    if (auto at = a.find("{dir}"); at != std::string::npos) a.replace(at, 5, dir.string());
    args.push_back(a);
  }
  if (std::find(args.begin(), args.end(), "-o") == args.end()) args.insert(args.end(), {"-o", (dir / "out").string()});
  const Outcome r = run_tdk(args, dir);
  EXPECT_EQ(r.rc, c.rc) << r.err.substr(0, 2000);
  if (!c.fragment.empty()) {
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err.substr(0, 2000);
  }
  EXPECT_LT(r.err.size(), 20000u) << "stderr echoes too much";
  if (c.rc == 2) {
    EXPECT_FALSE(fs::exists(dir / "out")) << "an input error wrote files";
  }
  if (!c.output.empty()) {
    EXPECT_TRUE(fs::exists(dir / "out" / c.output)) << c.output;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, Campaign, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

// 4. A single Ctrl-C (or SIGTERM) stops `doe analyze` within a second, exit 130: six factors, the
// quadratic model with sequential sums of squares (28 fits) over 200,000 runs, which would run for
// many seconds.
TEST(CampaignInterrupt, DoeAnalyzeStopsWithinASecond) {
  const fs::path dir = scratch_dir() / "interrupt";
  fs::create_directories(dir);
  write(dir / "s.toml",
        "data = \"runs.csv\"\nfactors = [\"A\", \"B\", \"C\", \"D\", \"E\", \"F\"]\nresponses = [\"Y\"]\n"
        "coded = true\nss = \"sequential\"\n");
  {
    std::ofstream f(dir / "runs.csv");
    f << "A,B,C,D,E,F,Y\n";
    std::uint64_t g = 12345;
    auto u = [&] {
      return static_cast<double>((g = g * 6364136223846793005ULL + 1442695040888963407ULL) >> 11) * 0x1p-53;
    };
    for (int i = 0; i < 200000; ++i) {
      double x[6], y = 1;
      for (double& v : x) v = 2 * u() - 1, y += v * v;
      f << x[0] << ',' << x[1] << ',' << x[2] << ',' << x[3] << ',' << x[4] << ',' << x[5] << ',' << y + u() << '\n';
    }
  }
  for (int sig : {SIGINT, SIGTERM}) {
    const fs::path err = dir / "stderr.txt";
    const pid_t pid = start_tdk({"doe", "analyze", (dir / "s.toml").string(), "-o", (dir / "out").string()}, dir, err);
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    const auto t0 = std::chrono::steady_clock::now();
    ::kill(pid, sig);
    const Outcome r = finish(pid, err);
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.rc, 130) << "signal " << sig << ": " << r.err;
    // 1 s is the requirement; under the sanitizers every step is several times slower.
    EXPECT_LT(waited, std::getenv("TDK_SANITIZED") ? 3.0 : 1.0) << "signal " << sig;
    EXPECT_FALSE(fs::exists(dir / "out" / "summary.json")) << "an interrupted analysis wrote results";
  }
}

}  // namespace

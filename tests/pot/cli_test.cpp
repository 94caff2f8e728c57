// `tdk pot`: bad input is exit 2 with nothing written; a small pot writes every output; the series
// plan is Table 4's and the L9 Table 5's; the report reads trends from run summaries.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "small_pot.hpp"
#include "tdk/pot/series.hpp"
#include "tdk/sweep/runner.hpp"

namespace {

using namespace tdk;
namespace fs = std::filesystem;

fs::path write_study(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(PotCli, BadInputIsExitTwoNamingTheKeyAndWritesNothing) {
  const auto dir = test::scratch_dir("pot_cli_bad");
  const auto study = write_study(dir, "pot.toml", test::small_pot());
  for (const auto& [flag, key] : std::vector<std::pair<std::string, std::string>>{
           {"--root_opening_mm 30", "pot.needle.root_opening_mm"},
           {"--set pot.needle.start_clearance_mm=-2", "pot.needle.start_clearance_mm"},
           {"--set pot.root.base_mm=[30,0,5]", "pot.root.base_mm"},
           {"--count 5000", "pot.substrate.count"},
           {"--time_step_s 1e-4", "pot.time_step_s"}}) {
    const fs::path out = dir / "out";
    const auto r = test::run_tdk("pot extract " + study.string() + " " + flag + " -o " + out.string());
    EXPECT_EQ(r.rc, 2) << flag << "\n" << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << flag << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << flag;
  }
  fs::remove_all(dir);
}

TEST(PotCli, ExtractWritesFramesForcesSectionsAndSummary) {
  if (std::getenv("TDK_SANITIZED")) GTEST_SKIP() << "the library test runs the pot under the sanitizers";
  const auto dir = test::scratch_dir("pot_cli_run");
  const auto study =
      write_study(dir, "pot.toml", test::small_pot({.count = 120, .settle_time_s = 0.002, .speed_mm_per_s = 2000}));
  const auto r = test::run_tdk("pot extract " + study.string() + " -q -o " + (dir / "out").string());
  ASSERT_TRUE(r.rc == 0 || r.rc == 3) << r.err;  // 3: the pot kept less than 70 % of its mass
  for (const char* f :
       {"summary.json", "forces.csv", "forces.svg", "section_before.svg", "section_after.svg", "stages.csv",
        "prepared.bin", "pot_particles.pvd", "pot_roots.pvd", "pot_walls.pvd", "frames/pot_0000_particles.vtp"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  std::ifstream in(dir / "out" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(r.rc == 3, !j["after_extraction"]["success"].get<bool>());
  std::string header;
  std::getline(std::ifstream(dir / "out" / "forces.csv") >> std::ws, header);
  EXPECT_NE(header.find("needle_1_fz_N"), std::string::npos) << header;
  // A second extraction branches from the prepared pot: the same pot, the same result. With --report
  // its report section shows the summary's retained mass and peak pull.
  const auto r2 = test::run_tdk("pot extract " + study.string() + " -q --report --prepared " +
                                (dir / "out" / "prepared.bin").string() + " -o " + (dir / "out2").string());
  ASSERT_TRUE(r2.rc == 0 || r2.rc == 3) << r2.err;
  const auto j2 = nlohmann::json::parse(std::ifstream(dir / "out2" / "summary.json"));
  EXPECT_EQ(j2["state_hash"], j["state_hash"]);
  std::stringstream html;
  html << std::ifstream(dir / "out2" / "report.html").rdbuf();
  char retained[64], pull[64];
  std::snprintf(retained, sizeof retained, "%.1f %% (", j2["after_extraction"]["retained_percent"].get<double>());
  std::snprintf(pull, sizeof pull, "%.3g N", j2["peak_total_pull_N"].get<double>());
  EXPECT_NE(html.str().find("mass retained after the lift"), std::string::npos);
  EXPECT_NE(html.str().find(retained), std::string::npos) << retained;
  EXPECT_NE(html.str().find(pull), std::string::npos) << pull;
  fs::remove_all(dir);
}

TEST(PotSeries, ThePlansAreTable4AndTable5) {
  const auto t4 = pot::series_plan(pot::SeriesKind::kTable4, "/s.toml", "/p.bin");
  ASSERT_EQ(t4.plan.points.size(), 15u);
  EXPECT_EQ(t4.plan.points[0], (std::vector<double>{10, 6, 6}));   // α series at β 6°, d3 6 mm (§3.4)
  EXPECT_EQ(t4.plan.points[9], (std::vector<double>{12, 12, 6}));  // β series, level 5
  EXPECT_EQ(t4.plan.points[14], (std::vector<double>{12, 6, 10}));
  const auto l9 = pot::series_plan(pot::SeriesKind::kL9, "/s.toml", "/p.bin");
  ASSERT_EQ(l9.plan.points.size(), 9u);
  EXPECT_EQ(l9.plan.points[6], (std::vector<double>{12, 4, 8, 10}));  // Table 6 run 7: A3 B1 C3 D2
  // Every level of every factor appears three times (orthogonality of the L9).
  for (int f = 0; f < 4; ++f)
    for (int lv = 1; lv <= 3; ++lv) {
      int n = 0;
      for (const auto& row : l9.l9_levels) n += row[f] == lv;
      EXPECT_EQ(n, 3);
    }
}

TEST(PotSeries, TheReportReadsTrendsFromTheRunSummaries) {
  // Hand-written run summaries: lateral deformation rising with α, falling with β, U-shaped in d3.
  const auto dir = test::scratch_dir("pot_series_report");
  const auto plan = pot::series_plan(pot::SeriesKind::kTable4, dir / "s.toml", dir / "p.bin");
  std::ofstream(dir / "s.toml") << "[pot]\n";
  const auto runs = sweep::expand(plan.plan);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& x = runs[k].actual;
    const double lateral = plan.group[k] == "alpha"  ? x[0] - 10
                           : plan.group[k] == "beta" ? 12 - x[1]
                                                     : (x[2] - 6) * (x[2] - 6);
    nlohmann::json j = {
        {"after_extraction",
         {{"upper_deformation_mm", 1.0},
          {"lateral_deformation_mm", lateral},
          {"retained_percent", 90.0},
          {"edges_from_start", {{"upper_deformation_mm", 0.1}, {"lateral_deformation_mm", 0.2}}}}},
        {"after_transfer",
         {{"max_deformation_mm", lateral}, {"retained_percent", 80.0}, {"success_value", 1.0}, {"bonds_broken", 0}}},
        {"peak_total_pull_N", 0.5}};
    fs::create_directories(sweep::run_dir(dir, runs[k].id));
    std::ofstream(sweep::run_dir(dir, runs[k].id) / "summary.json") << j.dump();
  }
  const auto res = pot::collect_series(plan, runs, dir);
  EXPECT_EQ(res.figures.size(), 3u);
  const auto& ag = res.json["agreement"];
  auto find = [&](const std::string& s, const std::string& m) {
    for (const auto& a : ag)
      if (a["series"] == s && a["metric"] == m) return a;
    return nlohmann::json{};
  };
  EXPECT_EQ(find("alpha", "lateral")["agrees"], "yes");  // the paper's rises 0.27 -> 1.96, ours rises
  EXPECT_EQ(find("beta", "lateral")["agrees"], "no");    // the paper's rises 2.52 -> 2.68, ours falls
  EXPECT_EQ(find("d3", "argmin lateral")["tdk"], 6.0);   // the U's bottom, inside the paper's 4–8 mm
  EXPECT_EQ(find("d3", "argmin lateral")["agrees"], "yes");
  EXPECT_EQ(find("alpha", "argmin lateral")["tdk"], 10.0);
  fs::remove_all(dir);
}

}  // namespace

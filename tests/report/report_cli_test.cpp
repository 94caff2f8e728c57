// Reports and figure control through the command line: a study's [figure] section and [display]
// names (Chinese included) reach the figures; --report writes report.html into the verb's folder;
// `tdk report DIR` makes one from any output folder; CSV gets a byte-order mark only with a
// non-ASCII header, and --no-bom turns it off.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/cli.hpp"
#include "common/paths.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/plot/layout_check.hpp"

namespace fs = std::filesystem;
using tdk::test::run_tdk;

namespace {
const fs::path kExamples = fs::path(TDK_SOURCE_DIR) / "examples";

// The Box-Behnken analysis of the feeding-device paper with a house style and Chinese names.
fs::path styled_study(const fs::path& dir) {
  std::string s = tdk::io::read_file(kExamples / "seed003_bbd.toml");
  const auto at = s.find("[display]");
  EXPECT_NE(at, std::string::npos);
  s.erase(at, s.find("\n\n", at) - at);  // the example's own display names make way for these
  s.insert(at,
           "[display]\nX1 = \"机架底部高度 X1 (mm)\"\nY1_percent = \"同步率 Y1 (%)\"\n\n"
           "[figure]\nfont_family = \"SimSun, Noto Serif CJK SC, serif\"\nfont_size_pt = 9\nwidth_mm = 120\n"
           "height_mm = 90\npng_dpi = 300\ncolormap = \"coolwarm\"\n");
  std::string data = tdk::io::read_file(kExamples / "data" / "seed003_bbd.csv");
  tdk::io::write_file_atomic(dir / "data" / "seed003_bbd.csv", data);
  tdk::io::write_file_atomic(dir / "styled.toml", s);
  return dir / "styled.toml";
}
}  // namespace

TEST(ReportCli, FigureSectionAndDisplayNamesReachEveryFigureAndReportWritesAPage) {
  const fs::path dir = tdk::test::scratch_dir("report_cli");
  const fs::path study = styled_study(dir);
  const auto r = run_tdk({"doe", "analyze", study.string(), "-q", "--report", "-o", (dir / "out").string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  int svgs = 0;
  bool chinese = false;
  for (const auto& e : fs::directory_iterator(dir / "out")) {
    if (e.path().extension() != ".svg") continue;
    const std::string svg = tdk::io::read_file(e.path());
    if (svg.find("<svg x=") != std::string::npos || svg.find("font-family=\"SimSun") == std::string::npos) {
      ADD_FAILURE() << e.path().filename() << " does not take the [figure] font";
      continue;
    }
    ++svgs;
    // 3-D surfaces keep their own size; the 2-D figures are 120 x 90 mm (96 px per inch).
    if (e.path().filename().string().find("_surface_") == std::string::npos) {
      EXPECT_NE(svg.find("width=\"453.54\" height=\"340.16\""), std::string::npos) << e.path().filename();
    }
    chinese = chinese || svg.find("同步率 Y1 (%)") != std::string::npos;
    const auto problems = tdk::plot::svg_layout_problems(svg);
    EXPECT_TRUE(problems.empty()) << e.path().filename() << ": " << (problems.empty() ? "" : problems.front());
  }
  EXPECT_GE(svgs, 20);
  EXPECT_TRUE(chinese) << "the Chinese display name is on the figures";
  // --report: the page is in the verb's own folder.
  const std::string html = tdk::io::read_file(dir / "out" / "report.html");
  EXPECT_NE(html.find("Summary of verdicts"), std::string::npos);
  EXPECT_NE(html.find("Hu et al. (2022)"), std::string::npos);
  EXPECT_EQ(html.find("seed 003"), std::string::npos);
  // An ASCII header gets no byte-order mark (a non-ASCII one does: tests/io/csv_format_test.cpp).
  const std::string coef = tdk::io::read_file(dir / "out" / "Y1_percent_coefficients.csv");
  EXPECT_NE(coef.rfind("\xEF\xBB\xBF", 0), 0u);
  fs::remove_all(dir);
}

TEST(ReportCli, ReportDirBuildsAPageFromAnyOutputFolder) {
  const fs::path dir = tdk::test::scratch_dir("report_dir");
  const auto a =
      run_tdk({"doe", "analyze", (kExamples / "seed003_bbd.toml").string(), "-q", "-o", (dir / "o").string()});
  ASSERT_EQ(a.rc, 0) << a.err;
  ASSERT_FALSE(fs::exists(dir / "o" / "report.html"));
  const auto r = run_tdk({"report", (dir / "o").string(), "-q"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string html = tdk::io::read_file(dir / "o" / "report.html");
  EXPECT_NE(html.find("tdk doe analyze (seed003_bbd.toml)"), std::string::npos);
  EXPECT_NE(html.find("<div class=\"figs\">"), std::string::npos);
  EXPECT_NE(html.find("<details>"), std::string::npos);
  EXPECT_EQ(html.find(kExamples.string()), std::string::npos) << "no path outside the folder";
  EXPECT_EQ(run_tdk({"report", (dir / "missing").string(), "-q"}).rc, 2);
  fs::remove_all(dir);
}

// The report page: its structure (contents, summary of verdicts first, folded long tables, no table
// twice, unique titles, anchors that resolve, papers cited by authors and year) and, in headless
// Chromium, a screenshot and the check that nothing is wider than the window.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>

#include "tdk/io/atomic_file.hpp"
#include "tdk/plot/figure.hpp"
#include "tdk/report/section.hpp"

namespace fs = std::filesystem;
using tdk::Table;
using tdk::report::Section;

namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// A page like the demo's: two studies of one title, figures, a 30-column table with long text, a
// 40-row table shown twice, requirements with a failure, an audit.
std::string page() {
  Table wide;
  std::vector<std::string> cols;
  for (int c = 0; c < 30; ++c) cols.push_back("column_with_a_long_name_" + std::to_string(c));
  wide = Table(cols);
  std::vector<tdk::Cell> row;
  for (int c = 0; c < 30; ++c) row.emplace_back(std::string("a long cell text without any break ") + std::to_string(c));
  wide.add_row(row);
  Table longt({"run", "value", "verdict"});
  for (int r = 0; r < 40; ++r)
    longt.add_row({static_cast<long long>(r), r * 0.5, std::string(r == 7 ? "FAIL" : "pass")});
  tdk::CheckList checks;
  checks.checks.push_back(tdk::make_check("a.b", "picking angle", "deg", 31, 0, 30, "seed 002, §1.2.1 (1)"));
  checks.checks.push_back(tdk::make_check("a.c", "depth", "mm", 40, 30, 60));
  tdk::Audit audit;
  audit.source = "seed 001";
  audit.add({"x", "pressure angle", "deg", 30.0, 30.0, tdk::Verdict::kAgrees, "eq. (3)", ""});
  Section dem("dem", "DEM studies");
  for (const char* name : {"dem_settle", "dem_root_pull"}) {
    Section run("dem_run", "DEM run");
    tdk::plot::Figure f("Energies of the spheres settling in a box", "time (s)", "energy (mJ)");
    f.line({0, 1, 2}, {1, 0.5, 0.2}, "kinetic");
    for (int k = 0; k < 3; ++k) run.figure(f.svg(), "energy.svg");
    run.table(longt, "frames");
    run.checks(checks, "requirements");
    dem.append(run, name);
  }
  Section cam("cam", "Cam end-effector (seed 001)");
  cam.audit(audit);
  cam.table(wide, "every column");
  return tdk::report::render_html({cam, dem}, "tdk demo", "Studies of seed 001, seed 002 and seed 003.");
}

}  // namespace

TEST(Report, StructureOfThePage) {
  const std::string h = page();
  // Contents and the summary of verdicts come before the first study.
  const auto contents = h.find("id=\"contents\""), summary = h.find("id=\"summary\""), first = h.find("id=\"cam\"");
  ASSERT_NE(summary, std::string::npos);
  EXPECT_LT(contents, summary);
  EXPECT_LT(summary, first);
  // Every failing row is listed in the summary: 2 studies x (1 check + 1 table row).
  EXPECT_NE(h.find("4 failing or differing rows"), std::string::npos);
  // Long tables folded; the same table a second time is not shown again.
  EXPECT_GE(count(h, "<details>"), 1u);
  EXPECT_NE(h.find("(the same table as above)"), std::string::npos);
  EXPECT_EQ(count(h, "<caption>requirements</caption>"), 1u);
  // Figures in a grid, captioned with what they show.
  EXPECT_NE(h.find("<div class=\"figs\">"), std::string::npos);
  EXPECT_NE(h.find("<figcaption>Energies of the spheres settling in a box"), std::string::npos);
  // Unique titles and anchors; every link of the contents has its target.
  const std::regex h3("<h3 id=\"([^\"]*)\">([^<]*)</h3>");
  std::set<std::string> ids, titles;
  for (auto it = std::sregex_iterator(h.begin(), h.end(), h3); it != std::sregex_iterator(); ++it) {
    EXPECT_TRUE(ids.insert((*it)[1]).second) << (*it)[1];
    EXPECT_TRUE(titles.insert((*it)[2]).second) << (*it)[2];
  }
  EXPECT_EQ(ids.size(), 2u);
  const std::regex link("href=\"#([^\"]*)\"");
  for (auto it = std::sregex_iterator(h.begin(), h.end(), link); it != std::sregex_iterator(); ++it)
    EXPECT_NE(h.find("id=\"" + (*it)[1].str() + "\""), std::string::npos) << (*it)[1];
  // Papers by authors and year, cited in full once; no "seed 00N" in the text.
  EXPECT_EQ(h.find("seed 00"), std::string::npos);
  EXPECT_NE(h.find("Cui et al. (2022)"), std::string::npos);
  EXPECT_NE(h.find("Chen et al. (2026), §1.2.1 (1)"), std::string::npos);
  EXPECT_NE(h.find("Journal of Mechanical Transmission 50(1)"), std::string::npos);
}

TEST(Report, NothingOverflowsThePageInHeadlessChromium) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) GTEST_SKIP() << "chromium is not installed";
  const fs::path dir = fs::temp_directory_path() / ("tdk_report_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string h = page();
  // After layout: the document's width against the window's, written into the DOM that is dumped.
  const std::string probe =
      "<script>window.addEventListener('load',function(){var d=document.documentElement;"
      "document.body.setAttribute('data-overflow',d.scrollWidth>window.innerWidth?'yes':'no');"
      "document.body.setAttribute('data-widths',d.scrollWidth+' '+window.innerWidth);});</script>";
  h.insert(h.rfind("</body>"), probe);
  tdk::io::write_file_atomic(dir / "report.html", h);
  const char* keep = std::getenv("TDK_REPORT_SCREENSHOT");  // a file name to keep the screenshot
  const fs::path png = keep && *keep ? fs::path(keep) : dir / "report.png";
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1000,1400 "
      "--screenshot='" +
      png.string() + "' --dump-dom 'file://" + (dir / "report.html").string() + "' 2>/dev/null";
  std::string dom;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) dom.append(buf, n);
    ::pclose(p);
  }
  ASSERT_NE(dom.find("data-overflow="), std::string::npos) << "chromium did not run the page";
  const auto w = dom.find("data-widths=\"");
  EXPECT_NE(dom.find("data-overflow=\"no\""), std::string::npos) << dom.substr(w, 30);
  EXPECT_GT(fs::file_size(png), 10'000u);  // a real screenshot, not an empty page
  fs::remove_all(dir);
}

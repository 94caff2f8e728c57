// The built `tdk` binary: exit codes 0 and 2, the JSON keys the issue names, and bad input that
// writes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "doe_helpers.hpp"

namespace tdk::doe {
namespace {

namespace fs = std::filesystem;

using ::tdk::test::CliRun;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("tdk_doe_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  CliRun tdk(const std::string& args) { return ::tdk::test::run_tdk(args); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }
  fs::path dir;
};

TEST_F(Cli, Seed003JsonHasTheIssuesKeys) {
  const auto r =
      tdk("doe analyze " + (test::examples() / "seed003_bbd.toml").string() + " --json -q -o " + (dir / "o").string());
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& y1 = j.at("responses").at(0);
  EXPECT_EQ(y1.at("name"), "Y1_percent");
  for (const char* k : {"term", "estimate", "std_error", "t", "p"})
    EXPECT_TRUE(y1.at("coefficients").at(1).contains(k)) << k;
  std::vector<std::string> sources;
  for (const auto& a : y1.at("anova")) {
    for (const char* k : {"source", "ss", "df", "ms", "f", "p"}) EXPECT_TRUE(a.contains(k)) << k;
    sources.push_back(a.at("source"));
  }
  EXPECT_EQ(sources, (std::vector<std::string>{"Model", "X1", "X2", "X3", "X1*X2", "X1*X3", "X2*X3", "X1^2", "X2^2",
                                               "X3^2", "Residual", "Lack of Fit", "Pure Error", "Cor Total"}));
  for (const char* k : {"r2", "adj_r2", "pred_r2", "press", "adeq_precision", "std_dev", "mean", "cv_percent"})
    EXPECT_TRUE(y1.at("fit").contains(k)) << k;
  const auto& o = j.at("optimum");
  EXPECT_NEAR(o.at("actual").at("X1").get<double>(), 10.66, 0.005);
  EXPECT_NEAR(o.at("actual").at("X3").get<double>(), 140.0, 0.005);
  for (const char* k : {"coded", "actual", "predicted", "overall_desirability", "desirability", "confirmation"})
    EXPECT_TRUE(o.contains(k)) << k;
  EXPECT_TRUE(j.contains("optimum_default_bounds"));
  // The default-bounds optimum lies on the ridge where Y1 just stays at d = 1; the simplex polish
  // alone stopped at D = 0.926654 (10.70, 49.88, 135.77). Another search (the one quoted in the
  // issue that reported this) finds D = 0.926662 at (10.651, 49.868, 135.820): the ridge polish must
  // reach it, to the precision that search was quoted to (1e-6 in D, 0.001 in the factors).
  const auto& od = j.at("optimum_default_bounds");
  EXPECT_GE(od.at("overall_desirability").get<double>(), 0.926662 - 1e-6);
  EXPECT_NEAR(od.at("actual").at("X1").get<double>(), 10.651, 1e-3);
  EXPECT_NEAR(od.at("actual").at("X2").get<double>(), 49.868, 1e-3);
  EXPECT_NEAR(od.at("actual").at("X3").get<double>(), 135.820, 1e-3);
  EXPECT_TRUE(fs::exists(dir / "o" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "o" / "Y1_percent_contour_X1_X2.svg"));
}

TEST_F(Cli, Seed001RangeJsonAndAudit) {
  const auto r = tdk("doe analyze " + (test::examples() / "seed001_l9_range.toml").string() + " --json -q -o " +
                     (dir / "o").string());
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& d = j.at("responses").at(0).at("factors").at(3);
  EXPECT_EQ(d.at("factor"), "D");
  EXPECT_NEAR(d.at("k").at(2).get<double>(), 3.3433, 5e-5);
  EXPECT_NEAR(d.at("R").get<double>(), 1.0867, 5e-5);
  EXPECT_TRUE(d.contains("best_level_smaller"));
  EXPECT_EQ(j.at("responses").at(0).at("best_smaller"), "A1B3C1D1");
  EXPECT_EQ(j.at("responses").at(1).at("best_larger"), "A1B1C3D1");
  // The audit flags exactly D's k3 and R of Table 7 (printed 2.95 and 0.69).
  std::vector<std::string> differ;
  for (const auto& a : j.at("audit").at("rows"))
    if (a.at("verdict") == "differs") differ.push_back(a.at("id"));
  EXPECT_EQ(differ, (std::vector<std::string>{"table7.D.k3", "table7.D.R"}));
}

TEST_F(Cli, PlanWritesARunSheet) {
  const auto r =
      tdk("doe plan --design box_behnken --factors A,B,C --low '[5,45,80]' --high '[25,55,140]' --json -q "
          "--seed 7 -o " +
          (dir / "p").string());
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("runs"), 15);
  EXPECT_TRUE(fs::exists(dir / "p" / "run_sheet.csv"));
  const auto again =
      tdk("doe plan --design box_behnken --factors A,B,C --low '[5,45,80]' --high '[25,55,140]' --json "
          "-q --seed 7 --out " +
          (dir / "p2").string());
  EXPECT_EQ(slurp(dir / "p" / "run_sheet.csv"), slurp(dir / "p2" / "run_sheet.csv"));  // same seed, same bytes
  EXPECT_EQ(tdk("doe plan --design L7 --factors A -q -o " + (dir / "p3").string()).rc, 2);
  EXPECT_FALSE(fs::exists(dir / "p3"));
}

// A planned run sheet, filled in, analyses: the model's coefficients come back (coded from the
// actual columns with low/high, and identical when the coded columns are analysed instead).
TEST_F(Cli, PlannedRunSheetRoundTrips) {
  ASSERT_EQ(tdk("doe plan --design box_behnken --factors A,B,C --units mm,mm,deg --low '[5,45,80]' --high "
                "'[25,55,140]' --responses y --centre_points 4 -q --seed 5 -o " +
                (dir / "p").string())
                .rc,
            0);
  const auto sheet = io::read_csv(dir / "p" / "run_sheet.csv");
  ASSERT_EQ(sheet.row_count(), 16u);
  std::string csv;
  for (std::size_t c = 0; c < sheet.header.size(); ++c) csv += (c ? "," : "") + sheet.header[c];
  csv += "\n";
  for (std::size_t i = 0; i < sheet.row_count(); ++i) {
    const double a = std::stod(std::string(sheet.cell(i, 2))), b = std::stod(std::string(sheet.cell(i, 3))),
                 c = std::stod(std::string(sheet.cell(i, 4)));
    // y = 10 + 2A − B + 0.5AB − 1.5A² + 0.3C, plus a small fixed disturbance so the residual is not zero.
    const double e = 0.01 * (static_cast<double>((std::stoi(std::string(sheet.cell(i, 1))) * 7) % 5) - 2.0);
    const double y = 10 + 2 * a - b + 0.5 * a * b - 1.5 * a * a + 0.3 * c + e;
    for (std::size_t k = 0; k + 1 < sheet.header.size(); ++k) csv += std::string(sheet.cell(i, k)) + ",";
    csv += fmt::format("{}\n", y);
  }
  write("filled.csv", csv);
  write("a.toml",
        "data = \"filled.csv\"\nfactors = [\"A_mm\", \"B_mm\", \"C_deg\"]\nnames = [\"A\", \"B\", \"C\"]\n"
        "low = [5, 45, 80]\nhigh = [25, 55, 140]\nresponses = [\"y\"]\ndesign = \"box_behnken\"\n");
  write("c.toml",
        "data = \"filled.csv\"\nfactors = [\"A_coded\", \"B_coded\", \"C_coded\"]\nnames = [\"A\", \"B\", "
        "\"C\"]\ncoded = true\nresponses = [\"y\"]\n");
  const auto ra = tdk("doe analyze " + (dir / "a.toml").string() + " --json -q -o " + (dir / "oa").string());
  const auto rc = tdk("doe analyze " + (dir / "c.toml").string() + " --json -q -o " + (dir / "oc").string());
  ASSERT_EQ(ra.rc, 0) << ra.err;
  ASSERT_EQ(rc.rc, 0) << rc.err;
  const auto ja = nlohmann::json::parse(ra.out), jc = nlohmann::json::parse(rc.out);
  const std::map<std::string, double> truth = {{"Intercept", 10}, {"A", 2},   {"B", -1},     {"C", 0.3}, {"A*B", 0.5},
                                               {"A*C", 0},        {"B*C", 0}, {"A^2", -1.5}, {"B^2", 0}, {"C^2", 0}};
  for (const auto& c : ja.at("responses").at(0).at("coefficients")) {
    // The disturbance is at most 0.02: every coefficient within 0.03 of the truth.
    EXPECT_NEAR(c.at("estimate").get<double>(), truth.at(c.at("term")), 0.03) << c.at("term");
  }
  const auto& ca = ja.at("responses").at(0).at("coefficients");
  const auto& cc = jc.at("responses").at(0).at("coefficients");
  for (std::size_t i = 0; i < ca.size(); ++i)
    EXPECT_NEAR(ca.at(i).at("estimate").get<double>(), cc.at(i).at("estimate").get<double>(), 1e-12);
}

// Bad input: exit 2, a message naming the file (and row and column where there is one), nothing written.
class CliBadInput : public Cli {
 protected:
  CliRun analyze(const std::string& csv, const std::string& extra = "") {
    write("data.csv", csv);
    write("study.toml",
          "data = \"data.csv\"\nfactors = [\"A\", \"B\"]\nresponses = [\"y\"]\ncoded = true\nmodel = "
          "\"linear\"\n" +
              extra);
    return tdk("doe analyze " + (dir / "study.toml").string() + " -o " + (dir / "out").string());
  }
  const std::string good = "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,5\n0,0,3\n";
};

TEST_F(CliBadInput, GoodDataRuns) {
  const auto r = analyze(good);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
}

TEST_F(CliBadInput, MissingColumn) {
  const auto r = analyze("A,C,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,5\n");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("data.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("column B"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(CliBadInput, NonNumericCell) {
  const auto r = analyze("A,B,y\n-1,-1,1\n1,-1,2\n-1,1,abc\n1,1,5\n0,0,3\n");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("data.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("abc"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(CliBadInput, LevelTheDesignDoesNotHave) {
  const auto r = analyze("A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,0.5,5\n0,0,3\n", "design = \"face_centred\"\n");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("row 4, column B"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("data.csv:5"), std::string::npos) << r.err;  // file line 5
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(CliBadInput, TooFewRunsForTheModel) {
  const auto r = analyze("A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n", "");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("too few runs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(CliBadInput, SingularDesignMatrix) {
  const auto r = analyze("A,B,y\n-1,-1,1\n1,1,2\n-1,-1,3\n1,1,5\n0,0,3\n");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("singular design matrix"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(CliBadInput, UnknownStudyKey) {
  const auto r = analyze(good, "modle = \"quadratic\"\n");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("modle"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace tdk::doe

// The planetary study through the library alone (no CLI): parsing refuses bad input before any value
// is used, validate() names each problem's own key, a buildable synthesis returns its typed verdict,
// a cancelled run stops, and the paper audit writes its reasons from the numbers.
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "common/paths.hpp"
#include "sample_design.hpp"
#include "tdk/io/study.hpp"
#include "tdk/planetary/paper_audit.hpp"
#include "tdk/planetary/study.hpp"
#include "tdk/planetary/study_run.hpp"

using namespace tdk;
using namespace tdk::planetary;

namespace {
using test_designs::kGivenDesign;
const char* const kPoses = test_designs::kTable2Poses;
// A search of about a second: two harmonics, a coarse grid, one short DE start.
const char* kSmallSearch = R"(
[buildable]
harmonics = 2
samples = 90
final_samples = 720
starts = 1
generations = 5
population = 30
[tolerance]
runs = 5
)";

std::vector<Problem> problems_of(const std::string& text, const io::Overrides& o = {}, StudyInputs in = {}) {
  io::Study st = io::Study::parse(text, "study.toml", o);
  try {
    parse_study(st, in);
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

bool has_key(const std::vector<Problem>& ps, const std::string& key, const std::string& words = {}) {
  for (const auto& p : ps)
    if (p.key == key && p.message.find(words) != std::string::npos) return true;
  return false;
}

std::string file_text(const std::string& name) {
  std::ifstream in(std::string(TDK_SOURCE_DIR) + "/examples/" + name);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST(PlanetaryStudy, APoseIndexOutOfRangeIsAnInputErrorNeverAnIndex) {
  // Once a crash: the range check recorded the problem, and the soil surface then read pose 10⁹.
  const std::string paper = file_text("seed002_paper.toml");
  const auto from_flag = problems_of(paper, {{"planting.hole_pose_a", "1000000000"}});
  EXPECT_TRUE(has_key(from_flag, "planting.hole_pose_a", "out of range")) << from_flag.size();
  const auto in_file = problems_of(paper + "\n[planting]\nhole_pose_b = 1000000000\n");
  EXPECT_TRUE(has_key(in_file, "planting.hole_pose_b", "out of range"));
  // Beyond this study's 10 poses: named with its value and bound.
  const auto beyond = problems_of(paper, {{"planting.picking_pose", "11"}});
  EXPECT_TRUE(has_key(beyond, "planting.picking_pose", "value 11 out of range: must be in [1, 10]")) << beyond.size();
  // A spec built in code is checked the same way by validate().
  io::Study st = io::Study::parse(paper, "paper.toml");
  StudySpec s = parse_study(st);
  s.build.planting.hole_pose_b = 10;
  EXPECT_TRUE(has_key(validate(s), "planting.hole_pose_b", "hole_pose_b = 11 names no pose: the study gives 10"));
  EXPECT_TRUE(has_key(problems_of(paper, {{"planting.picking_pose", "-3"}}), "planting.picking_pose", "out of range"));
}

TEST(PlanetaryStudy, EachProblemOfTheSearchOptionsNamesItsOwnKeyValueAndBound) {
  BuildableOptions o;
  o.ratio_min = 1.2;
  o.ratio_max = 0.9;
  o.L1_min = 0.08;
  o.L1_max = 0.07;
  o.population = 2;
  const auto ps = validate(o);
  EXPECT_TRUE(has_key(ps, "buildable.ratio_min", "ratio_min = 1.2 must lie in (0, 1)"));
  EXPECT_TRUE(has_key(ps, "buildable.ratio_max", "ratio_max = 0.9 must exceed 1"));
  EXPECT_TRUE(has_key(ps, "buildable.L1_max_mm", "L1_max_mm = 70 must exceed L1_min_mm = 80"));
  EXPECT_TRUE(has_key(ps, "buildable.population", "population = 2"));
  EXPECT_EQ(ps.size(), 4u);
  EXPECT_TRUE(validate(BuildableOptions{}).empty());
  // From a study file: at the key, with its line.
  const auto fp = problems_of(std::string(kPoses) + "[buildable]\nratio_max = 0.9\n");
  ASSERT_TRUE(has_key(fp, "buildable.ratio_max", "must exceed 1"));
  for (const auto& p : fp)
    if (p.key == "buildable.ratio_max") {
      EXPECT_GT(p.line, 0);
    }
}

TEST(PlanetaryStudy, APoseSetBeyondTheKeyPoseLimitIsRefused) {
  const auto dir = std::filesystem::temp_directory_path() / ("tdk_planetary_study_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto csv = dir / "poses.csv";
  {
    std::ofstream f(csv);
    f << "x_mm,y_mm,angle_deg\n";
    for (std::size_t i = 0; i <= kMaxPoses; ++i)
      f << 100.0 * std::cos(0.06 * i) << "," << 100.0 * std::sin(0.06 * i) << "," << 10.0 + 0.3 * i << "\n";
  }
  StudyInputs in;
  in.poses_csv = csv;
  const auto ps = problems_of("[synthesis]\nmethod = \"paper\"\n", {}, in);
  EXPECT_TRUE(has_key(ps, "poses.x_mm", "at most 100 are accepted")) << ps.size();
  std::filesystem::remove_all(dir);
}

TEST(PlanetaryStudy, SynthRefusesADesignAndSimulateReadsIt) {
  const std::string design = std::string(kPoses) + kGivenDesign;
  StudyInputs synth;
  synth.design_allowed = false;
  EXPECT_TRUE(has_key(problems_of(design, {}, synth), "design.L1_mm", "give a [design] to `simulate`"));
  io::Study st = io::Study::parse(design, "design.toml");
  const StudySpec s = parse_study(st);
  ASSERT_TRUE(s.given.has_value());
  EXPECT_DOUBLE_EQ(s.given->design.L1, 0.092);
  EXPECT_EQ(s.given->design.direction, s.build.direction);
  // Defaults filled from other keys, after validation: the surface at the mean target height of q5, q7.
  ASSERT_TRUE(s.build.planting.surface_y.has_value());
  EXPECT_NEAR(*s.build.planting.surface_y, 0.5 * (-0.17716 - 0.17814), 1e-15);
  EXPECT_TRUE(s.build.planting.tray_edge.has_value());
}

TEST(PlanetaryLibrary, ABuildableSynthesisReturnsItsTypedVerdict) {
  // What a program linking libtdk alone does: parse, synthesise, read the verdict.
  io::Study st = io::Study::parse(std::string(kPoses) + kSmallSearch, "small.toml");
  const StudySpec spec = parse_study(st);
  RunOptions run;
  run.seed = 7;
  const SynthesisRun r = synthesize(spec, run);
  ASSERT_NE(r.summary.status, Status::kCancelled);
  const DesignVerdict& v = r.verdict();
  // The fixed checks in CheckId order, then (the gears close) the tooth checks of the generated teeth.
  ASSERT_GT(v.checks.size(), kFixedCheckCount);
  for (unsigned i = 0; i < kFixedCheckCount; ++i) {
    const auto id = static_cast<CheckId>(i);
    EXPECT_EQ(v.checks[i].id, id);
    EXPECT_EQ(v.checks[i].check.id, check_key(id));
  }
  bool gear_train = v.search_feasible, all = true;
  for (std::size_t i = 0; i < v.checks.size(); ++i) {
    if (i >= kFixedCheckCount) {
      EXPECT_EQ(v.checks[i].id, CheckId::kTooth);
      EXPECT_EQ(v.checks[i].check.id.rfind("teeth.", 0), 0u) << v.checks[i].check.id;
    }
    if (is_gear_train(v.checks[i].id)) gear_train = gear_train && v.checks[i].check.pass;
    all = all && v.checks[i].check.pass;
  }
  EXPECT_EQ(v.buildable, gear_train);
  EXPECT_EQ(v.requirements_pass, all);
  EXPECT_EQ(v.pass(), v.buildable && v.requirements_pass);
  // The search's own bounds hold through the gears: the train closes, the ratio stays in bounds.
  EXPECT_TRUE(v.at(CheckId::kGear2Closure).check.pass);
  EXPECT_TRUE(v.at(CheckId::kPlanetClosure).check.pass);
  EXPECT_GE(v.at(CheckId::kRatioMin).check.value, spec.build.ratio_min);
  EXPECT_EQ(r.seed, 7u);
}

TEST(PlanetaryLibrary, ThePapersSplitMakesTheVerdictNotBuildableByItsClosureCheck) {
  io::Study st = io::Study::parse(
      std::string(kPoses) + kSmallSearch + "[gears]\nsplit = \"legacy_ks1\"\n" + kGivenDesign, "ks1.toml");
  const SynthesisRun r = synthesize(parse_study(st));
  ASSERT_TRUE(r.given);
  EXPECT_FALSE(r.verdict().at(CheckId::kGear2Closure).check.pass);
  EXPECT_FALSE(r.verdict().buildable);
  EXPECT_FALSE(r.verdict().pass());
}

TEST(PlanetaryLibrary, ACancelledRunStopsWithStatusCancelled) {
  std::atomic<bool> stop{true};
  RunOptions run;
  run.cancel = &stop;
  io::Study sb = io::Study::parse(std::string(kPoses) + kSmallSearch, "small.toml");
  EXPECT_EQ(synthesize(parse_study(sb), run).summary.status, Status::kCancelled);
  io::Study sp = io::Study::parse(file_text("seed002_paper.toml"), "paper.toml");
  EXPECT_EQ(run_paper(parse_study(sp), run).summary.status, Status::kCancelled);
  // The tolerance Monte Carlo of a given design (up to 100000 runs) stops too.
  io::Study sg = io::Study::parse(std::string(kPoses) + kGivenDesign, "given.toml");
  const StudySpec given = parse_study(sg);
  EXPECT_EQ(synthesize(given, run).summary.status, Status::kCancelled);
  EXPECT_TRUE(simulate_design(given, given.given->design, given.given->fourier, 0.0, run).tolerance.cancelled);
}

TEST(PlanetaryPaperAudit, ReasonsAreWrittenFromTheNumbers) {
  io::Study st = io::Study::parse(file_text("seed002_paper.toml"), "paper.toml");
  const PaperRun r = run_paper(parse_study(st));
  ASSERT_TRUE(r.summary.ok());
  const Audit& a = r.audit;
  ASSERT_EQ(a.rows.size(), 1 + seed002_printed_figures().size());
  for (const auto& f : seed002_printed_figures()) {
    const AuditRow* row = a.find(f.id);
    ASSERT_NE(row, nullptr) << f.id;
    EXPECT_DOUBLE_EQ(*row->paper, f.printed);
    // The verdict follows the printed precision, and the reason says the same.
    const bool agrees = std::abs(row->computed - f.printed) <= f.precision;
    EXPECT_EQ(row->verdict, agrees ? Verdict::kAgrees : Verdict::kDiffers) << f.id;
    if (f.what != PrintedQuantity::kFitness) {
      EXPECT_NE(row->reason.find(agrees ? "rounds to the printed" : "beyond the"), std::string::npos) << row->reason;
    }
  }
  // L1 at the printed point is 83.60 mm (notes): not the printed 83 to its last digit.
  const AuditRow* L1 = a.find("planetary.L1");
  EXPECT_EQ(L1->verdict, Verdict::kDiffers);
  EXPECT_NE(L1->reason.find("83.60 mm is +0.60 mm"), std::string::npos) << L1->reason;
  // The printed point is the study's, named in the reason.
  EXPECT_NE(a.find("planetary.eq5_at_paper_point")->reason.find("(-76, 53, 7, 43)"), std::string::npos);
}

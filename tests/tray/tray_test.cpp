// Plug trays and the picking finger of seed 001 (eq. 6–10), against closed forms and the acceptance
// figures of design-equations.md (part 1 rows 11–20, part 4 B).
#include <gtest/gtest.h>

#include <cmath>

#include "tdk/core/units.hpp"
#include "tdk/tray/needle.hpp"
#include "tdk/tray/tray.hpp"

namespace tdk::tray {
namespace {

using units::from_mm;
using units::to_deg;
using units::to_mm;
using units::to_rad;
constexpr double kHalf2 = 0.005;  // printed to two decimals

const Tray& tray(const char* n) { return *find_tray(n); }

TEST(Tray, PitchAndPitchStepsOf540By280Trays) {
  EXPECT_NEAR(to_mm(pitch(tray("cn72"), Side::kLong)), 45.00, kHalf2);
  EXPECT_NEAR(to_mm(pitch(tray("cn72"), Side::kShort)), 46.67, kHalf2);
  EXPECT_NEAR(to_mm(pitch(tray("jp128"), Side::kLong)), 36.875, 1e-9);
  // Acceptance B: 9.00 / 11.25 / 20.25 mm along 540 (9.33 / 11.67 / 21.00 along 280).
  const PitchStep a = pitch_step(tray("cn72"), tray("cn50"));
  const PitchStep b = pitch_step(tray("cn128"), tray("cn72"));
  const PitchStep c = pitch_step(tray("cn128"), tray("cn50"));
  EXPECT_NEAR(to_mm(a.step_long), 9.00, kHalf2);
  EXPECT_NEAR(to_mm(b.step_long), 11.25, kHalf2);
  EXPECT_NEAR(to_mm(c.step_long), 20.25, kHalf2);
  EXPECT_NEAR(to_mm(a.step_short), 9.33, kHalf2);
  EXPECT_NEAR(to_mm(b.step_short), 11.67, kHalf2);
  EXPECT_NEAR(to_mm(c.step_short), 21.00, kHalf2);
}

TEST(Tray, RidgeAngleOfEquationSeven) {
  EXPECT_NEAR(to_deg(ridge_angle(tray("seed001_72"))), 12.68, kHalf2);
  EXPECT_NEAR(to_deg(ridge_angle(tray("seed001_128"))), 13.28, kHalf2);
  for (const auto& t : catalogue()) EXPECT_TRUE(tray_problems(t).empty()) << t.name;
}

TEST(Tray, BottomLargerThanTopIsAProblem) {
  Tray t = tray("seed001_72");
  t.cell_bottom = from_mm(45);
  const auto p = tray_problems(t);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("larger than the top"), std::string::npos);
  t = tray("cn72");
  t.cells = 70;
  EXPECT_FALSE(tray_problems(t).empty());
}

TEST(Needle, EntryAngleRangeWithThePapersRidgeAngle) {
  // Acceptance B: β range with paper θ, ε = 3, h_z = h_k: 78.80–82.99° (72) and 78.10–82.74° (128).
  const EntryRange r72 = entry_angle_range(to_rad(11.2), 0.003, 0.040);
  const EntryRange r128 = entry_angle_range(to_rad(11.9), 0.003, 0.036);
  EXPECT_NEAR(to_deg(r72.beta_min), 78.80, kHalf2);
  EXPECT_NEAR(to_deg(r72.beta_max), 82.99, kHalf2);
  EXPECT_NEAR(to_deg(r128.beta_min), 78.10, kHalf2);
  EXPECT_NEAR(to_deg(r128.beta_max), 82.74, kHalf2);
  EXPECT_NEAR(to_mm(r72.l_AC), 40.30, kHalf2);
  EXPECT_NEAR(to_mm(r128.l_AC), 36.29, kHalf2);
  // Independent closed form: the needle through A and C tilts from the vertical by
  // atan(tan θ − ε/h_z), so β_max = 90° − that.
  for (auto [th, hz] : {std::pair{11.2, 0.040}, std::pair{11.9, 0.036}, std::pair{20.0, 0.05}}) {
    const EntryRange r = entry_angle_range(to_rad(th), 0.003, hz);
    EXPECT_NEAR(r.beta_max, to_rad(90.0) - std::atan(std::tan(to_rad(th)) - 0.003 / hz), 1e-12);
  }
  // With eq. (7)'s θ: 77.32–81.47° and 76.72–81.31°.
  const EntryRange c72 = entry_angle_range(ridge_angle(tray("seed001_72")), 0.003, 0.040);
  EXPECT_NEAR(to_deg(c72.beta_min), 77.32, kHalf2);
  EXPECT_NEAR(to_deg(c72.beta_max), 81.47, kHalf2);
}

TEST(Needle, SeedFingerFiguresOfAcceptanceB) {
  const Finger f;  // d1 = 28, α = 10°, β = 4° from vertical, d3 = 8, ε = 3
  const NeedleOptions paper{RidgeSource::kMeasured, NeedleLengthForm::kPrinted};
  const NeedleFit a = check_needle(f, tray("seed001_72"), paper);
  const NeedleFit b = check_needle(f, tray("seed001_128"), paper);
  // d3 windows over the whole β range: 7.94–18.64 (72) and 3.47–9.79 (128).
  EXPECT_NEAR(to_mm(a.d3_lo), 7.94, kHalf2);
  EXPECT_NEAR(to_mm(a.d3_hi), 18.64, kHalf2);
  EXPECT_NEAR(to_mm(b.d3_lo), 3.47, kHalf2);
  EXPECT_NEAR(to_mm(b.d3_hi), 9.79, kHalf2);
  // Eq. (9) as printed: l ≤ 39.39 / 35.45; geometric: 40.62 / 36.56.
  EXPECT_NEAR(to_mm(a.length_limit), 39.39, kHalf2);
  EXPECT_NEAR(to_mm(b.length_limit), 35.45, kHalf2);
  const NeedleOptions geo{RidgeSource::kMeasured, NeedleLengthForm::kGeometric};
  EXPECT_NEAR(to_mm(check_needle(f, tray("seed001_72"), geo).length_limit), 40.62, kHalf2);
  EXPECT_NEAR(to_mm(check_needle(f, tray("seed001_128"), geo).length_limit), 36.56, kHalf2);
  // Tip openings 21.00 / 21.70; the α the 128-cell tray would need: 23.54° (72: 8.58°).
  EXPECT_NEAR(to_mm(a.tip_opening), 21.00, kHalf2);
  EXPECT_NEAR(to_mm(b.tip_opening), 21.70, kHalf2);
  EXPECT_NEAR(to_deg(a.alpha_for_tip), 8.58, kHalf2);
  EXPECT_NEAR(to_deg(b.alpha_for_tip), 23.54, kHalf2);
  // 4° from the vertical meets the wall at 23.4 / 21.3 mm depth (row 17, one decimal).
  EXPECT_NEAR(to_mm(a.wall_contact_depth), 23.4, 0.05);
  EXPECT_NEAR(to_mm(b.wall_contact_depth), 21.3, 0.05);
}

TEST(Needle, SeedFingerFailsWhereThePaperSaysItMeetsAllRequirements) {
  const Finger f;
  const NeedleFit a = check_needle(f, tray("seed001_72"));
  const NeedleFit b = check_needle(f, tray("seed001_128"));
  // α = 10° is below θ on both trays (eq. 7).
  EXPECT_FALSE(a.checks.find("needle.included_angle")->pass);
  EXPECT_NEAR(a.checks.find("needle.included_angle")->margin, 10.0 - 12.68, kHalf2);
  EXPECT_FALSE(b.checks.find("needle.included_angle")->pass);
  // The 128-cell tray's bottom opening fails; the 72-cell one passes.
  EXPECT_FALSE(b.checks.find("needle.tip_opening")->pass);
  EXPECT_TRUE(a.checks.find("needle.tip_opening")->pass);
  EXPECT_TRUE(a.checks.find("needle.root_opening")->pass);
  EXPECT_NEAR(a.checks.find("needle.root_opening")->margin, 12.0, 1e-9);
  EXPECT_NEAR(b.checks.find("needle.root_opening")->margin, 2.0, 1e-9);
  // Read as the angle to the wall, 4° is admissible on both trays.
  Finger w = f;
  w.convention = EntryConvention::kWall;
  EXPECT_TRUE(check_needle(w, tray("seed001_72"), {RidgeSource::kMeasured}).checks.find("needle.entry_angle")->pass);
  EXPECT_FALSE(a.checks.find("needle.entry_angle")->pass);
}

TEST(Needle, NeedleLongerThanTheCellIsDeepFails) {
  Finger f;
  f.needle_length = from_mm(45);
  const NeedleFit a = check_needle(f, tray("seed001_72"));
  const Check* c = a.checks.find("needle.length");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->pass);
  EXPECT_NEAR(c->margin, 39.39 - 45.0, kHalf2);
  f.insertion_depth = from_mm(50);
  EXPECT_FALSE(check_needle(f, tray("seed001_72")).checks.find("needle.insertion_depth")->pass);
}

TEST(Needle, AuditListsThePapersFiguresAndFailures) {
  const Audit a = seed001_needle_audit();
  EXPECT_NEAR(a.find("needle.ridge_angle_72")->computed, 12.68, kHalf2);
  EXPECT_EQ(a.find("needle.ridge_angle_72")->verdict, Verdict::kDiffers);
  EXPECT_NEAR(a.find("needle.beta_max_72")->computed, 82.99, kHalf2);
  EXPECT_NEAR(a.find("needle.d3_lo_72")->computed, 7.94, kHalf2);
  EXPECT_GT(a.find("needle.failures")->computed, 0.0);
}

}  // namespace
}  // namespace tdk::tray

namespace tdk::tray {
namespace {

TEST(Needle, AuditUsesTheFingerItIsGiven) {
  // α = 15° clears both trays' ridge angles by eq. (7) (12.68° and 13.28°): the margin row agrees
  // and its reason gives the margins of this finger, not the paper's.
  Finger f;
  f.included_angle = units::to_rad(15.0);
  const Audit a = seed001_needle_audit(f);
  const AuditRow* m = a.find("needle.included_angle_margin");
  EXPECT_EQ(m->verdict, Verdict::kAgrees);
  EXPECT_NEAR(m->computed, 15.0 - 12.68, kHalf2);
  EXPECT_NE(m->reason.find("α = 15°"), std::string::npos) << m->reason;
  EXPECT_NE(seed001_needle_audit().find("needle.included_angle_margin")->verdict, Verdict::kAgrees);
}

}  // namespace
}  // namespace tdk::tray

// Seed 003 acceptance figures (../shared/notes/design-equations.md, part 2 and section 4) from the
// built-in study. Printed figures are compared to the stated decimals: a tolerance of half a unit
// in the last printed place (0.005 for two decimals) is the rounding of the print itself.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "common/paths.hpp"
#include "tdk/core/units.hpp"
#include "tdk/feeding/limits.hpp"
#include "tdk/feeding/study.hpp"

namespace tdk::feeding {
namespace {

FeedSpec builtin(const io::Overrides& o = {}) {
  io::Study st = io::Study::load(std::filesystem::path(TDK_SOURCE_DIR) / "examples/seed003_feed.toml", o);
  FeedSpec s = parse_feed_spec(st.root());
  st.finish();
  return s;
}

double computed(const LimitsResult& r, const std::string& id) {
  const AuditRow* row = r.audit.find(id);
  EXPECT_NE(row, nullptr) << id;
  return row ? row->computed : NAN;
}

constexpr double kPrint2 = 0.005;  // half a unit of the second decimal

TEST(FeedLimits, AcceptanceFiguresThatMatchThePaper) {
  const LimitsResult r = evaluate_limits(builtin());
  EXPECT_NEAR(computed(r, "lateral.blocks_per_row_max"), 8.50, kPrint2);
  EXPECT_NEAR(computed(r, "lateral.partition_spacing_min_mm"), 40.00, kPrint2);
  EXPECT_NEAR(computed(r, "lateral.partition_spacing_max_mm"), 56.57, kPrint2);
  EXPECT_NEAR(computed(r, "linkage.slot_lower_min_mm"), 5.36, kPrint2);
  EXPECT_NEAR(computed(r, "linkage.slot_upper_max_mm"), 34.64, kPrint2);
  EXPECT_NEAR(computed(r, "longitudinal.rod_height_min_mm"), 40.00, kPrint2);
  EXPECT_NEAR(computed(r, "longitudinal.rod_height_max_mm"), 56.57, kPrint2);
  EXPECT_NEAR(computed(r, "longitudinal.conveyor_blocks_max"), 12.25, kPrint2);
  for (const char* id :
       {"lateral.blocks_per_row_max", "lateral.partition_spacing_max_mm", "linkage.slot_lower_min_mm",
        "linkage.slot_upper_max_mm", "longitudinal.rod_height_max_mm", "longitudinal.conveyor_blocks_max"})
    EXPECT_EQ(r.audit.find(id)->verdict, Verdict::kAgrees) << id;
  // n' = 12 is the largest whole number of blocks: the check passes at 12 and fails at 13.
  EXPECT_TRUE(r.checks.find("longitudinal.conveyor_blocks")->pass);
  EXPECT_FALSE(
      evaluate_limits(builtin({{"device.conveyor_blocks", "13"}})).checks.find("longitudinal.conveyor_blocks")->pass);
}

TEST(FeedLimits, AcceptanceFiguresWhereThePaperIsFlagged) {
  const LimitsResult r = evaluate_limits(builtin());
  auto flagged = [&](const std::string& id, double paper, double value, double tol) {
    const AuditRow* row = r.audit.find(id);
    ASSERT_NE(row, nullptr) << id;
    EXPECT_NEAR(row->computed, value, tol) << id;
    ASSERT_TRUE(row->paper.has_value());
    EXPECT_DOUBLE_EQ(*row->paper, paper);
    EXPECT_EQ(row->verdict, Verdict::kDiffers) << id;
  };
  flagged("lateral.tilt_max_deg", 37.5, 37.02, kPrint2);
  flagged("lateral.d_max_printed_eq2_mm", 28.22, 44.65, kPrint2);
  flagged("lateral.d_max_40_m_per_s2_mm", 28.22, -30.86, kPrint2);
  flagged("lateral.d_max_40_mm_per_s2_mm", 28.22, 93.51, kPrint2);
  flagged("linkage.slot_upper_min_mm", 6.36, 14.64, kPrint2);
  flagged("timing.conveyor_speed_min_mm_per_s", 73.46, 69.34, kPrint2);
  flagged("timing.conveyor_speed_max_mm_per_s", 142.84, 106.28, kPrint2);
  flagged("timing.interval_min_s", 4.35, 7.31, kPrint2);
  flagged("timing.interval_max_s", 6.17, 9.75, kPrint2);
  // a1 to four decimals (the notes print 1.4992).
  EXPECT_NEAR(computed(r, "timing.belt_acceleration_m_per_s2"), 1.4992, 0.00005);
  // At the chosen v2 = 140 mm/s: feed per half-cycle 77.46 mm, n'T − t2 = 10.85 s.
  EXPECT_NEAR(computed(r, "timing.feed_at_design_speed_mm"), 77.46, kPrint2);
  const Check* feed = r.checks.find("timing.feed_per_half_cycle_mm");
  ASSERT_NE(feed, nullptr);
  EXPECT_FALSE(feed->pass);
  EXPECT_NEAR(feed->margin, 60.0 - 77.46, kPrint2);
  bool found = false;
  for (const auto& row : r.derived.rows())
    if (std::get<std::string>(row[0]) == "interval n'T − t2 at the design v2") {
      found = true;
      EXPECT_NEAR(std::get<double>(row[2]), 10.85, kPrint2);
    }
  EXPECT_TRUE(found);
  // The eq. (6) bound is −0.10 mm and does not bind.
  EXPECT_NEAR(computed(r, "longitudinal.rod_height_eq6_mm"), -0.10, kPrint2);
}

TEST(FeedLimits, IndependentClosedForms) {
  const FeedSpec s = builtin();
  const double g = 9.8, a30 = units::to_rad(30.0);
  // Yield-force limits of eq. (3) and (7) (notes: 188 and 97, "do not bind").
  EXPECT_NEAR(blocks_per_row_yield_max(0.085, 0.587, 92.24, a30, g), 188.0, 0.5);
  EXPECT_NEAR(conveyor_blocks_yield_max(0.085, 0.754, 92.24, a30, g), 97.0, 0.5);
  // eq. (1) tips at d = 0 above 6.90 m/s² (notes).
  EXPECT_NEAR(tip_acceleration_at_zero_height(0.085, 0.04, 0.587, a30, g), 6.90, kPrint2);
  EXPECT_NEAR(tip_height_max(0.085, 0.04, 0.587, tip_acceleration_at_zero_height(0.085, 0.04, 0.587, a30, g), a30, g),
              0.0, 1e-12);
  // The printed eq. (2) at a = 0.04 m/s² has a negative denominator: no bound.
  EXPECT_TRUE(std::isinf(tip_height_max_printed(8, 0.085, 0.04, 0.587, 0.04, a30, g)));
  // feed_time inverts feed_distance on both branches.
  for (double x : {0.001, 0.006, 0.04, 0.3})
    EXPECT_NEAR(feed_distance(feed_time(x, 1.4992, 0.14), 1.4992, 0.14), x, 1e-15);
  // The speed window's ends give a feed of exactly L and 1.5 L in T/2.
  const SpeedWindow w = speed_window(0.04, 1.4992, 1.2);
  EXPECT_NEAR(feed_distance(0.6, 1.4992, w.lo), 0.04, 1e-12);
  EXPECT_NEAR(feed_distance(0.6, 1.4992, w.hi), 0.06, 1e-12);
  (void)s;
}

TEST(FeedLimits, DesignPointOfThePaperFailsItsOwnTimingWindows) {
  const LimitsResult r = evaluate_limits(builtin());
  EXPECT_TRUE(r.checks.find("lateral.frame_bottom_height_mm")->pass);  // 10.7 ≤ 93.51 at 40 mm/s²
  EXPECT_TRUE(r.checks.find("lateral.tilt_deg")->pass);
  EXPECT_TRUE(r.checks.find("linkage.slot_upper_mm")->pass);
  EXPECT_FALSE(r.checks.find("timing.conveyor_speed_mm_per_s")->pass);
  EXPECT_FALSE(r.checks.find("timing.interval_s")->pass);
  EXPECT_FALSE(r.checks.all_pass());
  // Inside the recomputed windows everything passes.
  const LimitsResult ok =
      evaluate_limits(builtin({{"device.conveyor_speed_mm_per_s", "90"}, {"device.interval_s", "8.5"}}));
  EXPECT_TRUE(ok.checks.all_pass()) << ok.checks.to_text();
}

TEST(FeedLimits, PaperVariantsAreNamedOptions) {
  const LimitsResult r = evaluate_limits(builtin({{"paper.slot_cos45", "true"}}));
  EXPECT_NEAR(r.checks.find("linkage.slot_upper_mm")->lower, 6.36, kPrint2);
  const LimitsResult p =
      evaluate_limits(builtin({{"paper.eq2_as_printed", "true"}, {"device.lateral_acceleration_mm_per_s2", "40000"}}));
  EXPECT_NEAR(p.checks.find("lateral.frame_bottom_height_mm")->upper, 44.65, kPrint2);
}

TEST(FeedLimits, TiltSteeperThanTheBeltHoldsFailsTheLimit) {
  const LimitsResult r = evaluate_limits(builtin({{"device.tilt_deg", "40"}}));
  EXPECT_FALSE(r.checks.find("lateral.tilt_deg")->pass);
  EXPECT_NEAR(r.checks.find("lateral.tilt_deg")->margin, 37.02 - 40.0, kPrint2);
}

TEST(FeedStudy, NegativeFrictionIsAnInputError) {
  io::Study st = io::Study::parse("[block]\nfriction_belt = -0.2\n", "bad.toml");
  parse_feed_spec(st.root());
  try {
    st.finish();
    FAIL() << "no error";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].key, "block.friction_belt");
  }
}

TEST(FeedStudy, AccelerationUnitMustBeNamed) {
  io::Study st = io::Study::parse("[device]\nlateral_acceleration = 40\n", "bad.toml");
  parse_feed_spec(st.root());
  EXPECT_THROW(st.finish(), InputError);
  io::Study ok = io::Study::parse("[device]\nlateral_acceleration_m_per_s2 = 40\n", "ok.toml");
  const FeedSpec s = parse_feed_spec(ok.root());
  ok.finish();
  EXPECT_DOUBLE_EQ(s.device.lateral_acceleration, 40.0);
}

TEST(FeedStudy, AFlagOfOneUnitReplacesTheStudysKeyOfTheOther) {
  // The study gives lateral_acceleration_mm_per_s2; the command line sets the m/s² key.
  const io::Overrides o = {{"device.lateral_acceleration_m_per_s2", "40"}};
  io::Study st = io::Study::parse("[device]\nlateral_acceleration_mm_per_s2 = 40\n", "s.toml", o);
  FeedParseOptions opt;
  opt.overridden = {"device.lateral_acceleration_m_per_s2"};
  const FeedSpec s = parse_feed_spec(st.root(), opt);
  EXPECT_NO_THROW(st.finish());
  EXPECT_DOUBLE_EQ(s.device.lateral_acceleration, 40.0);
  // Both in the file, neither overridden: still an input error.
  io::Study both = io::Study::parse(
      "[device]\nlateral_acceleration_mm_per_s2 = 40\nlateral_acceleration_m_per_s2 = 40\n", "both.toml");
  parse_feed_spec(both.root());
  EXPECT_THROW(both.finish(), InputError);
}

TEST(FeedStudy, AnUnknownPushLawIsAnInputErrorForEveryVerb) {
  io::Study st = io::Study::parse("[device]\npush_law = \"teleport\"\n", "law.toml");
  parse_feed_spec(st.root());  // the limits' parse, not only the simulation's
  try {
    st.finish();
    FAIL() << "no error";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].key, "device.push_law");
    EXPECT_NE(e.problems()[0].message.find("harmonic"), std::string::npos) << e.problems()[0].message;
  }
}

TEST(FeedStudy, ValidateForSimulationNamesKeyValueAndBound) {
  FeedSpec s;
  s.device.tilt = units::to_rad(40.0);  // above arctan 0.754 = 37.02°
  s.device.blocks_per_row = 9;          // 9 × 42.5 mm > 340 mm
  const auto p = validate_for_simulation(s);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].key, "device.tilt_deg");
  EXPECT_NE(p[0].message.find("40"), std::string::npos) << p[0].message;
  EXPECT_NE(p[0].hint.find("37.02"), std::string::npos) << p[0].hint;
  EXPECT_EQ(p[1].key, "device.blocks_per_row");
  EXPECT_NE(p[1].message.find("340"), std::string::npos) << p[1].message;
  EXPECT_TRUE(validate_for_simulation(FeedSpec{}).empty());
}

TEST(FeedAudit, TheSlotReasonIsBuiltFromTheDesignValue) {
  auto reason = [](const LimitsResult& r) { return r.audit.find("linkage.slot_upper_min_mm")->reason; };
  const std::string paper = reason(evaluate_limits(builtin()));
  EXPECT_NE(paper.find("25 mm passes both"), std::string::npos) << paper;
  // 10 mm: inside the paper's 6.36 ... 34.64, below the computed 14.64.
  const std::string ten = reason(evaluate_limits(builtin({{"device.slot_upper_mm", "10"}})));
  EXPECT_EQ(ten.find("passes both"), std::string::npos) << ten;
  EXPECT_NE(ten.find("10 mm passes the paper's bound but not the computed one"), std::string::npos) << ten;
}

// The push on one block (eq. 1 per block, supports as supports), against hand-written forces.
TEST(FeedPush, TheBlockTipsWhereThePushMomentExceedsTheWeightsNormalMoment) {
  const double m = 0.085, L = 0.040, mu = 0.587, a = 0.04, g = 9.8, alpha = units::to_rad(30.0);
  const PushBalance f = push_balance(m, mu, a, alpha, g);
  // At 30° the row holds itself on the slope (tan 30° < μ1): the side plate carries nothing.
  EXPECT_DOUBLE_EQ(f.support, m * g * std::cos(alpha));
  EXPECT_DOUBLE_EQ(f.resistance, m * a + mu * m * g * std::cos(alpha));
  // Slide-or-tip: tips when R·(L + d)/2 > N·L/2, i.e. d > L·(N/R − 1) = 27.60 mm.
  const double d_tip = push_tip_height(m, L, mu, a, alpha, g);
  EXPECT_NEAR(d_tip, L * (1.0 / (mu + a / (g * std::cos(alpha))) - 1.0), 1e-15);
  EXPECT_NEAR(units::to_mm(d_tip), 27.60, kPrint2);
  EXPECT_FALSE(push_tips(f, L, push_height(L, d_tip - 1e-6, 0.050)));
  EXPECT_TRUE(push_tips(f, L, push_height(L, d_tip + 1e-6, 0.050)));
  // The band the partition covers: (d + L)/2; d + H/2 for a partition shorter than L − d; none above L.
  EXPECT_DOUBLE_EQ(push_height(L, 0.010, 0.050), 0.025);
  EXPECT_DOUBLE_EQ(push_height(L, 0.010, 0.020), 0.020);
  EXPECT_TRUE(std::isnan(push_height(L, L, 0.050)));
  // At 40°, tan α > μ1: the side plate holds G(sin α − μ1 cos α) and its friction adds to R.
  const double steep = units::to_rad(40.0);
  const PushBalance s = push_balance(m, mu, 0.0, steep, g);
  EXPECT_NEAR(s.resistance, mu * m * g * std::cos(steep) + mu * m * g * (std::sin(steep) - mu * std::cos(steep)),
              1e-15);
}

}  // namespace
}  // namespace tdk::feeding

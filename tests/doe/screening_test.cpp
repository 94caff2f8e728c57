// Plackett-Burman designs against their defining properties and the published first rows, the
// screening effect tests against an independent least-squares fit, and the path of steepest ascent
// against Montgomery's worked example.
#include <gtest/gtest.h>

#include <cmath>

#include "tdk/doe/regression.hpp"
#include "tdk/doe/screening.hpp"

namespace tdk::doe {
namespace {

TEST(PlackettBurman, EveryColumnIsBalancedAndEveryPairOrthogonal) {
  for (int n : plackett_burman_sizes()) {
    const Design d = plackett_burman(n);
    ASSERT_EQ(d.rows(), n);
    ASSERT_EQ(d.cols(), n - 1);
    // X'X = N I exactly (entries ±1): balance on the diagonal's complement, orthogonality off it.
    const Eigen::MatrixXd xtx = d.coded.transpose() * d.coded;
    EXPECT_TRUE(xtx.isApprox(n * Eigen::MatrixXd::Identity(n - 1, n - 1), 0.0)) << d.name;
    EXPECT_EQ(d.coded.colwise().sum().cwiseAbs().maxCoeff(), 0.0) << d.name;
    EXPECT_EQ(d.coded.row(n - 1).maxCoeff(), -1.0) << d.name << ": last row all minus";
  }
}

TEST(PlackettBurman, TwelveRunsStartFromThePublishedRowAndShiftCyclically) {
  const Design d = plackett_burman(12);
  const char* first = "++-+++---+-";
  for (int c = 0; c < 11; ++c) EXPECT_EQ(d.coded(0, c), first[c] == '+' ? 1.0 : -1.0) << c;
  for (int r = 1; r < 11; ++r)
    for (int c = 0; c < 11; ++c) EXPECT_EQ(d.coded(r, c), d.coded(r - 1, (c + 10) % 11)) << r << "," << c;
}

TEST(PlackettBurman, OtherSizesAreRefused) {
  EXPECT_THROW(plackett_burman(10), std::invalid_argument);
  EXPECT_THROW(plackett_burman(4), std::invalid_argument);
}

TEST(ScreeningEffects, EffectsAreTwiceTheLeastSquaresCoefficients) {
  // y = 50 + 3 A − 2 C + 0.5 F + a deterministic disturbance, on a 12-run design: 6 real factors and
  // 5 dummies. The main effects must equal twice the OLS coefficients of the main-effects model
  // (an independent computation), to round-off.
  const Design d = plackett_burman(12);
  Eigen::VectorXd y(12);
  for (int r = 0; r < 12; ++r)
    y(r) = 50 + 3 * d.coded(r, 0) - 2 * d.coded(r, 2) + 0.5 * d.coded(r, 5) + 0.3 * std::sin(1.7 * r + 0.4);
  const std::vector<std::string> names = {"A", "B", "C", "D", "E", "F"};
  const ScreeningAnalysis a = screening_effects(d.coded, y, names);
  Eigen::MatrixXd x(12, 12);
  x.col(0).setOnes();
  x.rightCols(11) = d.coded;
  const LinearFit fit = ols(x, y);
  ASSERT_EQ(a.effects.size(), 11u);
  for (int c = 0; c < 11; ++c)
    EXPECT_NEAR(a.effects[static_cast<std::size_t>(c)].effect, 2 * fit.beta(c + 1), 1e-12) << c;
  EXPECT_EQ(a.error_method, "dummy");
  EXPECT_EQ(a.df, 5.0);
  // The dummy error estimate: root mean square of the five dummy effects.
  double ss = 0;
  for (int c = 6; c < 11; ++c) ss += std::pow(2 * fit.beta(c + 1), 2);
  EXPECT_NEAR(a.std_error, std::sqrt(ss / 5), 1e-12);
  // A (effect 6) and C (effect −4) stand far above a 0.3-amplitude disturbance; B does not.
  EXPECT_LT(a.effects[0].p, 0.001);
  EXPECT_LT(a.effects[2].p, 0.001);
  EXPECT_GT(a.effects[1].p, 0.05);
  EXPECT_EQ(a.effects[0].rank, 1);
  EXPECT_EQ(a.effects[2].rank, 2);
  EXPECT_TRUE(a.effects[6].dummy);
}

TEST(ScreeningEffects, WithoutDummiesLenthsPseudoStandardErrorIsUsed) {
  // Seven factors on eight runs: no dummy column. Effects chosen by hand: |e| = {8, 0.2, 0.4, 0.1,
  // 0.3, 0.5, 6}; s0 = 1.5 · median = 1.5 · 0.4 = 0.6; trimmed at 2.5 s0 = 1.5 leaves
  // {0.2, 0.4, 0.1, 0.3, 0.5}, median 0.3, PSE = 0.45, df = 7/3.
  const Design d = plackett_burman(8);
  const double e[7] = {8, 0.2, -0.4, 0.1, 0.3, -0.5, 6};
  Eigen::VectorXd y = Eigen::VectorXd::Constant(8, 20.0);
  for (int c = 0; c < 7; ++c) y += 0.5 * e[c] * d.coded.col(c);
  const ScreeningAnalysis a = screening_effects(d.coded, y, {"A", "B", "C", "D", "E", "F", "G"});
  EXPECT_EQ(a.error_method, "lenth");
  EXPECT_NEAR(a.std_error, 0.45, 1e-12);
  EXPECT_NEAR(a.df, 7.0 / 3.0, 1e-15);
  for (int c = 0; c < 7; ++c) EXPECT_NEAR(a.effects[static_cast<std::size_t>(c)].effect, e[c], 1e-12);
}

TEST(SteepestAscent, FollowsMontgomerysExample) {
  // Montgomery, Design and Analysis of Experiments, Example 11.1: ŷ = 40.44 + 0.775 x1 + 0.325 x2,
  // x1 = (time − 35 min) / 5 min, x2 = (temperature − 155 °F) / 5 °F. A 5-minute step in time is
  // Δx1 = 1, so Δx2 = 0.325 / 0.775 and Δtemperature = 5 · 0.325 / 0.775 = 2.0968 °F (the book
  // rounds to 2 °F); step 5 lies at 60 min.
  Eigen::Vector2d b(0.775, 0.325), centre(35, 155), half(5, 5);
  const SteepestPath p = steepest_path(40.44, b, centre, half, 5.0, 10, true);
  EXPECT_EQ(p.key_factor, 0);
  EXPECT_DOUBLE_EQ(p.coded_step(0), 1.0);
  EXPECT_NEAR(p.coded_step(1), 0.325 / 0.775, 1e-15);
  EXPECT_NEAR(p.actual_step(1), 5 * 0.325 / 0.775, 1e-12);
  ASSERT_EQ(p.steps.size(), 11u);
  EXPECT_NEAR(p.steps[5].actual(0), 60.0, 1e-12);
  EXPECT_NEAR(p.steps[5].actual(1), 155 + 5 * 5 * 0.325 / 0.775, 1e-12);
  EXPECT_NEAR(p.steps[1].predicted, 40.44 + 0.775 + 0.325 * 0.325 / 0.775, 1e-12);
  // Descent walks the other way; the key factor's step sign in the input is ignored.
  const SteepestPath q = steepest_path(40.44, b, centre, half, -5.0, 2, false);
  EXPECT_NEAR(q.steps[1].actual(0), 30.0, 1e-12);
  EXPECT_LT(q.steps[2].predicted, q.steps[1].predicted);
}

TEST(SteepestAscent, RefusesAFlatModel) {
  EXPECT_THROW(steepest_path(1, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones(), 1, 3, true),
               std::invalid_argument);
}

}  // namespace
}  // namespace tdk::doe

// Desirability: the Derringer–Suich transformations in closed form, seed 003's optimum of eq. (10)
// with Y1's upper limit at 100 % and with the default bounds, determinism, and the prediction
// interval for the mean of n confirmation runs.
#include <gtest/gtest.h>

#include <cmath>

#include "doe_helpers.hpp"
#include "tdk/doe/desirability.hpp"

namespace tdk::doe {
namespace {

TEST(Desirability, DerringerSuichTransformations) {
  ResponseGoal mx{"y", Goal::kMaximize, 10, 20, 0, 1, 1, 3};
  EXPECT_EQ(desirability(mx, 9), 0.0);
  EXPECT_DOUBLE_EQ(desirability(mx, 15), 0.5);
  EXPECT_EQ(desirability(mx, 25), 1.0);
  mx.weight = 2;
  EXPECT_DOUBLE_EQ(desirability(mx, 15), 0.25);
  ResponseGoal mn{"y", Goal::kMinimize, 10, 20, 0, 1, 1, 3};
  EXPECT_DOUBLE_EQ(desirability(mn, 12.5), 0.75);
  EXPECT_EQ(desirability(mn, 5), 1.0);
  ResponseGoal tg{"y", Goal::kTarget, 10, 20, 12, 1, 2, 3};
  EXPECT_DOUBLE_EQ(desirability(tg, 11), 0.5);
  EXPECT_DOUBLE_EQ(desirability(tg, 16), 0.25);  // ((20 − 16)/(20 − 12))²
  EXPECT_EQ(desirability(tg, 21), 0.0);
  ResponseGoal ir{"y", Goal::kInRange, 10, 20, 0, 1, 1, 3};
  EXPECT_EQ(desirability(ir, 15), 1.0);
  EXPECT_EQ(desirability(ir, 20.5), 0.0);
}

class Seed003Optimum : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto c = io::read_csv(test::examples() / "data" / "seed003_bbd.csv");
    const Eigen::MatrixXd x = test::columns(c, {"X1", "X2", "X3"});
    y1 = test::columns(c, {"Y1_percent"}).col(0);
    y2 = test::columns(c, {"Y2_percent"}).col(0);
    const RegressionSpec s{{"X1", "X2", "X3"}, ModelOrder::kQuadratic, SsType::kPartial, 0.05, {15, 50, 110},
                           {10, 5, 30}};
    r1 = analyze_regression(x, y1, s, "Y1");
    r2 = analyze_regression(x, y2, s, "Y2");
  }
  Eigen::VectorXd y1, y2;
  RegressionResult r1, r2;
};

// Eq. (10) with Y1's upper limit at 100 %: 10.66 mm, 49.97 mm, 140.00 mm/s, Y1 94.83 %, Y2 93.41 %
// (statistics.md; the paper prints 10.67 mm). Tolerances: half a unit of the quoted digit.
TEST_F(Seed003Optimum, UpperLimit100GivesThePapersPoint) {
  const std::vector<ResponseGoal> g = {{"Y1", Goal::kMaximize, y1.minCoeff(), 100.0, 0, 1, 1, 3},
                                       {"Y2", Goal::kMaximize, y2.minCoeff(), y2.maxCoeff(), 0, 1, 1, 3}};
  const auto o = optimize_desirability({&r1, &r2}, g);
  EXPECT_NEAR(15 + 10 * o.x_coded[0], 10.66, 0.005);
  EXPECT_NEAR(50 + 5 * o.x_coded[1], 49.97, 0.005);
  EXPECT_NEAR(110 + 30 * o.x_coded[2], 140.00, 0.005);
  EXPECT_NEAR(o.y[0], 94.83, 0.005);
  EXPECT_NEAR(o.y[1], 93.41, 0.005);
  // The overall D is the geometric mean of the two d (equal importance).
  EXPECT_NEAR(o.desirability, std::sqrt(o.d[0] * o.d[1]), 1e-12);
  // No grid point beats the polished optimum (fine 21³ check of the search).
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j)
      for (int k = 0; k <= 20; ++k) {
        const double x[3] = {-1 + 0.1 * i, -1 + 0.1 * j, -1 + 0.1 * k};
        const double d = std::sqrt(desirability(g[0], predict(r1, x)) * desirability(g[1], predict(r2, x)));
        EXPECT_LE(d, o.desirability + 1e-12);
      }
}

// Default bounds (observed min/max): Y1 saturates (d1 = 1) and the optimum moves to a lower
// speed than the paper's 140 mm/s.
TEST_F(Seed003Optimum, DefaultBoundsGiveADifferentOptimum) {
  const std::vector<ResponseGoal> g = {{"Y1", Goal::kMaximize, y1.minCoeff(), y1.maxCoeff(), 0, 1, 1, 3},
                                       {"Y2", Goal::kMaximize, y2.minCoeff(), y2.maxCoeff(), 0, 1, 1, 3}};
  const auto o = optimize_desirability({&r1, &r2}, g);
  EXPECT_NEAR(o.d[0], 1.0, 1e-9);
  EXPECT_LT(110 + 30 * o.x_coded[2], 139.0);
  EXPECT_GT(o.desirability, 0.9);
}

// Deterministic: the same input gives bit-identical optima.
TEST_F(Seed003Optimum, OptimiserIsDeterministic) {
  const std::vector<ResponseGoal> g = {{"Y1", Goal::kMaximize, y1.minCoeff(), 100.0, 0, 1, 1, 3},
                                       {"Y2", Goal::kMaximize, y2.minCoeff(), y2.maxCoeff(), 0, 1, 1, 3}};
  const auto a = optimize_desirability({&r1, &r2}, g), b = optimize_desirability({&r1, &r2}, g);
  EXPECT_EQ(a.x_coded, b.x_coded);
  EXPECT_EQ(a.desirability, b.desirability);
}

// PI for the mean of n runs: se² = MSE·(1/n + x0'(X'X)⁻¹x0), computed here from the normal
// equations of the (well-conditioned) BBD model matrix.
TEST_F(Seed003Optimum, ConfirmationIntervalMatchesFormula) {
  const double x[3] = {-0.3336, -0.0057, 1.0};
  const auto iv = prediction_interval(r2, x, 3);
  Eigen::VectorXd x0(10);
  for (int j = 0; j < 10; ++j) x0(j) = r2.terms[static_cast<std::size_t>(j)].eval(x);
  const auto c = io::read_csv(test::examples() / "data" / "seed003_bbd.csv");
  const Eigen::MatrixXd m = model_matrix(test::columns(c, {"X1", "X2", "X3"}), r2.terms);
  const Eigen::MatrixXd inv = (m.transpose() * m).inverse();
  const double se = std::sqrt(r2.lf.mse * (1.0 / 3 + x0.dot(inv * x0)));
  EXPECT_NEAR(iv.se, se, 1e-12);
  EXPECT_NEAR(iv.high - iv.fit, t_quantile(0.975, 7) * se, 1e-12);
  EXPECT_NEAR(iv.fit, predict(r2, x), 1e-12);
}

}  // namespace
}  // namespace tdk::doe

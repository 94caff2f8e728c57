// Regression against certified data (NIST StRD Norris and Longley), closed forms, and seed 003's
// eq. (9) and Table 4.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <sstream>

#include "doe_helpers.hpp"
#include "tdk/core/error.hpp"
#include "tdk/doe/regression.hpp"

namespace tdk::doe {
namespace {

using test::certified;
using test::columns;
using test::lre;
using test::printed_tol;

// NIST StRD Norris (lower difficulty): every certified value to at least 12 significant digits.
// The certified values carry 15; double-precision QR on this well-conditioned line leaves ~1e-13.
TEST(NistStrd, NorrisMatchesCertifiedValues) {
  const auto c = io::read_csv(test::testdata() / "norris.csv");
  const Eigen::MatrixXd xy = columns(c, {"y", "x"});
  Eigen::MatrixXd x(xy.rows(), 2);
  x.col(0).setOnes();
  x.col(1) = xy.col(1);
  const LinearFit f = ols(x, xy.col(0));
  const auto cert = certified("norris_certified.csv");
  EXPECT_GE(lre(f.beta(0), cert.at("B0")), 12);
  EXPECT_GE(lre(f.beta(1), cert.at("B1")), 12);
  EXPECT_GE(lre(f.se(0), cert.at("sd_B0")), 12);
  EXPECT_GE(lre(f.se(1), cert.at("sd_B1")), 12);
  EXPECT_GE(lre(std::sqrt(f.mse), cert.at("residual_sd")), 12);
  EXPECT_GE(lre(f.r2, cert.at("r2")), 12);
  EXPECT_GE(lre(f.sse, cert.at("ss_residual")), 12);
  EXPECT_GE(lre(f.sst - f.sse, cert.at("ss_regression")), 12);
  EXPECT_GE(lre(((f.sst - f.sse) / 1.0) / f.mse, cert.at("f")), 11);
}

// NIST StRD Longley (higher difficulty, cond(X) ~ 5e9): at least 10 correct digits for every
// estimate and standard error, 11 for the residual SD and R². Normal equations give about 7 here;
// equilibrated pivoted QR with one refinement step reaches 10–13 (the LRE of each is printed).
TEST(NistStrd, LongleyMatchesCertifiedValues) {
  const auto c = io::read_csv(test::testdata() / "longley.csv");
  const Eigen::MatrixXd d = columns(c, {"y", "x1", "x2", "x3", "x4", "x5", "x6"});
  Eigen::MatrixXd x(d.rows(), 7);
  x.col(0).setOnes();
  x.rightCols(6) = d.rightCols(6);
  const LinearFit f = ols(x, d.col(0));
  const auto cert = certified("longley_certified.csv");
  std::ostringstream digits;
  for (int j = 0; j < 7; ++j) {
    const double lb = lre(f.beta(j), cert.at("B" + std::to_string(j)));
    const double ls = lre(f.se(j), cert.at("sd_B" + std::to_string(j)));
    digits << "B" << j << " " << lb << " sd " << ls << "; ";
    EXPECT_GE(lb, 10) << "B" << j;
    EXPECT_GE(ls, 10) << "sd_B" << j;
  }
  EXPECT_GE(lre(std::sqrt(f.mse), cert.at("residual_sd")), 11);
  EXPECT_GE(lre(f.r2, cert.at("r2")), 11);
  EXPECT_GE(lre(f.sse, cert.at("ss_residual")), 11);
  RecordProperty("longley_lre", digits.str());
}

// Closed form: in an orthogonal 2^2 design with centre points, b_j = Σ x_ij y_i / Σ x_ij²,
// SE(b_j) = sqrt(MSE / Σ x_ij²), and partial = sequential SS for orthogonal columns.
TEST(Regression, OrthogonalFactorialMatchesClosedForm) {
  Eigen::MatrixXd x(7, 2);
  x << -1, -1, 1, -1, -1, 1, 1, 1, 0, 0, 0, 0, 0, 0;
  Eigen::VectorXd y(7);
  y << 10.2, 14.1, 11.9, 17.8, 13.4, 13.0, 13.7;
  RegressionSpec s{{"A", "B"}, ModelOrder::kTwoFi, SsType::kPartial, 0.05, {}, {}};
  const auto r = analyze_regression(x, y, s, "y");
  const double ba = (-10.2 + 14.1 - 11.9 + 17.8) / 4, bb = (-10.2 - 14.1 + 11.9 + 17.8) / 4;
  const double bab = (10.2 - 14.1 - 11.9 + 17.8) / 4, b0 = y.mean();
  EXPECT_NEAR(r.coefficients[0].estimate, b0, 1e-13);
  EXPECT_NEAR(r.coefficients[1].estimate, ba, 1e-13);
  EXPECT_NEAR(r.coefficients[2].estimate, bb, 1e-13);
  EXPECT_NEAR(r.coefficients[3].estimate, bab, 1e-13);
  const double sse = (y - r.lf.fitted).squaredNorm();
  EXPECT_NEAR(r.coefficients[1].std_error, std::sqrt(sse / 3 / 4), 1e-13);
  EXPECT_NEAR(r.coefficients[1].vif, 1.0, 1e-13);  // orthogonal columns
  // Term SS 4·b² for a ±1 column over 4 runs; t² = F.
  EXPECT_NEAR(r.anova[1].ss, 4 * ba * ba, 1e-12);
  EXPECT_NEAR(r.coefficients[1].t * r.coefficients[1].t, r.anova[1].f, 1e-9);
  EXPECT_NEAR(r.coefficients[1].p, r.anova[1].p, 1e-12);
  // Pure error from the three centre runs: 2 df; lack of fit (curvature) 1 df.
  EXPECT_EQ(r.df_pure_error, 2);
  const double cm = (13.4 + 13.0 + 13.7) / 3;
  const double ss_pe = std::pow(13.4 - cm, 2) + std::pow(13.0 - cm, 2) + std::pow(13.7 - cm, 2);
  ASSERT_EQ(r.anova[r.anova.size() - 2].source, "Pure Error");
  EXPECT_NEAR(r.anova[r.anova.size() - 2].ss, ss_pe, 1e-12);
  RegressionSpec q = s;
  q.ss = SsType::kSequential;
  const auto rq = analyze_regression(x, y, q, "y");
  for (std::size_t i = 1; i <= 3; ++i) EXPECT_NEAR(rq.anova[i].ss, r.anova[i].ss, 1e-12);
}

// Boost.Math's exact distributions against closed forms: t with 1 df is Cauchy (P(|T| > 1) = 1/2);
// with 2 df the quantile is (2p − 1)/sqrt(2p(1 − p)); F(1, n) = t²; F(2, 2) has P(F > f) = 1/(1 + f).
TEST(Regression, DistributionsAreExact) {
  EXPECT_NEAR(t_two_sided_p(1.0, 1), 0.5, 1e-15);
  EXPECT_NEAR(t_quantile(0.975, 2), 0.95 / std::sqrt(2 * 0.975 * 0.025), 1e-13);
  EXPECT_NEAR(f_upper_p(2.5 * 2.5, 1, 7), t_two_sided_p(2.5, 7), 1e-14);
  EXPECT_NEAR(f_upper_p(3.0, 2, 2), 0.25, 1e-15);
}

// PRESS equals the sum of squared leave-one-out prediction errors, computed by refitting.
TEST(Regression, PressEqualsLeaveOneOutRefits) {
  const auto c = io::read_csv(test::examples() / "data" / "seed003_bbd.csv");
  const Eigen::MatrixXd x = columns(c, {"X1", "X2", "X3"});
  const Eigen::VectorXd y = columns(c, {"Y2_percent"}).col(0);
  RegressionSpec s{{"X1", "X2", "X3"}, ModelOrder::kQuadratic, SsType::kPartial, 0.05, {}, {}};
  const auto r = analyze_regression(x, y, s, "Y2");
  double press = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    Eigen::MatrixXd xi(x.rows() - 1, 3);
    Eigen::VectorXd yi(x.rows() - 1);
    for (Eigen::Index r2 = 0, k = 0; r2 < x.rows(); ++r2)
      if (r2 != i) xi.row(k) = x.row(r2), yi(k++) = y(r2);
    const auto m = model_matrix(xi, r.terms);
    const auto f = ols(m, yi);
    const Eigen::MatrixXd xrow = x.row(i);
    const double pred = (model_matrix(xrow, r.terms) * f.beta)(0);
    press += (y(i) - pred) * (y(i) - pred);
  }
  EXPECT_NEAR(r.fit.press, press, 1e-9 * press);  // same quantity two ways; rounding only
}

// A design that cannot estimate the model is an error naming the aliased term.
TEST(Regression, SingularDesignIsReported) {
  Eigen::MatrixXd x(6, 2);
  x << -1, -1, 1, 1, -1, -1, 1, 1, 0, 0, 0, 0;  // B = A in every run
  Eigen::VectorXd y(6);
  y << 1, 2, 3, 4, 5, 6;
  RegressionSpec s{{"A", "B"}, ModelOrder::kLinear, SsType::kPartial, 0.05, {}, {}};
  try {
    analyze_regression(x, y, s, "y");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("singular design matrix"), std::string::npos);
  }
  RegressionSpec q{{"A", "B"}, ModelOrder::kQuadratic, SsType::kPartial, 0.05, {}, {}};
  EXPECT_THROW(analyze_regression(x.topRows(5), y.head(5), q, "y"), ModelError);  // 5 runs, 6 terms
}

// Seed 003, Table 3 -> eq. (9) and every entry of Table 4 at the printed precision.
class Seed003 : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto c = io::read_csv(test::examples() / "data" / "seed003_bbd.csv");
    x = columns(c, {"X1", "X2", "X3"});
    y1 = columns(c, {"Y1_percent"}).col(0);
    y2 = columns(c, {"Y2_percent"}).col(0);
    spec =
        RegressionSpec{{"X1", "X2", "X3"}, ModelOrder::kQuadratic, SsType::kPartial, 0.05, {15, 50, 110}, {10, 5, 30}};
  }
  Eigen::MatrixXd x;
  Eigen::VectorXd y1, y2;
  RegressionSpec spec;
};

TEST_F(Seed003, QuadraticModelReproducesEquation9) {
  // Printed coefficients in model order (intercept, X1..X3, X1X2, X1X3, X2X3, X1²..X3²).
  const std::vector<std::string> e1 = {"93.14", "-0.29", "-0.085", "1.38",  "-0.39",
                                       "-0.2",  "0.17",  "-1.04",  "-1.07", "0.3"};
  const std::vector<std::string> e2 = {"94.07", "-1.07",  "-0.43", "-0.14", "-0.39",
                                       "-0.98", "-0.085", "-1.77", "-2.05", "-1.08"};
  const auto r1 = analyze_regression(x, y1, spec, "Y1");
  const auto r2 = analyze_regression(x, y2, spec, "Y2");
  for (std::size_t j = 0; j < e1.size(); ++j) {
    EXPECT_NEAR(r1.coefficients[j].estimate, std::stod(e1[j]), printed_tol(e1[j])) << r1.coefficients[j].term;
    EXPECT_NEAR(r2.coefficients[j].estimate, std::stod(e2[j]), printed_tol(e2[j])) << r2.coefficients[j].term;
  }
  EXPECT_EQ(r1.coefficients[4].term, "X1*X2");
  EXPECT_EQ(r1.coefficients[7].term, "X1^2");
}

TEST_F(Seed003, AnovaReproducesTable4) {
  // source, SS, df, MS, F, p as printed ("" where the paper prints nothing, "<" for "< 0.0001").
  struct Row {
    const char *src, *ss, *df, *ms, *f, *p;
  };
  const std::vector<Row> t1 = {{"Model", "26.8", "9", "2.98", "5.69", "0.016"},
                               {"X1", "0.68", "1", "0.68", "1.31", "0.2904"},
                               {"X2", "0.06", "1", "0.06", "0.11", "0.7494"},
                               {"X3", "15.18", "1", "15.18", "29", "0.001"},
                               {"X1*X2", "0.61", "1", "0.61", "1.16", "0.3167"},
                               {"X1*X3", "0.15", "1", "0.15", "0.29", "0.6065"},
                               {"X2*X3", "0.12", "1", "0.12", "0.22", "0.6527"},
                               {"X1^2", "4.56", "1", "4.56", "8.71", "0.0214"},
                               {"X2^2", "4.78", "1", "4.78", "9.13", "0.0193"},
                               {"X3^2", "0.38", "1", "0.38", "0.72", "0.4237"},
                               {"Lack of Fit", "0.74", "3", "0.25", "0.34", "0.7993"},
                               {"Pure Error", "2.92", "4", "0.73", "", ""},
                               {"Cor Total", "30.46", "16", "", "", ""}};
  const std::vector<Row> t2 = {{"Model", "54.94", "9", "6.10", "50.59", "<"},
                               {"X1", "9.20", "1", "9.20", "76.25", "<"},
                               {"X2", "1.50", "1", "1.50", "12.40", "0.0097"},
                               {"X3", "0.16", "1", "0.16", "1.30", "0.2918"},
                               {"X1*X2", "0.61", "1", "0.61", "5.04", "0.0596"},
                               {"X1*X3", "3.80", "1", "3.80", "31.51", "0.0008"},
                               {"X2*X3", "0.029", "1", "0.029", "0.24", "0.6395"},
                               {"X1^2", "13.21", "1", "13.21", "109.43", "<"},
                               {"X2^2", "17.71", "1", "17.71", "146.76", "<"},
                               {"X3^2", "4.87", "1", "4.87", "40.39", "0.0004"},
                               {"Lack of Fit", "0.11", "3", "0.038", "0.21", "0.8851"},
                               {"Pure Error", "0.73", "4", "0.18", "", ""},
                               {"Cor Total", "55.79", "16", "", "", ""}};
  for (const auto& [rows, y] : {std::pair{t1, y1}, std::pair{t2, y2}}) {
    const auto r = analyze_regression(x, y, spec, "y");
    for (const auto& row : rows) {
      const AnovaRow* a = nullptr;
      for (const auto& q : r.anova)
        if (q.source == row.src) a = &q;
      ASSERT_NE(a, nullptr) << row.src;
      EXPECT_NEAR(a->ss, std::stod(row.ss), printed_tol(row.ss)) << row.src;
      EXPECT_EQ(a->df, std::stoi(row.df)) << row.src;
      if (*row.ms) {
        EXPECT_NEAR(a->ms, std::stod(row.ms), printed_tol(row.ms)) << row.src;
      }
      if (*row.f) {
        EXPECT_NEAR(a->f, std::stod(row.f), printed_tol(row.f)) << row.src;
      }
      if (*row.p == '<') {
        EXPECT_LT(a->p, 1e-4) << row.src;
      } else if (*row.p) {
        EXPECT_NEAR(a->p, std::stod(row.p), printed_tol(row.p)) << row.src;
      }
    }
    // Residual = Lack of Fit + Pure Error: 7 = 3 + 4 df.
    EXPECT_EQ(r.anova[10].source, "Residual");
    EXPECT_EQ(r.anova[10].df, 7);
  }
}

// statistics.md: only the squared terms differ between partial and sequential SS in a BBD
// (X1² for Y1: 4.558 partial, 4.968 sequential); both sum-consistent with the model SS.
TEST_F(Seed003, PartialAndSequentialDifferOnlyInSquares) {
  const auto p = analyze_regression(x, y1, spec, "Y1");
  RegressionSpec s = spec;
  s.ss = SsType::kSequential;
  const auto q = analyze_regression(x, y1, s, "Y1");
  EXPECT_NEAR(p.anova[7].ss, 4.558, 5e-4);
  EXPECT_NEAR(q.anova[7].ss, 4.968, 5e-4);
  for (std::size_t i = 1; i <= 6; ++i) EXPECT_NEAR(p.anova[i].ss, q.anova[i].ss, 1e-12) << p.anova[i].source;
  double seq = 0;
  for (std::size_t i = 1; i <= 9; ++i) seq += q.anova[i].ss;
  EXPECT_NEAR(seq, q.anova[0].ss, 1e-10);  // sequential SS add up to the model SS
}

// Fit statistics; Y1's predicted R² trails adjusted R² by more than 0.2 (Design-Expert's warning).
TEST_F(Seed003, FitStatisticsAndPredictedR2Warning) {
  const auto r1 = analyze_regression(x, y1, spec, "Y1");
  const auto r2 = analyze_regression(x, y2, spec, "Y2");
  EXPECT_TRUE(r1.fit.pred_r2_warning);
  EXPECT_GT(r1.fit.adj_r2 - r1.fit.pred_r2, 0.2);
  EXPECT_FALSE(r2.fit.pred_r2_warning);
  // Definitions: R² = 1 − SSE/SST = 1 − 3.66/30.46; std dev = sqrt(MSE); C.V. = 100·sd/mean.
  EXPECT_NEAR(r1.fit.r2, 1 - r1.lf.sse / r1.lf.sst, 1e-15);
  EXPECT_NEAR(r1.fit.r2, 1 - 3.66 / 30.46, 5e-4);  // printed SS carry 2 decimals
  EXPECT_NEAR(r1.fit.std_dev, std::sqrt(r1.lf.sse / 7), 1e-14);
  EXPECT_NEAR(r1.fit.cv_percent, 100 * r1.fit.std_dev / y1.mean(), 1e-12);
  EXPECT_NEAR(r1.fit.adj_r2, 1 - (r1.lf.sse / 7) / (r1.lf.sst / 16), 1e-14);
  EXPECT_GT(r2.fit.adeq_precision, 4.0);  // Design-Expert: > 4 is an adequate signal
}

// The equation in actual units is the same function as the coded one.
TEST_F(Seed003, ActualUnitEquationEqualsCodedModel) {
  const auto r = analyze_regression(x, y2, spec, "Y2");
  for (const auto& pt : std::vector<std::array<double, 3>>{{0.3, -0.7, 0.9}, {-1, 1, 0}, {0.1, 0.2, -0.5}}) {
    const double coded = predict(r, pt.data());
    double actual = 0;
    const double X[3] = {15 + 10 * pt[0], 50 + 5 * pt[1], 110 + 30 * pt[2]};
    for (const auto& [pw, c] : r.actual)
      actual += c * std::pow(X[0], pw[0]) * std::pow(X[1], pw[1]) * std::pow(X[2], pw[2]);
    EXPECT_NEAR(actual, coded, 1e-9);
  }
}

// Stationary point: the gradient of the fitted quadratic vanishes there.
TEST_F(Seed003, StationaryPointHasZeroGradient) {
  const auto r = analyze_regression(x, y2, spec, "Y2");
  ASSERT_TRUE(r.canonical.exists);
  EXPECT_EQ(r.canonical.kind, "maximum");  // all eigenvalues of B negative for Y2
  std::array<double, 3> p{r.canonical.x_coded(0), r.canonical.x_coded(1), r.canonical.x_coded(2)};
  for (int i = 0; i < 3; ++i) {
    auto a = p, b = p;
    a[static_cast<std::size_t>(i)] += 1e-5;
    b[static_cast<std::size_t>(i)] -= 1e-5;
    EXPECT_NEAR((predict(r, a.data()) - predict(r, b.data())) / 2e-5, 0.0, 1e-7);
  }
  EXPECT_NEAR(predict(r, p.data()), r.canonical.y, 1e-10);
}

}  // namespace
}  // namespace tdk::doe

// The blocked factorisation (used above kOlsDenseRows runs) against the dense one.
namespace tdk::doe {
namespace {

// NIST StRD Longley through the blocked path: the same certified digits as the dense path (the
// corrected semi-normal refinement restores what dropping Q and the pivoting would cost).
TEST(BlockedOls, LongleyMatchesCertifiedValues) {
  const auto c = io::read_csv(test::testdata() / "longley.csv");
  const Eigen::MatrixXd d = columns(c, {"y", "x1", "x2", "x3", "x4", "x5", "x6"});
  Eigen::MatrixXd x(d.rows(), 7);
  x.col(0).setOnes();
  x.rightCols(6) = d.rightCols(6);
  const LinearFit f = ols(x, d.col(0), {}, {}, /*dense_rows=*/0);
  const auto cert = certified("longley_certified.csv");
  for (int j = 0; j < 7; ++j) {
    EXPECT_GE(lre(f.beta(j), cert.at("B" + std::to_string(j))), 10) << "B" << j;
    EXPECT_GE(lre(f.se(j), cert.at("sd_B" + std::to_string(j))), 10) << "sd_B" << j;
  }
  EXPECT_GE(lre(std::sqrt(f.mse), cert.at("residual_sd")), 11);
  EXPECT_GE(lre(f.r2, cert.at("r2")), 11);
}

// Many blocks: every output of the blocked path equals the dense path's to rounding (1e-9
// relative: both are backward stable on this well-conditioned quadratic model).
TEST(BlockedOls, AgreesWithDenseOverManyBlocks) {
  const Eigen::Index n = 3 * kOlsBlockRows + 123;
  Eigen::MatrixXd x(n, 3);
  Eigen::VectorXd y(n);
  std::uint64_t g = 7;
  auto u = [&] {
    return static_cast<double>((g = g * 6364136223846793005ULL + 1442695040888963407ULL) >> 11) * 0x1p-53;
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    x(i, 0) = 2 * u() - 1, x(i, 1) = 2 * u() - 1, x(i, 2) = 2 * u() - 1;
    y(i) = 3 + x(i, 0) - 2 * x(i, 1) * x(i, 2) + 0.5 * x(i, 2) * x(i, 2) + 0.1 * (u() - 0.5);
  }
  const auto terms = model_terms(3, ModelOrder::kQuadratic);
  const Eigen::MatrixXd m = model_matrix(x, terms);
  const LinearFit a = ols(m, y, {}, {}, n), b = ols(m, y, {}, {}, 0);
  auto rel = [](const Eigen::VectorXd& p, const Eigen::VectorXd& q) { return (p - q).norm() / q.norm(); };
  EXPECT_LT(rel(b.beta, a.beta), 1e-9);
  EXPECT_LT(rel(b.se, a.se), 1e-9);
  EXPECT_LT(rel(b.leverage, a.leverage), 1e-9);
  EXPECT_LT(rel(b.residuals, a.residuals), 1e-9);
  EXPECT_NEAR(b.sse, a.sse, 1e-9 * a.sse);
  EXPECT_LT((b.xtx_inv - a.xtx_inv).norm() / a.xtx_inv.norm(), 1e-9);
}

TEST(BlockedOls, SingularDesignIsReported) {
  Eigen::MatrixXd x(9000, 3);
  for (Eigen::Index i = 0; i < x.rows(); ++i) x(i, 0) = 1, x(i, 1) = static_cast<double>(i % 7), x(i, 2) = 2 * x(i, 1);
  const Eigen::VectorXd y = x.col(1);
  EXPECT_THROW(ols(x, y, {"1", "A", "B"}, {}, 0), ModelError);
}

TEST(BlockedOls, CancellationIsPolled) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(3 * kOlsBlockRows, 2);
  const Eigen::VectorXd y = x.col(0);
  std::atomic<bool> stop{true};
  RunOptions run;
  run.cancel = &stop;
  EXPECT_THROW(ols(x, y, {}, run, 0), Cancelled);
}

}  // namespace
}  // namespace tdk::doe

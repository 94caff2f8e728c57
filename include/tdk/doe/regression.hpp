#pragma once
// Least squares and the response-surface analysis of a designed experiment: coefficient table,
// ANOVA (partial = Type III, or sequential = Type I), lack of fit against pure error, fit
// statistics, predicted R² from PRESS, adequate precision, stationary point and canonical analysis,
// and the prediction interval for the mean of n confirmation runs.
//
// Least squares is solved by column-equilibrated Householder QR with column pivoting and one step
// of iterative refinement (never the normal equations: NIST StRD Longley has cond(X) ~ 5e9). Above
// kOlsDenseRows runs the QR is built a block of rows at a time (only p × p and block-sized matrices
// besides the data), refined by the corrected semi-normal equations.
// p-values and intervals come from Boost.Math's exact F and t distributions.
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tdk/core/run.hpp"
#include "tdk/doe/model.hpp"

namespace tdk::doe {

/// A model that cannot be fitted from the data (too few runs, singular design matrix). The app
/// layer turns it into an InputError naming the file.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Ordinary least squares of y on X (every column of X is a regressor; include a column of ones
/// for an intercept). Preconditions: X.rows() == y.size().
struct LinearFit {
  Eigen::VectorXd beta;     ///< estimates
  Eigen::VectorXd se;       ///< standard errors (NaN without residual df)
  Eigen::MatrixXd xtx_inv;  ///< (X'X)^-1, from the QR factors
  Eigen::VectorXd fitted, residuals;
  Eigen::VectorXd leverage;  ///< diagonal of the hat matrix
  double sse = 0.0;          ///< residual sum of squares
  double sst = 0.0;          ///< total sum of squares about the mean (corrected)
  int df_res = 0;            ///< n − p
  double mse = 0.0;          ///< sse/df_res (NaN when df_res = 0)
  double r2 = 0.0;           ///< 1 − sse/sst
  int rank = 0;
};

/// Runs up to which ols() factors the whole matrix at once; above, it works a block of
/// kOlsBlockRows rows at a time (memory of a block, not of n × p; polls `run` for cancellation).
inline constexpr Eigen::Index kOlsDenseRows = 20000;
inline constexpr Eigen::Index kOlsBlockRows = 4096;

/// Throws ModelError when X is rank deficient (names the first dependent column by `names`,
/// when given) or has fewer rows than columns; tdk::Cancelled when `run` is cancelled.
/// `dense_rows`: the row count above which the blocked factorisation is used (tests lower it).
LinearFit ols(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const std::vector<std::string>& names = {},
              const RunOptions& run = {}, Eigen::Index dense_rows = kOlsDenseRows);

enum class SsType { kPartial, kSequential };
const char* to_string(SsType s);

/// Student t and F tail probabilities and quantiles (Boost.Math, exact).
double t_two_sided_p(double t, double df);
double t_quantile(double p, double df);
double f_upper_p(double f, double df1, double df2);

struct CoefRow {
  std::string term;
  double estimate = 0, std_error = 0, t = 0, p = 0, ci_low = 0, ci_high = 0;
  double vif = 0;  ///< 1 for an orthogonal term; NaN for the intercept
};

/// One ANOVA line; f and p are NaN where the line has no test (Residual, Pure Error, Cor Total).
struct AnovaRow {
  std::string source;
  double ss = 0;
  int df = 0;
  double ms = 0, f = 0, p = 0;
};

struct FitStats {
  double std_dev = 0, mean = 0, cv_percent = 0;
  double r2 = 0, adj_r2 = 0, pred_r2 = 0, press = 0, adeq_precision = 0;
  /// Design-Expert's warning: predicted R² more than 0.2 below adjusted R².
  bool pred_r2_warning = false;
};

/// Stationary point of a quadratic model and the canonical form y = y_s + Σ λ_i w_i².
struct Canonical {
  bool exists = false;           ///< false for a non-quadratic model or a singular B
  Eigen::VectorXd x_coded;       ///< stationary point, coded
  double y = 0;                  ///< predicted response there
  Eigen::VectorXd eigenvalues;   ///< λ_i of B, ascending
  Eigen::MatrixXd eigenvectors;  ///< columns: the canonical axes, coded
  std::string kind;              ///< "maximum", "minimum" or "saddle point"
  bool inside_region = false;    ///< |x_i| <= 1 for all i
};

/// What the analysis needs besides the data.
struct RegressionSpec {
  std::vector<std::string> factors;  ///< names used in term names ("A", "X1", ...)
  ModelOrder order = ModelOrder::kQuadratic;
  SsType ss = SsType::kPartial;
  double alpha = 0.05;               ///< for confidence intervals
  std::vector<double> centre, half;  ///< actual = centre + half·coded (for the actual-unit equation)
};

struct RegressionResult {
  std::string response;
  std::vector<Term> terms;
  std::vector<std::string> term_names;
  std::vector<CoefRow> coefficients;
  std::vector<AnovaRow> anova;  ///< Model, each term, Residual, [Lack of Fit, Pure Error,] Cor Total
  FitStats fit;
  Polynomial actual;  ///< the model in actual units
  std::string equation_coded, equation_actual;
  Canonical canonical;
  LinearFit lf;
  int n = 0;
  int df_pure_error = 0;           ///< 0 without replicated points
  std::vector<std::string> notes;  ///< statements (no error df, saturated, aliased, ...)
};

/// Fits `spec.order` to y over the coded design x (runs × k). Throws ModelError on too few runs or
/// a singular design matrix. Preconditions: x.cols() == factors.size(), x.rows() == y.size().
RegressionResult analyze_regression(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const RegressionSpec& spec,
                                    const std::string& response, const RunOptions& run = {});

/// ŷ at coded point x.
double predict(const RegressionResult& r, const double* x_coded);

/// Prediction interval for the mean of `n_runs` new observations at coded point x:
/// ŷ ± t(1 − α/2, df_res)·sqrt(MSE·(1/n + x0'(X'X)^-1 x0)).
struct Interval {
  double fit = 0, se = 0, low = 0, high = 0;
};
Interval prediction_interval(const RegressionResult& r, const double* x_coded, int n_runs, double alpha = 0.05);

/// One line of the fit summary (Design-Expert's "Sequential model sum of squares" and "Model
/// summary statistics" merged).
struct FitSummaryRow {
  ModelOrder order = ModelOrder::kLinear;
  double seq_ss = 0;  ///< SS this order adds to the one below
  int seq_df = 0;
  double seq_f = 0, seq_p = 0;
  double lof_f = 0, lof_p = 0;  ///< NaN without pure error
  double std_dev = 0, r2 = 0, adj_r2 = 0, pred_r2 = 0, press = 0;
  bool aliased = false;  ///< too few distinct runs for this order (not fitted)
  bool suggested = false;
};
/// Linear, 2FI and quadratic compared on the same data (models that cannot be fitted are marked
/// aliased). The suggestion: the highest order whose sequential p < 0.05.
std::vector<FitSummaryRow> fit_summary(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                       const std::vector<std::string>& factors, const RunOptions& run = {});

}  // namespace tdk::doe

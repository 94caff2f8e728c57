#include "tdk/doe/regression.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"

namespace tdk::doe {

namespace {
using tdk::units::kNaN;

// Pure error from groups of runs at identical coded settings (replicates).
struct PureError {
  double ss = 0;
  int df = 0;
};
PureError pure_error(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  // Settings equal to 1e-9 in coded units are the same point. Runs are grouped by sorting their
  // rounded settings (stable, so each group keeps the runs in file order, and the groups come in
  // the lexicographic order of their settings): memory of one key per run, not a map node.
  const Eigen::Index n = x.rows(), k = x.cols();
  std::vector<long long> key(static_cast<std::size_t>(n * k));
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index c = 0; c < k; ++c) key[static_cast<std::size_t>(r * k + c)] = std::llround(x(r, c) * 1e9);
  auto row_key = [&](Eigen::Index r) { return key.begin() + r * k; };
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (Eigen::Index r = 0; r < n; ++r) order[static_cast<std::size_t>(r)] = r;
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return std::lexicographical_compare(row_key(a), row_key(a) + k, row_key(b), row_key(b) + k);
  });
  PureError pe;
  for (std::size_t g = 0; g < order.size();) {
    std::size_t e = g + 1;
    while (e < order.size() && std::equal(row_key(order[g]), row_key(order[g]) + k, row_key(order[e]))) ++e;
    if (e - g >= 2) {
      double m = 0;
      for (std::size_t i = g; i < e; ++i) m += y(order[i]);
      m /= static_cast<double>(e - g);
      for (std::size_t i = g; i < e; ++i) pe.ss += (y(order[i]) - m) * (y(order[i]) - m);
      pe.df += static_cast<int>(e - g) - 1;
    }
    g = e;
  }
  return pe;
}

std::vector<std::string> names_of(const std::vector<Term>& terms, const std::vector<std::string>& factors) {
  std::vector<std::string> n;
  for (const auto& t : terms) n.push_back(t.name(factors));
  return n;
}
}  // namespace

const char* to_string(SsType s) { return s == SsType::kPartial ? "partial" : "sequential"; }

double t_two_sided_p(double t, double df) {
  if (!(df > 0) || !std::isfinite(t)) return kNaN;
  boost::math::students_t d(df);
  return 2.0 * boost::math::cdf(boost::math::complement(d, std::fabs(t)));
}

double t_quantile(double p, double df) {
  boost::math::students_t d(df);
  return boost::math::quantile(d, p);
}

double f_upper_p(double f, double df1, double df2) {
  if (!(df1 > 0) || !(df2 > 0) || !std::isfinite(f) || f < 0) return kNaN;
  boost::math::fisher_f d(df1, df2);
  return boost::math::cdf(boost::math::complement(d, f));
}

namespace {

[[noreturn]] void singular(Eigen::Index dep, int rank, Eigen::Index p, const std::vector<std::string>& names) {
  const std::string which = static_cast<std::size_t>(dep) < names.size()
                                ? fmt::format("term '{}'", names[static_cast<std::size_t>(dep)])
                                : fmt::format("column {}", dep + 1);
  throw ModelError(
      fmt::format("singular design matrix: {} is a linear combination of the other terms "
                  "(rank {} of {}); the design cannot estimate this model",
                  which, rank, p));
}

// The statistics that follow from beta, fitted values and leverages, the same on both paths.
void finish_fit(LinearFit& f, const Eigen::VectorXd& y, Eigen::Index n, Eigen::Index p) {
  f.sse = f.residuals.squaredNorm();
  const double ybar = y.mean();
  f.sst = (y.array() - ybar).square().sum();
  f.df_res = static_cast<int>(n - p);
  f.mse = f.df_res > 0 ? f.sse / f.df_res : kNaN;
  f.r2 = f.sst > 0 ? 1.0 - f.sse / f.sst : kNaN;
  f.se = (f.mse * f.xtx_inv.diagonal().array()).sqrt();
}

// Dense path: the whole (equilibrated) matrix in one pivoted QR.
LinearFit ols_dense(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& scale,
                    const std::vector<std::string>& names) {
  const Eigen::Index n = x.rows(), p = x.cols();
  const Eigen::MatrixXd xs = x * scale.asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(xs);
  qr.setThreshold(1e-10);
  LinearFit f;
  f.rank = static_cast<int>(qr.rank());
  // The first column (in pivot order) left out of the rank is a combination of the others.
  if (f.rank < p) singular(qr.colsPermutation().indices()(f.rank), f.rank, p, names);
  // Solve, then one step of iterative refinement on the residual.
  Eigen::VectorXd bs = qr.solve(y);
  const Eigen::VectorXd r0 = y - xs * bs;
  bs += qr.solve(r0);
  f.beta = scale.asDiagonal() * bs;

  // (X'X)^-1 = S P R^-1 R^-T P' S, from the triangular factor.
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(p, p).template triangularView<Eigen::Upper>();
  const Eigen::MatrixXd rinv = r.template triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd ainv_perm = rinv * rinv.transpose();
  const auto& perm = qr.colsPermutation();
  const Eigen::MatrixXd ainv = perm * ainv_perm * perm.transpose();
  f.xtx_inv = scale.asDiagonal() * ainv * scale.asDiagonal();

  // Fitted values, residuals and leverages h_ii = ||row i of Q1||².
  f.fitted = x * f.beta;
  f.residuals = y - f.fitted;
  const Eigen::MatrixXd q1 = qr.householderQ() * Eigen::MatrixXd::Identity(n, p);
  f.leverage = q1.rowwise().squaredNorm();
  finish_fit(f, y, n, p);
  return f;
}

// Blocked path for many runs: the R factor of the equilibrated X is built a block of rows at a time
// (a Householder QR of R stacked on the next block, Q'y carried along), so nothing of n x p size is
// formed besides X itself; the rank is decided by a pivoted QR of R (X and R have the same column
// space geometry: X = QR with Q orthonormal); one refinement step by the corrected semi-normal
// equations (Björck 1987), which restores the accuracy of QR with refinement without keeping Q;
// leverages h_ii = ||R^-T x_i||². Cancellation is polled at each block.
LinearFit ols_blocked(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& scale,
                      const std::vector<std::string>& names, const RunOptions& run) {
  const Eigen::Index n = x.rows(), p = x.cols();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd qty = Eigen::VectorXd::Zero(p);
  Eigen::MatrixXd w;
  Eigen::VectorXd z;
  for (Eigen::Index b = 0; b < n; b += kOlsBlockRows) {
    if (run.cancelled()) throw Cancelled();
    const Eigen::Index m = std::min(kOlsBlockRows, n - b);
    w.resize(p + m, p);
    z.resize(p + m);
    w.topRows(p) = r;
    w.bottomRows(m) = x.middleRows(b, m) * scale.asDiagonal();
    z.head(p) = qty;
    z.tail(m) = y.segment(b, m);
    Eigen::HouseholderQR<Eigen::MatrixXd> h(w);
    r = h.matrixQR().topRows(p).template triangularView<Eigen::Upper>();
    z.applyOnTheLeft(h.householderQ().transpose());
    qty = z.head(p);
  }
  // Rank: the pivoted QR of R decides as the pivoted QR of X would.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> rq(r);
  rq.setThreshold(1e-10);
  LinearFit f;
  f.rank = static_cast<int>(rq.rank());
  if (f.rank < p) singular(rq.colsPermutation().indices()(f.rank), f.rank, p, names);
  const auto ru = r.template triangularView<Eigen::Upper>();
  Eigen::VectorXd bs = ru.solve(qty);
  // Corrected semi-normal equations: R'R d = S X' (y - X S bs).
  Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
  for (Eigen::Index b = 0; b < n; b += kOlsBlockRows) {
    if (run.cancelled()) throw Cancelled();
    const Eigen::Index m = std::min(kOlsBlockRows, n - b);
    const Eigen::MatrixXd xb = x.middleRows(b, m) * scale.asDiagonal();
    g += xb.transpose() * (y.segment(b, m) - xb * bs);
  }
  bs += ru.solve(r.transpose().template triangularView<Eigen::Lower>().solve(g));
  f.beta = scale.asDiagonal() * bs;

  const Eigen::MatrixXd rinv = ru.solve(Eigen::MatrixXd::Identity(p, p));
  f.xtx_inv = scale.asDiagonal() * (rinv * rinv.transpose()) * scale.asDiagonal();
  f.fitted = x * f.beta;
  f.residuals = y - f.fitted;
  f.leverage.resize(n);
  for (Eigen::Index b = 0; b < n; b += kOlsBlockRows) {
    if (run.cancelled()) throw Cancelled();
    const Eigen::Index m = std::min(kOlsBlockRows, n - b);
    f.leverage.segment(b, m) = ((x.middleRows(b, m) * scale.asDiagonal()) * rinv).rowwise().squaredNorm();
  }
  finish_fit(f, y, n, p);
  return f;
}

}  // namespace

LinearFit ols(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const std::vector<std::string>& names,
              const RunOptions& run, Eigen::Index dense_rows) {
  const Eigen::Index n = x.rows(), p = x.cols();
  if (n < p) throw ModelError(fmt::format("too few runs for the model: {} runs, {} terms to estimate", n, p));
  if (run.cancelled()) throw Cancelled();
  // Equilibrate the columns (unit 2-norm) so the pivoted QR's rank decision is scale-free.
  Eigen::VectorXd scale(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const double nj = x.col(j).norm();
    scale(j) = nj > 0 ? 1.0 / nj : 1.0;
  }
  return n <= dense_rows ? ols_dense(x, y, scale, names) : ols_blocked(x, y, scale, names, run);
}

RegressionResult analyze_regression(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const RegressionSpec& spec,
                                    const std::string& response, const RunOptions& run) {
  RegressionResult res;
  res.response = response;
  res.n = static_cast<int>(x.rows());
  const int k = static_cast<int>(x.cols());
  res.terms = model_terms(k, spec.order);
  res.term_names = names_of(res.terms, spec.factors);
  const int p = static_cast<int>(res.terms.size());
  if (res.n <= p)
    throw ModelError(
        fmt::format("too few runs for the {} model of {}: {} runs for {} coefficients; it needs at "
                    "least {} runs (one residual degree of freedom)",
                    to_string(spec.order), response, res.n, p, p + 1));
  const Eigen::MatrixXd m = building(fmt::format("the model matrix of {} ({} runs × {} terms)", response, res.n, p),
                                     [&] { return model_matrix(x, res.terms); });
  res.lf = ols(m, y, res.term_names, run);
  const LinearFit& f = res.lf;
  const double df_res = f.df_res;
  const double tq = t_quantile(1.0 - spec.alpha / 2.0, df_res);

  // Coefficient table, with VIF_j = C_jj·Σ(x_ij − x̄_j)² (intercept in the model).
  for (int j = 0; j < p; ++j) {
    CoefRow c;
    c.term = res.term_names[static_cast<std::size_t>(j)];
    c.estimate = f.beta(j);
    c.std_error = f.se(j);
    c.t = c.estimate / c.std_error;
    c.p = t_two_sided_p(c.t, df_res);
    c.ci_low = c.estimate - tq * c.std_error;
    c.ci_high = c.estimate + tq * c.std_error;
    if (res.terms[static_cast<std::size_t>(j)].is_intercept()) {
      c.vif = kNaN;
    } else {
      const double mj = m.col(j).mean();
      c.vif = f.xtx_inv(j, j) * (m.col(j).array() - mj).square().sum();
    }
    res.coefficients.push_back(c);
  }

  // Term sums of squares: partial (b_j²/C_jj, each term adjusted for all others) or sequential
  // (the reduction in SSE as terms enter in model order).
  std::vector<double> term_ss(static_cast<std::size_t>(p), 0.0);
  if (spec.ss == SsType::kPartial) {
    for (int j = 1; j < p; ++j) term_ss[static_cast<std::size_t>(j)] = f.beta(j) * f.beta(j) / f.xtx_inv(j, j);
  } else {
    double prev = f.sst;  // SSE of the mean-only model
    for (int j = 1; j < p; ++j) {
      const LinearFit sub = ols(m.leftCols(j + 1), y, res.term_names, run);
      term_ss[static_cast<std::size_t>(j)] = prev - sub.sse;
      prev = sub.sse;
    }
  }

  // ANOVA table.
  auto row = [&](std::string src, double ss, int df, bool test) {
    AnovaRow a;
    a.source = std::move(src);
    a.ss = ss;
    a.df = df;
    a.ms = df > 0 ? ss / df : kNaN;
    a.f = test ? a.ms / f.mse : kNaN;
    a.p = test ? f_upper_p(a.f, df, df_res) : kNaN;
    return a;
  };
  res.anova.push_back(row("Model", f.sst - f.sse, p - 1, true));
  for (int j = 1; j < p; ++j)
    res.anova.push_back(
        row(res.term_names[static_cast<std::size_t>(j)], term_ss[static_cast<std::size_t>(j)], 1, true));
  res.anova.push_back(row("Residual", f.sse, f.df_res, false));
  const PureError pe = pure_error(x, y);
  res.df_pure_error = pe.df;
  if (pe.df > 0 && f.df_res - pe.df > 0) {
    AnovaRow lof = row("Lack of Fit", f.sse - pe.ss, f.df_res - pe.df, false);
    const double ms_pe = pe.ss / pe.df;
    lof.f = lof.ms / ms_pe;
    lof.p = f_upper_p(lof.f, lof.df, pe.df);
    res.anova.push_back(lof);
    res.anova.push_back(row("Pure Error", pe.ss, pe.df, false));
  } else if (pe.df == 0) {
    res.notes.push_back("no replicated runs: lack of fit cannot be tested against pure error");
  } else {
    res.notes.push_back("every residual degree of freedom is pure error: no lack-of-fit test");
  }
  res.anova.push_back(row("Cor Total", f.sst, res.n - 1, false));

  // Fit statistics (Design-Expert's definitions).
  FitStats& s = res.fit;
  s.std_dev = std::sqrt(f.mse);
  s.mean = y.mean();
  s.cv_percent = 100.0 * s.std_dev / std::fabs(s.mean);
  s.r2 = f.r2;
  s.adj_r2 = 1.0 - (f.sse / df_res) / (f.sst / (res.n - 1));
  s.press = 0;
  for (int i = 0; i < res.n; ++i) {
    const double e = f.residuals(i) / (1.0 - f.leverage(i));
    s.press += e * e;
  }
  s.pred_r2 = 1.0 - s.press / f.sst;
  // Adequate precision: range of predictions over the design points / sqrt(mean V(ŷ)) = sqrt(p·MSE/n).
  s.adeq_precision = (f.fitted.maxCoeff() - f.fitted.minCoeff()) / std::sqrt(p * f.mse / res.n);
  s.pred_r2_warning = s.adj_r2 - s.pred_r2 > 0.2;
  if (s.pred_r2_warning)
    res.notes.push_back(
        fmt::format("predicted R² {:.4f} is not in reasonable agreement with adjusted R² {:.4f} "
                    "(difference > 0.2): possible block effect, outliers or a model problem",
                    s.pred_r2, s.adj_r2));

  // The equation in coded and actual units.
  std::vector<std::string> cn = spec.factors;
  Polynomial coded;
  for (int j = 0; j < p; ++j) coded[res.terms[static_cast<std::size_t>(j)].powers] = f.beta(j);
  res.equation_coded = equation_text(response, coded, res.terms, cn, 6);
  if (spec.centre.size() == static_cast<std::size_t>(k) && spec.half.size() == static_cast<std::size_t>(k)) {
    res.actual = to_actual(res.terms, f.beta, spec.centre, spec.half);
    res.equation_actual = equation_text(response, res.actual, res.terms, cn, 8);
  }

  // Stationary point and canonical analysis: y = b0 + x'b + x'Bx, x_s = −B⁻¹b/2.
  if (spec.order == ModelOrder::kQuadratic) {
    Eigen::VectorXd b(k);
    Eigen::MatrixXd bm = Eigen::MatrixXd::Zero(k, k);
    for (int j = 1; j < p; ++j) {
      const auto& pw = res.terms[static_cast<std::size_t>(j)].powers;
      std::vector<int> idx;
      for (int i = 0; i < k; ++i)
        for (int q = 0; q < pw[static_cast<std::size_t>(i)]; ++q) idx.push_back(i);
      if (idx.size() == 1)
        b(idx[0]) = f.beta(j);
      else if (idx[0] == idx[1])
        bm(idx[0], idx[0]) = f.beta(j);
      else
        bm(idx[0], idx[1]) = bm(idx[1], idx[0]) = f.beta(j) / 2.0;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(bm);
    Canonical& c = res.canonical;
    c.eigenvalues = es.eigenvalues();
    c.eigenvectors = es.eigenvectors();
    const double lmax = c.eigenvalues.cwiseAbs().maxCoeff();
    if (lmax > 0 && c.eigenvalues.cwiseAbs().minCoeff() > 1e-12 * lmax) {
      c.exists = true;
      c.x_coded = -0.5 * bm.ldlt().solve(b);
      c.y = f.beta(0) + 0.5 * c.x_coded.dot(b);
      c.kind = c.eigenvalues.maxCoeff() < 0 ? "maximum" : c.eigenvalues.minCoeff() > 0 ? "minimum" : "saddle point";
      c.inside_region = c.x_coded.cwiseAbs().maxCoeff() <= 1.0 + 1e-12;
    }
  }
  return res;
}

double predict(const RegressionResult& r, const double* x_coded) {
  double y = 0;
  for (std::size_t j = 0; j < r.terms.size(); ++j)
    y += r.lf.beta(static_cast<Eigen::Index>(j)) * r.terms[j].eval(x_coded);
  return y;
}

Interval prediction_interval(const RegressionResult& r, const double* x_coded, int n_runs, double alpha) {
  const auto p = static_cast<Eigen::Index>(r.terms.size());
  Eigen::VectorXd x0(p);
  for (Eigen::Index j = 0; j < p; ++j) x0(j) = r.terms[static_cast<std::size_t>(j)].eval(x_coded);
  Interval iv;
  iv.fit = x0.dot(r.lf.beta);
  iv.se = std::sqrt(r.lf.mse * (1.0 / n_runs + x0.dot(r.lf.xtx_inv * x0)));
  const double tq = t_quantile(1.0 - alpha / 2.0, r.lf.df_res);
  iv.low = iv.fit - tq * iv.se;
  iv.high = iv.fit + tq * iv.se;
  return iv;
}

std::vector<FitSummaryRow> fit_summary(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                       const std::vector<std::string>& factors, const RunOptions& run) {
  const int k = static_cast<int>(x.cols());
  const PureError pe = pure_error(x, y);
  std::vector<FitSummaryRow> rows;
  double prev_sse = (y.array() - y.mean()).square().sum();
  int prev_p = 1;
  for (ModelOrder o : {ModelOrder::kLinear, ModelOrder::kTwoFi, ModelOrder::kQuadratic}) {
    FitSummaryRow r;
    r.order = o;
    const auto terms = model_terms(k, o);
    const int p = static_cast<int>(terms.size());
    if (k < 2 && o == ModelOrder::kTwoFi) continue;  // 2FI equals linear for one factor
    try {
      if (static_cast<int>(x.rows()) <= p) throw ModelError("too few runs");
      const LinearFit f = ols(model_matrix(x, terms), y, names_of(terms, factors), run);
      r.seq_ss = prev_sse - f.sse;
      r.seq_df = p - prev_p;
      r.seq_f = (r.seq_ss / r.seq_df) / f.mse;
      r.seq_p = f_upper_p(r.seq_f, r.seq_df, f.df_res);
      if (pe.df > 0 && f.df_res > pe.df) {
        r.lof_f = ((f.sse - pe.ss) / (f.df_res - pe.df)) / (pe.ss / pe.df);
        r.lof_p = f_upper_p(r.lof_f, f.df_res - pe.df, pe.df);
      } else {
        r.lof_f = r.lof_p = kNaN;
      }
      r.std_dev = std::sqrt(f.mse);
      r.r2 = f.r2;
      r.adj_r2 = 1.0 - (f.sse / f.df_res) / (f.sst / (static_cast<double>(x.rows()) - 1));
      r.press = 0;
      for (Eigen::Index i = 0; i < x.rows(); ++i) {
        const double e = f.residuals(i) / (1.0 - f.leverage(i));
        r.press += e * e;
      }
      r.pred_r2 = 1.0 - r.press / f.sst;
      prev_sse = f.sse;
      prev_p = p;
    } catch (const ModelError&) {
      r.aliased = true;
      r.seq_ss = r.seq_f = r.seq_p = r.lof_f = r.lof_p = kNaN;
      r.std_dev = r.r2 = r.adj_r2 = r.pred_r2 = r.press = kNaN;
    }
    rows.push_back(r);
  }
  for (auto it = rows.rbegin(); it != rows.rend(); ++it)
    if (!it->aliased && it->seq_p < 0.05) {
      it->suggested = true;
      break;
    }
  return rows;
}

}  // namespace tdk::doe

#include "tdk/doe/model.hpp"

#include <cmath>

#include <fmt/format.h>

#include "tdk/core/error.hpp"

namespace tdk::doe {

const char* to_string(ModelOrder m) {
  switch (m) {
    case ModelOrder::kMean: return "mean";
    case ModelOrder::kLinear: return "linear";
    case ModelOrder::kTwoFi: return "2fi";
    case ModelOrder::kQuadratic: return "quadratic";
  }
  return "?";
}

int Term::degree() const {
  int d = 0;
  for (int p : powers) d += p;
  return d;
}

std::string Term::name(const std::vector<std::string>& factors) const {
  if (is_intercept()) return "Intercept";
  std::string s;
  for (std::size_t i = 0; i < powers.size(); ++i) {
    if (powers[i] == 0) continue;
    if (!s.empty()) s += "*";
    s += factors[i];
    if (powers[i] > 1) s += fmt::format("^{}", powers[i]);
  }
  return s;
}

double Term::eval(const double* x) const {
  double v = 1.0;
  for (std::size_t i = 0; i < powers.size(); ++i)
    for (int p = 0; p < powers[i]; ++p) v *= x[i];
  return v;
}

std::vector<Term> model_terms(int k, ModelOrder order) {
  const auto uk = static_cast<std::size_t>(k);
  std::vector<Term> t;
  t.push_back(Term{std::vector<int>(uk, 0)});
  if (order == ModelOrder::kMean) return t;
  for (std::size_t i = 0; i < uk; ++i) {
    Term a{std::vector<int>(uk, 0)};
    a.powers[i] = 1;
    t.push_back(a);
  }
  if (order == ModelOrder::kLinear) return t;
  for (std::size_t i = 0; i < uk; ++i)
    for (std::size_t j = i + 1; j < uk; ++j) {
      Term a{std::vector<int>(uk, 0)};
      a.powers[i] = a.powers[j] = 1;
      t.push_back(a);
    }
  if (order == ModelOrder::kTwoFi) return t;
  for (std::size_t i = 0; i < uk; ++i) {
    Term a{std::vector<int>(uk, 0)};
    a.powers[i] = 2;
    t.push_back(a);
  }
  return t;
}

Eigen::MatrixXd model_matrix(const Eigen::MatrixXd& x, const std::vector<Term>& terms) {
  Eigen::MatrixXd m(x.rows(), static_cast<Eigen::Index>(terms.size()));
  std::vector<double> row(static_cast<std::size_t>(x.cols()));
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    for (Eigen::Index c = 0; c < x.cols(); ++c) row[static_cast<std::size_t>(c)] = x(r, c);
    for (std::size_t j = 0; j < terms.size(); ++j) m(r, static_cast<Eigen::Index>(j)) = terms[j].eval(row.data());
  }
  return m;
}

namespace {
Polynomial multiply(const Polynomial& a, const Polynomial& b) {
  Polynomial out;
  for (const auto& [pa, ca] : a)
    for (const auto& [pb, cb] : b) {
      std::vector<int> p(pa.size());
      for (std::size_t i = 0; i < p.size(); ++i) p[i] = pa[i] + pb[i];
      out[p] += ca * cb;
    }
  return out;
}
}  // namespace

Polynomial to_actual(const std::vector<Term>& terms, const Eigen::VectorXd& b, const std::vector<double>& centre,
                     const std::vector<double>& half) {
  const std::size_t k = centre.size();
  // Each coded variable as a polynomial in X: x_i = X_i/h_i − c_i/h_i.
  std::vector<Polynomial> coded(k);
  for (std::size_t i = 0; i < k; ++i) {
    std::vector<int> one(k, 0), lin(k, 0);
    lin[i] = 1;
    coded[i][one] = -centre[i] / half[i];
    coded[i][lin] = 1.0 / half[i];
  }
  Polynomial out;
  for (std::size_t j = 0; j < terms.size(); ++j) {
    Polynomial t;
    t[std::vector<int>(k, 0)] = b(static_cast<Eigen::Index>(j));
    for (std::size_t i = 0; i < k; ++i)
      for (int p = 0; p < terms[j].powers[i]; ++p) t = multiply(t, coded[i]);
    for (const auto& [pw, c] : t) out[pw] += c;
  }
  return out;
}

std::string equation_text(const std::string& response, const Polynomial& p, const std::vector<Term>& order,
                          const std::vector<std::string>& factors, int digits) {
  std::string s = response + " =";
  bool first = true;
  for (const auto& t : order) {
    auto it = p.find(t.powers);
    const double c = it == p.end() ? 0.0 : it->second;
    const std::string mag = fmt::format("{:.{}g}", std::fabs(c), digits);
    if (first)
      s += fmt::format(" {}{}", c < 0 ? "−" : "", mag);
    else
      s += fmt::format(" {} {}", c < 0 ? "−" : "+", mag);
    if (!t.is_intercept()) s += "·" + t.name(factors);
    first = false;
  }
  return s;
}

}  // namespace tdk::doe

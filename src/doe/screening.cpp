#include "tdk/doe/screening.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "tdk/doe/regression.hpp"

namespace tdk::doe {

namespace {

// The first rows of Plackett & Burman (1946), Table 1 ('+' = +1, '-' = −1); each further row is the
// previous one shifted cyclically one place to the right.
struct Generator {
  int runs;
  const char* row;
};
constexpr Generator kGenerators[] = {
    {8, "+++-+--"},
    {12, "++-+++---+-"},
    {16, "++++-+-++--+---"},
    {20, "++--++++-+-+----++-"},
    {24, "+++++-+-++--++--+-+----"},
};

}  // namespace

const std::vector<int>& plackett_burman_sizes() {
  static const std::vector<int> sizes = [] {
    std::vector<int> s;
    for (const auto& g : kGenerators) s.push_back(g.runs);
    return s;
  }();
  return sizes;
}

Design plackett_burman(int runs) {
  const Generator* gen = nullptr;
  for (const auto& g : kGenerators)
    if (g.runs == runs) gen = &g;
  if (gen == nullptr)
    throw std::invalid_argument(fmt::format("a Plackett-Burman design has 8, 12, 16, 20 or 24 runs, got {}", runs));
  const int k = runs - 1;
  Design d;
  d.kind = DesignKind::kPlackettBurman;
  d.name = fmt::format("Plackett-Burman N={}", runs);
  d.coded.resize(runs, k);
  // Row r (0-based, r < runs − 1) is the generator shifted right r places: column c holds
  // generator element (c − r) mod k.
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < k; ++c) d.coded(r, c) = gen->row[((c - r) % k + k) % k] == '+' ? 1.0 : -1.0;
  d.coded.row(k).setConstant(-1.0);
  d.levels.assign(static_cast<std::size_t>(k), 2);
  d.notes.push_back(fmt::format(
      "Plackett & Burman (1946): first row {} and its {} cyclic shifts, then a row of minus signs", gen->row, k - 1));
  return d;
}

ScreeningAnalysis screening_effects(const Eigen::MatrixXd& coded, const Eigen::VectorXd& y,
                                    const std::vector<std::string>& names) {
  if (y.size() != coded.rows()) throw std::invalid_argument("screening_effects: one response per run is needed");
  if (names.size() > static_cast<std::size_t>(coded.cols()))
    throw std::invalid_argument("screening_effects: more factor names than columns");
  const Eigen::Index n = coded.rows();
  ScreeningAnalysis a;
  a.mean = y.mean();
  // Main effects: mean(y | +1) − mean(y | −1) for each balanced column.
  for (Eigen::Index c = 0; c < coded.cols(); ++c) {
    double sum_plus = 0, sum_minus = 0;
    int n_plus = 0, n_minus = 0;
    for (Eigen::Index r = 0; r < n; ++r) {
      if (coded(r, c) > 0) {
        sum_plus += y(r);
        ++n_plus;
      } else {
        sum_minus += y(r);
        ++n_minus;
      }
    }
    if (n_plus == 0 || n_minus == 0)
      throw std::invalid_argument(fmt::format("screening_effects: column {} is not two-level", c + 1));
    ScreeningEffect e;
    const auto ci = static_cast<std::size_t>(c);
    e.dummy = ci >= names.size();
    e.name = e.dummy ? fmt::format("dummy {}", ci - names.size() + 1) : names[ci];
    e.effect = sum_plus / n_plus - sum_minus / n_minus;
    e.coefficient = 0.5 * e.effect;
    a.effects.push_back(e);
  }
  // The error of one effect: from the dummy effects (each an estimate of zero), else Lenth's PSE.
  std::vector<double> dummy_effects, real_abs;
  for (const auto& e : a.effects)
    (e.dummy ? dummy_effects : real_abs).push_back(e.dummy ? e.effect : std::abs(e.effect));
  if (!dummy_effects.empty()) {
    double ss = 0;
    for (double v : dummy_effects) ss += v * v;
    a.std_error = std::sqrt(ss / static_cast<double>(dummy_effects.size()));
    a.df = static_cast<double>(dummy_effects.size());
    a.error_method = "dummy";
  } else if (!real_abs.empty()) {
    // Lenth (1989): s0 = 1.5 median|e|, PSE = 1.5 median{|e| : |e| < 2.5 s0}, df = m/3.
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      const std::size_t m = v.size();
      return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
    };
    const double s0 = 1.5 * median(real_abs);
    std::vector<double> trimmed;
    for (double v : real_abs)
      if (v < 2.5 * s0) trimmed.push_back(v);
    a.std_error = trimmed.empty() ? 0.0 : 1.5 * median(trimmed);
    a.df = static_cast<double>(real_abs.size()) / 3.0;
    a.error_method = "lenth";
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto& e : a.effects) {
    const bool testable = a.std_error > 0 && a.df > 0;
    e.t = testable ? e.effect / a.std_error : nan;
    e.p = testable ? t_two_sided_p(e.t, a.df) : nan;
  }
  // Rank the real factors by |effect|, largest first (ties keep column order).
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < a.effects.size(); ++i)
    if (!a.effects[i].dummy) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return std::abs(a.effects[i].effect) > std::abs(a.effects[j].effect);
  });
  for (std::size_t r = 0; r < order.size(); ++r) a.effects[order[r]].rank = static_cast<int>(r + 1);
  return a;
}

SteepestPath steepest_path(double b0, const Eigen::VectorXd& b, const Eigen::VectorXd& centre,
                           const Eigen::VectorXd& half_range, double key_step_actual, int steps, bool ascent) {
  const Eigen::Index k = b.size();
  if (centre.size() != k || half_range.size() != k)
    throw std::invalid_argument("steepest_path: coefficients, centres and half ranges differ in size");
  if (k == 0 || (b.array() == 0.0).all())
    throw std::invalid_argument("steepest_path: every first-order coefficient is zero");
  for (Eigen::Index i = 0; i < k; ++i)
    if (!(half_range(i) > 0) || !std::isfinite(half_range(i)))
      throw std::invalid_argument(fmt::format("steepest_path: half range {} is not positive", i + 1));
  if (!(std::abs(key_step_actual) > 0) || !std::isfinite(key_step_actual))
    throw std::invalid_argument("steepest_path: the key factor's step must be finite and non-zero");
  if (steps < 1) throw std::invalid_argument("steepest_path: at least one step");
  SteepestPath p;
  b.cwiseAbs().maxCoeff(&p.key_factor);
  const double sign = ascent ? 1.0 : -1.0;
  const double bk = b(p.key_factor);
  // The key factor moves |Δ| in the direction that raises (ascent) or lowers the response; each
  // other factor moves in proportion to its coefficient, Δx_i = (b_i / b_key) Δx_key (coded).
  const double key_coded = std::abs(key_step_actual) / half_range(p.key_factor) * (bk > 0 ? sign : -sign);
  p.coded_step = b / bk * key_coded;
  p.actual_step = p.coded_step.cwiseProduct(half_range);
  for (int s = 0; s <= steps; ++s) {
    PathStep ps;
    ps.step = s;
    ps.coded = p.coded_step * s;
    ps.actual = centre + ps.coded.cwiseProduct(half_range);
    ps.predicted = b0 + b.dot(ps.coded);
    p.steps.push_back(std::move(ps));
  }
  return p;
}

}  // namespace tdk::doe

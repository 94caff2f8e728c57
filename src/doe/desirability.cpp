#include "tdk/doe/desirability.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <nlopt.h>

namespace tdk::doe {

const char* to_string(Goal g) {
  switch (g) {
    case Goal::kMaximize: return "maximize";
    case Goal::kMinimize: return "minimize";
    case Goal::kTarget: return "target";
    case Goal::kInRange: return "in_range";
    case Goal::kNone: return "none";
  }
  return "?";
}

double desirability(const ResponseGoal& g, double y) {
  // Derringer & Suich (1980): one-sided ramps for max/min, two-sided for a target.
  switch (g.goal) {
    case Goal::kMaximize:
      if (y <= g.lower) return 0.0;
      if (y >= g.upper) return 1.0;
      return std::pow((y - g.lower) / (g.upper - g.lower), g.weight);
    case Goal::kMinimize:
      if (y >= g.upper) return 0.0;
      if (y <= g.lower) return 1.0;
      return std::pow((g.upper - y) / (g.upper - g.lower), g.weight);
    case Goal::kTarget:
      if (y < g.lower || y > g.upper) return 0.0;
      if (y <= g.target) return g.target > g.lower ? std::pow((y - g.lower) / (g.target - g.lower), g.weight) : 1.0;
      return g.upper > g.target ? std::pow((g.upper - y) / (g.upper - g.target), g.weight_high) : 1.0;
    case Goal::kInRange: return (y >= g.lower && y <= g.upper) ? 1.0 : 0.0;
    case Goal::kNone: return 1.0;
  }
  return 0.0;
}

namespace {
struct Problem {
  const std::vector<const RegressionResult*>* models;
  const std::vector<ResponseGoal>* goals;
  int evaluations = 0;
};

// Overall desirability D = (Π d_i^r_i)^(1/Σr_i), Derringer & Suich (1980) with importance weights.
double overall(const Problem& pb, const double* x, std::vector<double>* ys = nullptr,
               std::vector<double>* ds = nullptr) {
  double logsum = 0, rsum = 0;
  bool zero = false;
  for (std::size_t i = 0; i < pb.goals->size(); ++i) {
    const ResponseGoal& g = (*pb.goals)[i];
    const double y = predict(*(*pb.models)[i], x);
    const double d = desirability(g, y);
    if (ys) ys->push_back(y);
    if (ds) ds->push_back(d);
    if (g.goal == Goal::kNone) continue;
    if (d <= 0)
      zero = true;
    else
      logsum += g.importance * std::log(d);
    rsum += g.importance;
  }
  if (zero) return 0.0;
  return rsum > 0 ? std::exp(logsum / rsum) : 1.0;
}

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;
  auto* pb = static_cast<Problem*>(data);
  ++pb->evaluations;
  return overall(*pb, x);
}
}  // namespace

namespace {

// One bounded subplex run from x (in place), its first simplex `step` wide.
void subplex(Problem& pb, const OptimizeOptions& opt, std::vector<double>& x, double step) {
  const auto k = static_cast<unsigned>(x.size());
  nlopt_opt o = nlopt_create(NLOPT_LN_SBPLX, k);
  std::vector<double> lo(k, opt.lo), hi(k, opt.hi);
  nlopt_set_lower_bounds(o, lo.data());
  nlopt_set_upper_bounds(o, hi.data());
  nlopt_set_max_objective(o, nlopt_objective, &pb);
  nlopt_set_xtol_abs1(o, opt.xtol);
  nlopt_set_ftol_rel(o, 1e-14);
  nlopt_set_maxeval(o, 4000);
  nlopt_set_initial_step1(o, step);
  double f = 0;
  nlopt_optimize(o, x.data(), &f);
  nlopt_destroy(o);
}

// A saturated goal: its response sits at the end of its ramp where d = 1 (a maximised response at
// or above its upper bound, a minimised one at or below its lower bound).
struct Saturated {
  const Problem* pb;
  std::size_t i;
};

// Constraint of the ridge polish: the saturated response stays saturated (<= 0 when it does).
double stay_saturated(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;
  const auto* c = static_cast<const Saturated*>(data);
  const ResponseGoal& g = (*c->pb->goals)[c->i];
  const double y = predict(*(*c->pb->models)[c->i], x);
  return g.goal == Goal::kMaximize ? g.upper - y : y - g.lower;
}

// Polishes one start. Subplex first; then, when some d_i = 1 and others not, the optimum lies on
// the ridge where a saturated response just stays saturated, and D has a kink there on which a
// simplex stalls short of the best point. COBYLA then maximises D along the ridge, with
// "stays saturated" as constraints (D is smooth on the constrained set); its point is kept only
// when it is feasible and D rises.
void polish_start(Problem& pb, const OptimizeOptions& opt, std::vector<double>& x) {
  subplex(pb, opt, x, 0.1 * (opt.hi - opt.lo));
  std::vector<double> ys, ds;
  const double d0 = overall(pb, x.data(), &ys, &ds);
  std::vector<Saturated> sat;
  bool open = false;
  for (std::size_t i = 0; i < ds.size(); ++i) {
    const Goal g = (*pb.goals)[i].goal;
    if (g != Goal::kMaximize && g != Goal::kMinimize) continue;
    if (ds[i] >= 1.0)
      sat.push_back({&pb, i});
    else
      open = true;
  }
  if (sat.empty() || !open || !(d0 > 0.0)) return;
  const auto k = static_cast<unsigned>(x.size());
  nlopt_opt o = nlopt_create(NLOPT_LN_COBYLA, k);
  std::vector<double> lo(k, opt.lo), hi(k, opt.hi);
  nlopt_set_lower_bounds(o, lo.data());
  nlopt_set_upper_bounds(o, hi.data());
  nlopt_set_max_objective(o, nlopt_objective, &pb);
  for (auto& c : sat) nlopt_add_inequality_constraint(o, stay_saturated, &c, 0.0);
  nlopt_set_xtol_abs1(o, opt.xtol);
  nlopt_set_ftol_rel(o, 1e-14);
  nlopt_set_maxeval(o, 4000);
  nlopt_set_initial_step1(o, 0.01 * (opt.hi - opt.lo));
  std::vector<double> y = x;
  double f = 0;
  nlopt_optimize(o, y.data(), &f);
  nlopt_destroy(o);
  bool feasible = true;
  for (auto& c : sat) feasible = feasible && stay_saturated(k, y.data(), nullptr, &c) <= 0.0;
  if (feasible && overall(pb, y.data()) > d0) x = y;
}

}  // namespace

Optimum optimize_desirability(const std::vector<const RegressionResult*>& models,
                              const std::vector<ResponseGoal>& goals, const OptimizeOptions& opt) {
  const int k = static_cast<int>(models.front()->terms.front().powers.size());
  Problem pb{&models, &goals};
  const int m = opt.grid_levels > 0 ? opt.grid_levels : (k <= 3 ? 7 : k <= 5 ? 5 : 3);

  // A fixed grid of starts, in lexicographic order; the best `polish` of them (ties: grid order).
  long long count = 1;
  for (int i = 0; i < k; ++i) count *= m;
  std::vector<std::pair<double, long long>> scored;
  std::vector<double> x(static_cast<std::size_t>(k));
  auto grid_point = [&](long long idx) {
    for (int i = k - 1; i >= 0; --i) {
      const long long li = idx % m;
      idx /= m;
      x[static_cast<std::size_t>(i)] = opt.lo + (opt.hi - opt.lo) * static_cast<double>(li) / (m - 1);
    }
  };
  for (long long idx = 0; idx < count; ++idx) {
    grid_point(idx);
    scored.emplace_back(overall(pb, x.data()), idx);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first > b.first; });

  // Polish each with NLopt's bounded subplex (derivative-free: D has kinks where a d_i saturates).
  Optimum best;
  best.desirability = -1;
  const int npol = std::min<int>(opt.polish, static_cast<int>(scored.size()));
  for (int s = 0; s < npol; ++s) {
    grid_point(scored[static_cast<std::size_t>(s)].second);
    polish_start(pb, opt, x);
    const double d = overall(pb, x.data());
    if (d > best.desirability + 1e-12) {
      best.desirability = d;
      best.x_coded = x;
    }
  }
  best.y.clear();
  best.d.clear();
  best.desirability = overall(pb, best.x_coded.data(), &best.y, &best.d);
  best.starts = static_cast<int>(count);
  best.evaluations = pb.evaluations + static_cast<int>(count);
  return best;
}

}  // namespace tdk::doe

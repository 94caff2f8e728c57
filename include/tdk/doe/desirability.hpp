#pragma once
// Numerical optimisation of one or several fitted responses by desirability (Derringer & Suich,
// 1980, J. Quality Technology 12(4) 214–219): each response y_i maps to d_i in [0, 1] by its goal,
// the overall desirability is D = (Π d_i^r_i)^(1/Σ r_i) with importance r_i, and D is maximised
// over the coded box. Deterministic: a fixed grid of starts, the best of them polished by NLopt's
// bounded subplex; the same input gives the same optimum every run.
#include <string>
#include <vector>

#include "tdk/doe/regression.hpp"

namespace tdk::doe {

enum class Goal { kMaximize, kMinimize, kTarget, kInRange, kNone };
const char* to_string(Goal g);

/// Goal of one response, in the response's own units.
struct ResponseGoal {
  std::string response;
  Goal goal = Goal::kMaximize;
  double lower = 0;        ///< d = 0 at or below (maximise, target), or the range's low end
  double upper = 0;        ///< d = 1 at or above (maximise), d = 0 above (minimise, target)
  double target = 0;       ///< the target (kTarget only)
  double weight = 1;       ///< shape exponent (weight_low for a target)
  double weight_high = 1;  ///< shape exponent above the target (kTarget)
  int importance = 3;      ///< 1 (+) to 5 (+++++), Design-Expert's scale
};

/// d_i of one response value (Derringer & Suich 1980, eqs. for one- and two-sided transformations).
double desirability(const ResponseGoal& g, double y);

struct OptimizeOptions {
  double lo = -1.0, hi = 1.0;  ///< coded box
  int grid_levels = 0;         ///< starts per factor (0: 7 for k <= 3, 5 for k <= 5, else 3)
  int polish = 8;              ///< best grid points polished
  double xtol = 1e-10;         ///< polish tolerance, coded units
};

struct Optimum {
  std::vector<double> x_coded;
  double desirability = 0;  ///< overall D
  std::vector<double> y;    ///< predicted responses, in goal order
  std::vector<double> d;    ///< each desirability
  int starts = 0, evaluations = 0;
};

/// Maximises D over the coded box. `models[i]` is the fitted model of `goals[i].response`.
/// Preconditions: models.size() == goals.size() > 0, all with the same factor count.
Optimum optimize_desirability(const std::vector<const RegressionResult*>& models,
                              const std::vector<ResponseGoal>& goals, const OptimizeOptions& opt = {});

}  // namespace tdk::doe

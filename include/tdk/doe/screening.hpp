#pragma once
// Screening and the first stage of response-surface work: Plackett-Burman designs (Plackett &
// Burman 1946) with their effect tests, and the path of steepest ascent or descent from a
// first-order fit (Box & Wilson 1951; Montgomery, Design and Analysis of Experiments, §11.2).
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tdk/doe/design.hpp"

namespace tdk::doe {

/// The run counts for which tdk builds a Plackett-Burman design.
const std::vector<int>& plackett_burman_sizes();

/// Plackett-Burman two-level design of `runs` runs (8, 12, 16, 20 or 24) and runs − 1 columns in
/// −1/+1 coding: the published first row of each size, its runs − 2 cyclic shifts, then a row of all
/// −1. Every column is balanced and every pair of columns is orthogonal. Columns beyond the real
/// factors serve as dummy factors whose effects estimate the error. Throws std::invalid_argument
/// for another size.
Design plackett_burman(int runs);

/// One factor's main effect from a two-level screening design.
struct ScreeningEffect {
  std::string name;
  double effect = 0;       ///< mean response at +1 minus mean response at −1, response units
  double coefficient = 0;  ///< effect / 2: the first-order coefficient in coded units
  double t = 0;            ///< effect / standard error (NaN without an error estimate)
  double p = 0;            ///< two-sided p-value (NaN without an error estimate)
  bool dummy = false;      ///< a dummy column (an error estimate, not a factor)
  int rank = 0;            ///< 1 = largest |effect| among the real factors
};

struct ScreeningAnalysis {
  std::vector<ScreeningEffect> effects;  ///< real factors first, in column order, then the dummies
  double mean = 0;                       ///< grand mean of the response
  double std_error = 0;                  ///< standard error of one effect
  double df = 0;                         ///< its degrees of freedom
  /// "dummy" (the root mean square of the dummy effects, df = number of dummies) or
  /// "lenth" (Lenth's 1989 pseudo standard error, df = m/3, when there is no dummy column).
  std::string error_method;
};

/// Main effects of a two-level design (coded ±1, one column per factor or dummy) on the response
/// `y`. `names` names the first `names.size()` columns (the real factors); every further column is
/// a dummy. Each effect is tested against the dummy effects (Plackett & Burman's original error
/// estimate) or, with no dummy, against Lenth's pseudo standard error. Preconditions:
/// y.size() == coded.rows(); every column balanced; names.size() <= coded.cols().
ScreeningAnalysis screening_effects(const Eigen::MatrixXd& coded, const Eigen::VectorXd& y,
                                    const std::vector<std::string>& names);

/// A point on the path of steepest ascent.
struct PathStep {
  int step = 0;            ///< 0 = the design centre
  Eigen::VectorXd coded;   ///< coded coordinates (1 = half the factor's range)
  Eigen::VectorXd actual;  ///< actual values, the factors' units
  double predicted = 0;    ///< the first-order model's prediction (extrapolated past ±1)
};

struct SteepestPath {
  int key_factor = 0;           ///< the factor with the largest |coefficient|, which sets the step
  Eigen::VectorXd coded_step;   ///< Δx per step, coded
  Eigen::VectorXd actual_step;  ///< Δx per step, the factors' units
  std::vector<PathStep> steps;
};

/// The path of steepest ascent (`ascent` true) or descent of a first-order model
/// y = b0 + Σ b_i x_i in coded units (x_i = (X_i − centre_i) / half_range_i). The key factor, the one
/// with the largest |b_i|, moves by `key_step_actual` (in its own units, sign ignored: the path sets
/// the direction) per step; every other factor moves by b_i / b_key times the key factor's coded
/// step, so each step is along the gradient (Montgomery §11.2). `steps` steps after the centre.
/// Factors with zero coefficient stay at the centre. Throws std::invalid_argument when every b_i
/// is zero, a half range is not positive, or the sizes differ.
SteepestPath steepest_path(double b0, const Eigen::VectorXd& b, const Eigen::VectorXd& centre,
                           const Eigen::VectorXd& half_range, double key_step_actual, int steps, bool ascent);

}  // namespace tdk::doe

#pragma once
// The figures of `tdk doe analyze` (main effects, contours, predicted vs actual, residuals).
#include <string>
#include <utility>
#include <vector>

#include "tdk/doe/study.hpp"

namespace tdk::doe {

/// Main-effect plot of a range analysis: level mean k_i against level, one line per factor.
std::string main_effects_svg(const doe::RangeResult& r, const AnalyzeSpec& s, const std::string& title,
                             const std::string& ylabel);

/// Filled contours of every factor pair (the other factors at `slice`, coded), predicted vs actual
/// and residuals vs predicted, as (file name, SVG) pairs; `mark_optimum`: the slice is the
/// desirability optimum, marked on the contours.
std::vector<std::pair<std::string, std::string>> regression_svgs(const RegressionResult& f, const Data& d, int r,
                                                                 const AnalyzeSpec& s, const std::vector<double>& slice,
                                                                 bool mark_optimum);

}  // namespace tdk::doe

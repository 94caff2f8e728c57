#pragma once
// Range analysis (极差分析) of an orthogonal-array experiment, Taguchi signal-to-noise ratios and
// the orthogonal-array ANOVA.
//
// k_i is the mean response of the runs with the factor at level i, R = max k − min k; factors are
// ranked by R; the best level is the argmax (larger is better) or argmin (smaller is better) of k.
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tdk/doe/regression.hpp"

namespace tdk::doe {

enum class SnType { kSmallerBetter, kLargerBetter, kNominalBetter };
const char* to_string(SnType s);

/// Taguchi's S/N ratio in dB of the replicates `y` of one run (Taguchi 1987; Phadke 1989 ch. 5):
/// smaller: −10 log10(mean y²); larger: −10 log10(mean 1/y²); nominal: 10 log10(ȳ²/s²).
/// Preconditions: y non-empty; larger-the-better needs y ≠ 0; nominal needs ≥ 2 values, s > 0.
double sn_ratio(SnType type, const std::vector<double>& y);

struct FactorRange {
  std::string factor;
  std::vector<double> level_values;       ///< the level labels as in the data (1, 2, 3)
  std::vector<double> sum;                ///< K_i, sum of the responses at level i
  std::vector<double> k;                  ///< k_i, mean at level i
  double R = 0;                           ///< range, max k − min k
  int rank = 0;                           ///< 1 = largest R
  int best_larger = 0, best_smaller = 0;  ///< index into level_values
};

struct RangeResult {
  std::string response;
  std::vector<FactorRange> factors;
  std::vector<std::string> order;         ///< factor names by decreasing R
  std::string best_larger, best_smaller;  ///< e.g. "A1B1C3D1" (level numbers 1..s, values ascending)
  double mean = 0;
  std::vector<AnovaRow> anova;  ///< each factor, [pooled] Error, Cor Total; empty without error df
  std::string anova_statement;  ///< why there is no F-test, or what was pooled
};

/// Range analysis of response y over the level columns `levels` (runs × factors, level labels).
/// `pool` names factors whose sums of squares go into the error for the OA ANOVA; columns of the
/// array left unassigned (`error_df_extra`, their SS given by what the factors do not explain)
/// add to the error as well.
RangeResult range_analysis(const Eigen::MatrixXd& levels, const Eigen::VectorXd& y,
                           const std::vector<std::string>& factors, const std::string& response,
                           const std::vector<std::string>& pool = {});

}  // namespace tdk::doe

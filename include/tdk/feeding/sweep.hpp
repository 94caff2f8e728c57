#pragma once
// The simulated feeding line over a design of factor settings (seed 003, section 3): a full grid,
// a Box-Behnken design from the doe engine, or an explicit list of coded runs (the paper's
// Table 3). Each run is a whole simulation; the quadratic model of the simulated means is fitted
// by the doe engine and set term by term beside the same model fitted to the paper's measurements.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tdk/core/run.hpp"
#include "tdk/doe/regression.hpp"
#include "tdk/feeding/simulate.hpp"
#include "tdk/io/study.hpp"

namespace tdk::feeding {

/// The [sweep] section.
struct SweepSpec {
  std::string design;                      ///< "grid", "box_behnken" or "runs"
  std::vector<std::string> keys;           ///< dotted study keys of the factors
  std::vector<std::string> labels;         ///< axis labels
  std::vector<double> low, high;           ///< levels at coded −1 and +1, in the keys' own units
  std::vector<std::vector<double>> coded;  ///< runs × factors, coded −1 … 1
  std::vector<double> paper_y1, paper_y2;  ///< the paper's measured responses per run, % (NaN: none)
  std::string compare;                     ///< the paper's description of the trend (for the report)

  /// Factor f of run r in the key's own unit.
  double actual(std::size_t r, std::size_t f) const;
};

/// Reads [sweep] (required); problems are recorded in the study.
SweepSpec parse_sweep(io::Section root);

/// Seed of run `r`'s streams: replicated centre points are independent replicates.
std::uint64_t run_seed(std::uint64_t seed, std::size_t r);

struct SweepResult {
  std::vector<SimResult> runs;  ///< in design order; fewer than the design when cancelled
  Summary summary;
};

/// Simulates every run of the design: run r's spec is `make_spec(r)` (the study with run r's
/// factor values set), its seed run_seed(opt.seed, r). Stops between runs, or inside one, when
/// `opt.cancel` is set (summary status kCancelled).
SweepResult run_sweep(const SweepSpec& w, const std::function<FeedSpec(std::size_t)>& make_spec, const RunOptions& opt);

/// Significance class of a p-value as the paper's Table 4 marks it: "**" p < 0.01, "*"
/// 0.01 ≤ p ≤ 0.05, "" otherwise.
const char* significance(double p);

/// One term of the quadratic model: simulated against the paper's.
struct TermComparison {
  std::string term;
  double sim_estimate = 0, sim_p = 0;
  double paper_estimate = 0, paper_p = 0;  ///< NaN without the paper's responses
  bool same_sign() const { return (sim_estimate > 0) == (paper_estimate > 0); }
  /// Both significant at α = 0.05, or both not.
  bool same_significance() const { return (sim_p <= 0.05) == (paper_p <= 0.05); }
};

/// The quadratic model of one response over the design.
struct ResponseModel {
  std::string name;                                 ///< "Y1_percent", "Y2_percent"
  std::string label;                                ///< "Y1 synchronisation (%)"
  std::optional<doe::RegressionResult> sim, paper;  ///< empty when the model cannot be fitted
  std::string error;                                ///< why not
  std::vector<TermComparison> terms;                ///< with the paper's where it has responses
};

/// The doe engine's quadratic model (partial sums of squares) of the simulated means of Y1 and Y2,
/// and of the paper's responses when every run carries them. Needs two or more factors.
std::vector<ResponseModel> analyze_sweep(const SweepSpec& w, const SweepResult& r);

}  // namespace tdk::feeding

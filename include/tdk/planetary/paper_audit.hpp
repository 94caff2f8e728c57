#pragma once
// The audit of seed 002's own method (§3, Fig. 5): the figures the paper prints for its optimum,
// as data in one table, against what tdk computes at the printed point and at the true minimum of
// eq. (5). The reason of each row is written from the numbers.
#include <vector>

#include "tdk/core/audit.hpp"
#include "tdk/planetary/paper_synthesis.hpp"

namespace tdk::planetary {

/// What the chain at the printed point is compared on.
enum class PrintedQuantity { kL1, kL2, kTheta11, kTheta21, kFitness };

/// A figure the paper prints, with the precision it is printed to (half its last digit).
struct PrintedFigure {
  const char* id;        ///< audit row id, "planetary.L1"
  const char* quantity;  ///< in words
  const char* unit;      ///< as shown: "mm", "deg", "" for none
  PrintedQuantity what;  ///< which computed value it is set against
  double printed;        ///< as printed
  double precision;      ///< ± of the last printed digit
};

/// Seed 002's printed figures of its method (§3.2, Fig. 5), in the order of the audit.
const std::vector<PrintedFigure>& seed002_printed_figures();

/// Relative tolerance within which eq. (5) at the printed point counts as the minimum.
inline constexpr double kMinimumTolerance = 0.01;

/// The audit (ids "planetary.*"): eq. (5) at the printed point against the global minimum, then
/// every printed figure against the chain at the printed point (the fitness against F at the
/// minimum, in mm⁴).
Audit seed002_paper_audit(const ChainSummary& optimum, const ChainSummary& printed);

}  // namespace tdk::planetary

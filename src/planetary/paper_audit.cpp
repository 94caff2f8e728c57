// Seed 002, §3: the paper's printed optimum and fitness against the recomputed ones.
#include "tdk/planetary/paper_audit.hpp"

#include <cmath>

#include <fmt/format.h>

#include "tdk/core/units.hpp"

namespace tdk::planetary {

using units::to_deg;
using units::to_mm;

const std::vector<PrintedFigure>& seed002_printed_figures() {
  // Seed 002, §3.2: the optimum rounded to L1 = 83 mm, L2 = 192 mm, θ11 = −7°, θ21 = 2°; Fig. 5: the
  // GA's converged fitness 0.44834 (no unit given).
  static const std::vector<PrintedFigure> kFigures = {
      {"planetary.L1", "carrier length L1 = |B1 − A| at the printed point", "mm", PrintedQuantity::kL1, 83.0, 0.5},
      {"planetary.L2", "arm length L2 at the printed point", "mm", PrintedQuantity::kL2, 192.0, 0.5},
      {"planetary.theta11", "initial carrier angle", "deg", PrintedQuantity::kTheta11, -7.0, 0.5},
      {"planetary.theta21", "initial arm angle", "deg", PrintedQuantity::kTheta21, 2.0, 0.5},
      {"planetary.fitness", "GA fitness 0.44834 of Fig. 5", "", PrintedQuantity::kFitness, 0.44834, 0.000005},
  };
  return kFigures;
}

namespace {
double value_of(PrintedQuantity w, const ChainSummary& optimum, const ChainSummary& printed) {
  switch (w) {
    case PrintedQuantity::kL1: return to_mm(printed.L11);
    case PrintedQuantity::kL2: return to_mm(printed.L2);
    case PrintedQuantity::kTheta11: return to_deg(printed.theta11);
    case PrintedQuantity::kTheta21: return to_deg(printed.theta21);
    case PrintedQuantity::kFitness: return optimum.F * 1e12;
  }
  return 0.0;
}

std::string reason_of(const PrintedFigure& f, double computed) {
  const double d = computed - f.printed;
  const std::string unit = *f.unit ? std::string(" ") + f.unit : std::string();
  if (f.what == PrintedQuantity::kFitness)
    return std::abs(d) <= f.precision
               ? fmt::format("F* = {:.6g} mm⁴ matches the printed fitness", computed)
               : fmt::format(
                     "F* = {:.4e} mm⁴ at the minimum, {:.3g}× the printed {:g}: no normalisation of eq. (5) "
                     "reproduces it; tdk reports F in mm⁴",
                     computed, computed / f.printed, f.printed);
  if (std::abs(d) <= f.precision)
    return fmt::format("{:.2f}{} rounds to the printed {:g} (±{:g})", computed, unit, f.printed, f.precision);
  return fmt::format("{:.2f}{} is {:+.2f}{} from the printed {:g}, beyond the ±{:g} of its last digit", computed, unit,
                     d, unit, f.printed, f.precision);
}
}  // namespace

Audit seed002_paper_audit(const ChainSummary& optimum, const ChainSummary& printed) {
  Audit a;
  a.source = "the planting-mechanism paper (Chen et al. 2026)";
  // The paper's claim: its printed point minimises eq. (5).
  const double f_min = optimum.F * 1e12, f_printed = printed.F * 1e12, ratio = printed.F / optimum.F;
  const bool is_min = std::abs(f_printed - f_min) <= kMinimumTolerance * f_min;
  a.add(audit_compare(
      "planetary.eq5_at_paper_point", "eq. (5) at the printed optimum vs the global minimum", "mm^4", f_min, f_printed,
      kMinimumTolerance * f_min,
      fmt::format("the printed ({:g}, {:g}, {:g}, {:g}) gives {:.2f}× the minimum; {} minimum of eq. (5)",
                  to_mm(printed.A.x()), to_mm(printed.A.y()), to_mm(printed.B1.x()), to_mm(printed.B1.y()), ratio,
                  is_min ? fmt::format("within {:g} % of the", 100 * kMinimumTolerance) : std::string("not a"))));
  for (const auto& f : seed002_printed_figures()) {
    const double v = value_of(f.what, optimum, printed);
    a.add(audit_compare(f.id, f.quantity, f.unit, f.printed, v, f.precision, reason_of(f, v)));
  }
  return a;
}

}  // namespace tdk::planetary

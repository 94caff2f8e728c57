#pragma once
// The audit of a cam study against the cam end-effector paper's section 2.1 (Cui et al. 2022):
// every figure the paper prints next to what tdk computes from the study (the paper's design by
// default), with the difference and a reason built from the numbers (design-equations.md part 1,
// rows 1-10 and 20). The paper's figures are data, in one table (seed001_cam_figures()).
#include <string>
#include <vector>

#include "tdk/cam/study.hpp"
#include "tdk/core/audit.hpp"

namespace tdk::cam {

/// One figure the paper prints: its value and the tolerance it is compared at.
struct PaperFigure {
  std::string id;          ///< the audit row, e.g. "cam.torque_2TD_paper"
  double value = 0.0;      ///< as printed, in the row's unit
  double tolerance = 0.0;  ///< absolute (in the row's unit), or relative when `relative`
  bool relative = false;   ///< tolerance is a fraction of |value|
  std::string why;         ///< what the tolerance allows for ("the printed precision", "the paper rounded N")
};
/// The paper's figures of section 2.1, Table 2 and Fig. 6.
const std::vector<PaperFigure>& seed001_cam_figures();

/// Eq. (5) as printed, with σ taken as a bare number of degrees: arctan(h/(r_m·σ_deg)) (the only
/// reading that gives the paper's 5.1°). rad.
double legacy_pressure_angle_eq5(double h, double r_m, double sigma_deg);

/// The audit of `spec` (ids "cam.*"): geometry and seed 001, eq. (1), forces of seed 001, eq. (2); seed 001, eq. (3);
/// seed 001, eq. (4) at the paper's γ and at the profile's, seed 001, eq. (5), the pressure angles, Table 2's
/// accelerations and contact stresses (with the study's contact.legacy_g_m_per_s2), Fig. 6's velocity jumps, and the
/// spacing steps against the 540 × 280 trays' pitch steps.
Audit seed001_cam_audit(const CamSpec& spec = {});

}  // namespace tdk::cam

#pragma once
// JKR adhesive elastic contact (Johnson, Kendall & Roberts 1971), in displacement control.
//
// Surface-energy convention (written down because codes disagree by a factor 2):
//   W  = work of adhesion (J/m^2), the energy per unit area needed to separate the two surfaces,
//        W = gamma_1 + gamma_2 - gamma_12; for identical surfaces W = 2 gamma.
//   Contact radius a and overlap delta:   delta = a^2/R* - sqrt(2 pi W a / E*)
//   Force (repulsive > 0):                F = 4 E* a^3 / (3 R*) - sqrt(8 pi W E* a^3)
//   Pull-off force (most tensile F):      F_c = -(3/2) pi W R*, at a = a0 / 4^(1/3) (force control)
//   Zero-load radius:                     a0 = (9 pi W R*^2 / (2 E*))^(1/3)
// EDEM's "HM with JKR" page writes F = -4 sqrt(pi gamma E*) a^1.5 + 4E* a^3/(3R*); that is this law
// with W = 2 gamma, so its gamma is a per-surface energy, and its stated pull-off 1.5 pi gamma R* is
// half of what its own force law gives (3 pi gamma R* = 1.5 pi W R*). tdk takes W.
//
// Displacement control: once touched (delta > 0 once), the contact holds a neck while delta is
// above delta_c = -(3/4) (pi^2 W^2 R* / E*^2)^(1/3), where d(delta)/da = 0 at a_c = a0 / 6^(2/3)
// and the force there is -(5/6) pi W R*. Below delta_c the neck snaps and the force is zero until
// the bodies touch again (delta > 0).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tdk/dem/models/common.hpp"

namespace tdk::dem::models {

/// JKR parameters for one pair.
struct JkrParams {
  double e_eff = 0.0;             ///< E* (Pa), > 0
  double r_eff = 0.0;             ///< R* (m), > 0
  double work_of_adhesion = 0.0;  ///< W (J/m^2), >= 0 (see the convention above)
  double damping = 0.0;           ///< dashpot coefficient c (common.hpp's damping role) on Sn = 2 E* a
};

/// Pull-off force magnitude (3/2) pi W R* (N) (Johnson et al. 1971).
inline double jkr_pull_off_force(const JkrParams& p) { return 1.5 * std::numbers::pi * p.work_of_adhesion * p.r_eff; }
/// Contact radius at zero load, a0 = (9 pi W R*^2 / (2 E*))^(1/3) (m).
inline double jkr_zero_load_radius(const JkrParams& p) {
  return std::cbrt(9.0 * std::numbers::pi * p.work_of_adhesion * p.r_eff * p.r_eff / (2.0 * p.e_eff));
}
/// Overlap (negative: a gap) at which the neck breaks in displacement control,
/// delta_c = -(3/4) (pi^2 W^2 R* / E*^2)^(1/3) (m).
inline double jkr_break_overlap(const JkrParams& p) {
  const double w = p.work_of_adhesion;
  return -0.75 * std::cbrt(std::numbers::pi * std::numbers::pi * w * w * p.r_eff / (p.e_eff * p.e_eff));
}
/// delta(a) = a^2/R* - sqrt(2 pi W a / E*) (m) (Johnson et al. 1971).
inline double jkr_overlap_of_radius(const JkrParams& p, double a) {
  return a * a / p.r_eff - std::sqrt(2.0 * std::numbers::pi * p.work_of_adhesion * a / p.e_eff);
}
/// F(a) = 4 E* a^3/(3 R*) - sqrt(8 pi W E* a^3) (N), > 0 repulsive (Johnson et al. 1971).
inline double jkr_force_of_radius(const JkrParams& p, double a) {
  return 4.0 * p.e_eff * a * a * a / (3.0 * p.r_eff) -
         std::sqrt(8.0 * std::numbers::pi * p.work_of_adhesion * p.e_eff * a * a * a);
}

/// Contact radius on the stable branch (a >= a_c) for an overlap delta >= delta_c (m).
/// delta(a) is convex, so Newton from a start to the right of the root converges monotonically;
/// a_start = sqrt(R* max(delta,0)) + (2 pi W R*^2/E*)^(1/3) is such a start (its delta exceeds delta).
inline double jkr_contact_radius(const JkrParams& p, double delta) {
  const double az = std::cbrt(2.0 * std::numbers::pi * p.work_of_adhesion * p.r_eff * p.r_eff / p.e_eff);
  double a = std::sqrt(p.r_eff * std::max(delta, 0.0)) + az;
  const double k = std::sqrt(2.0 * std::numbers::pi * p.work_of_adhesion / p.e_eff);
  for (int it = 0; it < 60; ++it) {
    const double sa = std::sqrt(a);
    const double g = a * a / p.r_eff - k * sa - delta;
    const double dg = 2.0 * a / p.r_eff - 0.5 * k / sa;
    if (dg <= 0.0) break;  // reached a_c (only at delta = delta_c exactly)
    const double step = g / dg;
    a -= step;
    if (std::abs(step) <= 1e-15 * a) break;
  }
  return a;
}

/// Per-contact JKR state: whether a neck exists (set on first touch, cleared when it snaps).
struct JkrState {
  bool bonded = false;
};

/// JKR normal force for overlap delta (m, may be negative while a neck holds), approach rate
/// delta_dot (m/s), effective mass m_eff (kg). Updates the neck state. Damping c sqrt(Sn m*) with
/// Sn = 2 E* a (EDEM HM+JKR with c = HertzMindlinDamping's).
inline NormalForce jkr_normal(const JkrParams& p, JkrState& s, double delta, double delta_dot, double m_eff) {
  NormalForce out;
  if (delta > 0.0) s.bonded = true;
  if (s.bonded && delta < jkr_break_overlap(p)) s.bonded = false;
  if (!s.bonded) return out;
  const double a = jkr_contact_radius(p, delta);
  out.contact_radius = a;
  out.fn_elastic = jkr_force_of_radius(p, a);
  out.stiffness = 2.0 * p.e_eff * a;
  const double cn = dashpot(p.damping, out.stiffness, m_eff);
  out.fn = out.fn_elastic + cn * delta_dot;
  return out;
}

}  // namespace tdk::dem::models

#pragma once
// Linear spring-dashpot contact (Cundall & Strack 1979): fn = kn delta + cn delta_dot, with the
// dashpot set from a coefficient of restitution so that an isolated binary impact rebounds with
// exactly that restitution (the damped linear oscillator over half its period).
#include <algorithm>
#include <cmath>

#include "tdk/dem/models/common.hpp"

namespace tdk::dem::models {

/// Parameters of the linear spring-dashpot law for one material pair.
struct LinearParams {
  double kn = 0.0;       ///< normal stiffness (N/m), > 0
  double kt = 0.0;       ///< tangential stiffness (N/m), >= 0; 2/7 kn matches the normal period of a sphere
  double damping = 0.0;  ///< dashpot coefficient c (common.hpp): LinearDamping's 2 zeta gives restitution e exactly
  double tangential_damping_fraction = 1.0;  ///< ct / (2 zeta sqrt(kt m*)), >= 0
  bool allow_tension = false;                ///< false: the dashpot may not pull (fn clamped at 0), as LIGGGHTS/EDEM
};

/// Normal damping coefficient cn = c sqrt(kn m*) (N s/m).
inline double linear_normal_damping(const LinearParams& p, double m_eff) { return dashpot(p.damping, p.kn, m_eff); }
/// Tangential damping coefficient ct (N s/m), the same coefficient on kt, times the fraction.
inline double linear_tangential_damping(const LinearParams& p, double m_eff) {
  return dashpot(p.tangential_damping_fraction * p.damping, p.kt, m_eff);
}

/// Normal force of the linear spring-dashpot. delta >= 0 (m), delta_dot > 0 approaching (m/s),
/// m_eff the effective mass (kg). Restitution is exact while the force stays compressive.
inline NormalForce linear_normal(const LinearParams& p, double delta, double delta_dot, double m_eff) {
  NormalForce out;
  out.fn_elastic = p.kn * delta;
  out.fn = out.fn_elastic + linear_normal_damping(p, m_eff) * delta_dot;
  if (!p.allow_tension) out.fn = std::max(out.fn, 0.0);
  out.stiffness = p.kn;
  return out;
}

/// Contact duration of an undamped-start linear impact, pi / sqrt(kn/m* - (cn/2m*)^2) (s).
inline double linear_contact_time(const LinearParams& p, double m_eff) {
  const double w0 = std::sqrt(p.kn / m_eff);
  const double z = 0.5 * p.damping;
  return std::numbers::pi / (w0 * std::sqrt(1.0 - z * z));
}

}  // namespace tdk::dem::models

#pragma once
// Shared pieces of the DEM contact models (tdk::dem::models): effective pair properties, the damping
// ratio that a coefficient of restitution implies, and the result every normal law returns.
//
// Sign conventions, used by every model in this folder:
//   overlap  delta  > 0 when the bodies interpenetrate (m);
//   rate     delta_dot = d(delta)/dt > 0 while they approach (m/s);
//   normal force fn > 0 pushes the bodies apart (repulsive), fn < 0 pulls them together (N).
#include <cmath>
#include <numbers>

namespace tdk::dem::models {

/// Effective radius R* = (1/R1 + 1/R2)^-1 (m). Pass R2 = infinity for a sphere against a wall.
inline double effective_radius(double r1, double r2) {
  if (std::isinf(r2)) return r1;
  return r1 * r2 / (r1 + r2);
}
/// Effective mass m* = m1 m2 / (m1 + m2) (kg). Pass m2 = infinity for a wall.
inline double effective_mass(double m1, double m2) {
  if (std::isinf(m2)) return m1;
  return m1 * m2 / (m1 + m2);
}
/// Effective Young's modulus, 1/E* = (1-v1^2)/E1 + (1-v2^2)/E2 (Pa) (Hertz 1882; Johnson 1985).
inline double effective_modulus(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
}
/// Effective shear modulus, 1/G* = 2(2-v1)(1+v1)/E1 + 2(2-v2)(1+v2)/E2 (Pa) (Mindlin 1949, as EDEM).
inline double effective_shear_modulus(double e1, double nu1, double e2, double nu2) {
  return 1.0 / (2.0 * (2.0 - nu1) * (1.0 + nu1) / e1 + 2.0 * (2.0 - nu2) * (1.0 + nu2) / e2);
}

/// beta = ln e / sqrt(ln^2 e + pi^2), in (-1, 0] for e in (0, 1] (the Hertz-Mindlin damping factor,
/// Tsuji et al. 1992 as written by EDEM). Precondition: 0 < e <= 1.
inline double hm_beta(double restitution) {
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}
/// Damping ratio zeta = -ln e / sqrt(ln^2 e + pi^2) >= 0 of a linear spring-dashpot whose
/// restitution is exactly e (the solution of m x'' + c x' + k x = 0 over half a damped period).
inline double linear_damping_ratio(double restitution) { return -hm_beta(restitution); }

// ---- The damping role: a dashpot gamma = c sqrt(S m*) (N s/m) on the tangent stiffness S (N/m)
// that the normal or tangential law reports, with a dimensionless c set from the restitution e ----

/// Hertz-Mindlin damping, c = -2 sqrt(5/6) beta (Tsuji et al. 1992, as EDEM's Hertz-Mindlin).
struct HertzMindlinDamping {
  static constexpr const char* kKeyword = "hertz-mindlin";
  static double coefficient(double restitution) { return -2.0 * std::sqrt(5.0 / 6.0) * hm_beta(restitution); }
};
/// Linear-oscillator damping, c = 2 zeta = -2 beta: exactly restitution e for a linear spring.
struct LinearDamping {
  static constexpr const char* kKeyword = "linear";
  static double coefficient(double restitution) { return -2.0 * hm_beta(restitution); }
};
/// gamma = c sqrt(S m*) (N s/m).
inline double dashpot(double c, double stiffness, double m_eff) { return c * std::sqrt(stiffness * m_eff); }

/// What a normal force law returns for one contact at one instant.
struct NormalForce {
  double fn = 0.0;              ///< total normal force, elastic + adhesive + damping (N), > 0 repulsive
  double fn_elastic = 0.0;      ///< the non-dissipative part (N); the Coulomb limit uses this or fn
  double stiffness = 0.0;       ///< tangent normal stiffness dF/d(delta) of the active branch (N/m)
  double contact_radius = 0.0;  ///< radius of the contact patch a (m), for the tangential law
};

}  // namespace tdk::dem::models

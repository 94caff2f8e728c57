#pragma once
// Elastic-plastic spring-dashpot rolling resistance, EPSD (Iwashita & Oda 1998; the "type C" model
// of Ai, Chen, Rotter & Ooi 2011, Powder Technology 206:269, which this follows):
//   rolling stiffness   kr = 2.25 kn mu_r^2 R*^2                (Ai et al. 2011, eq. 17)
//   spring torque       Mk += -kr dtheta_r,   |Mk| <= Mm = mu_r R* |Fn|   (eqs. 14-15)
//   viscous torque      Md = -eta_r Cr_crit omega_r while |Mk| < Mm, f * that once fully mobilised
//   critical damping    Cr_crit = 2 sqrt(Ir kr),  Ir = (1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2))^-1 (eq. 20)
// omega_r = (omega_i - omega_j) projected on the tangent plane; dtheta_r = omega_r dt. The caller keeps
// the spring torque in the current tangent plane as it does the tangential history.
#include <Eigen/Core>
#include <cmath>

namespace tdk::dem::models {

/// EPSD parameters for one pair.
struct EpsdParams {
  double mu_r = 0.0;    ///< rolling resistance coefficient (-), >= 0
  double eta_r = 0.0;   ///< rolling damping ratio (-), >= 0; Ai et al. use 0.3
  double f_full = 0.0;  ///< fraction of the dashpot kept at full mobilisation, 0 (Ai: f = 0) or 1
};

/// Rolling stiffness kr = 2.25 kn mu_r^2 R*^2 (N m/rad); kn (N/m) the normal (tangent) stiffness.
inline double epsd_stiffness(const EpsdParams& p, double kn, double r_eff) {
  return 2.25 * kn * p.mu_r * p.mu_r * r_eff * r_eff;
}
/// Rolling inertia Ir (kg m^2) of a pair: inertia about the contact point of each body, in series.
/// A wall: pass i2 = m2 = infinity.
inline double epsd_inertia(double i1, double m1, double r1, double i2, double m2, double r2) {
  const double a = 1.0 / (i1 + m1 * r1 * r1);
  const double b = std::isinf(m2) ? 0.0 : 1.0 / (i2 + m2 * r2 * r2);
  return 1.0 / (a + b);
}

/// Rolling resistance torque on body i (N m) for one step. mk (N m): spring torque history, updated;
/// omega_r (rad/s): relative rolling angular velocity in the tangent plane; kr (N m/rad); ir (kg m^2);
/// fn (N) normal force; r_eff (m). Returns spring + dashpot torque.
inline Eigen::Vector3d epsd_torque(const EpsdParams& p, Eigen::Vector3d& mk, const Eigen::Vector3d& omega_r, double dt,
                                   double kr, double ir, double fn, double r_eff) {
  mk -= kr * omega_r * dt;
  const double m_max = p.mu_r * r_eff * std::abs(fn);
  const double mag = mk.norm();
  const double c = p.eta_r * 2.0 * std::sqrt(ir * kr);
  if (mag >= m_max) {
    if (mag > 0.0) mk *= m_max / mag;
    return mk - p.f_full * c * omega_r;
  }
  return mk - c * omega_r;
}

}  // namespace tdk::dem::models

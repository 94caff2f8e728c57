#pragma once
// Edinburgh Elasto-Plastic Adhesion model, EEPA (Thakur, Morrissey, Sun, Chen & Ooi 2014,
// Granular Matter 16:383; Morrissey 2013, PhD thesis, Edinburgh).
//
// Normal force, three branches (Thakur et al. 2014, eqs. for f_hys), with f0 the constant pull-off
// force as the paper writes it (added to every branch; f0 < 0 is an attraction):
//   virgin loading     f = f0 + k1 d^n                      when k2 (d^n - dp^n) >= k1 d^n
//   unload / reload    f = f0 + k2 (d^n - dp^n)             when k1 d^n > k2 (d^n - dp^n) > -kadh d^chi
//   adhesive           f = f0 - kadh d^chi                  when -kadh d^chi >= k2 (d^n - dp^n)
// i.e. f = f0 + max(min(k1 d^n, k2 (d^n - dp^n)), -kadh d^chi), a pure function of the overlap d and
// of the largest overlap d_max reached in this contact.
//   plasticity ratio   lambda_p = 1 - k1/k2                 (k2 = k1 / (1 - lambda_p))
//   plastic overlap    dp = d_max lambda_p^(1/n)            (unloading line through the loading curve at d_max)
//   most tensile force f_min = f0 - (3/2) pi dgamma a       (dgamma: surface energy, a: contact radius)
//   adhesive stiffness kadh = (f0 - f_min) / d_min^chi, d_min^n = dp^n - (f0 - f_min)/k2 (on the unloading line)
// Choices tdk makes where the paper leaves room (each stated so a user can compare):
//   a = sqrt(R* d_max), the Hertzian patch radius at the largest overlap (Lokisphere/LIGGGHTS-EEPA
//     uses sqrt(2 dp R*)); the drop (f0 - f_min) is capped at k2 dp^n / 2 so that d_min > 0 (the
//     adhesive branch must meet the unloading line inside the contact; LIGGGHTS edinburgh caps alike).
//   Reloading from the adhesive branch follows the max/min form above (back along the adhesive branch
//     to the unloading line, then up it), as the paper's branch conditions say; dp changes only on
//     virgin loading.
//
// Damping, dimensionally consistent for any n. The Hertz-Mindlin dashpot is
//   fd = 2 sqrt(5/6) (-beta) sqrt(S m*) d_dot, with S the tangent stiffness dF/dd in N/m.
// For the EEPA branches S = n k d^(n-1) (k = k1 on virgin loading, k2 otherwise), so for n = 3/2
// and k1 = (4/3) E* sqrt(R*) it is exactly Hertz-Mindlin's Sn = 2 E* sqrt(R* d), and the restitution
// it gives does not depend on the impact speed. LIGGGHTS-PUBLIC's normal_model_edinburgh evaluates
// gamma_n = sqrt(4 m* k1 / (1 + (pi/ln e)^2)) with the k1 of the d^(3/2) law, in N m^-3/2: its
// "damping coefficient" then has units kg^(1/2) N^(1/2) m^(-3/4), not N s/m, so the restitution it
// produces changes with the unit system and with the impact speed. For n = 1, S = k and tdk's default
// damping is the exact linear-oscillator one (LinearDamping) instead of the sqrt(5/6) Hertz factor.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tdk/dem/models/common.hpp"

namespace tdk::dem::models {

/// EEPA parameters for one material pair.
struct EepaParams {
  double k1 = 0.0;                ///< virgin loading stiffness (N/m^n), > 0; Hertz: (4/3) E* sqrt(R*)
  double plasticity_ratio = 0.5;  ///< lambda_p = 1 - k1/k2 in [0, 1); PFC default 0.5
  double n = 1.5;                 ///< loading/unloading exponent, >= 1 (1 linear, 3/2 Hertzian)
  double chi = 1.5;               ///< adhesive branch exponent, > 0
  double f0 = 0.0;                ///< constant pull-off force (N), paper's sign: < 0 attracts
  double surface_energy = 0.0;    ///< dgamma (J/m^2), >= 0
  double r_eff = 0.0;             ///< R* (m), > 0
  double damping = 0.0;  ///< dashpot coefficient c (common.hpp's damping role): Hertz-Mindlin, linear for n = 1
  double tangential_stiffness_multiplier = 1.0;  ///< kt = multiplier * 8 G* sqrt(R* d)

  double k2() const { return k1 / (1.0 - plasticity_ratio); }
};

/// Per-contact EEPA history: the largest overlap reached (m). A new contact starts at 0.
struct EepaState {
  double delta_max = 0.0;
};

/// Plastic overlap dp = d_max lambda_p^(1/n) (m) (Thakur et al. 2014).
inline double eepa_plastic_overlap(const EepaParams& p, double delta_max) {
  return delta_max * std::pow(p.plasticity_ratio, 1.0 / p.n);
}

/// The adhesive branch of a contact whose largest overlap was delta_max: its stiffness kadh
/// (N/m^chi) and the overlap d_min (m) where it meets the unloading line (Thakur et al. 2014).
struct EepaAdhesion {
  double kadh = 0.0;
  double delta_min = 0.0;
  double drop = 0.0;  ///< f0 - f_min (N), >= 0
};
/// The same with dp^n (m^n) already at hand (eepa_normal has it): the same bits, two pow calls fewer.
inline EepaAdhesion eepa_adhesion(const EepaParams& p, double delta_max, double dpn) {
  EepaAdhesion out;
  const double a = std::sqrt(p.r_eff * delta_max);
  out.drop = std::min(1.5 * std::numbers::pi * p.surface_energy * a, 0.5 * p.k2() * dpn);
  if (out.drop <= 0.0) return out;
  out.delta_min = std::pow(dpn - out.drop / p.k2(), 1.0 / p.n);
  out.kadh = out.drop / std::pow(out.delta_min, p.chi);
  return out;
}
inline EepaAdhesion eepa_adhesion(const EepaParams& p, double delta_max) {
  return eepa_adhesion(p, delta_max, std::pow(eepa_plastic_overlap(p, delta_max), p.n));
}

/// EEPA normal force for overlap delta > 0 (m), approach rate delta_dot (m/s), effective mass m_eff
/// (kg); updates the history. For delta <= 0 the contact is over: zero force, history reset.
/// `adhesion`, when given, receives the adhesive branch of the updated history (eepa_adhesion of
/// s.delta_max; zero when the contact is over), so a caller needs no second evaluation.
inline NormalForce eepa_normal(const EepaParams& p, EepaState& s, double delta, double delta_dot, double m_eff,
                               EepaAdhesion* adhesion = nullptr) {
  NormalForce out;
  if (delta <= 0.0) {
    s.delta_max = 0.0;
    if (adhesion) *adhesion = EepaAdhesion{};
    return out;
  }
  s.delta_max = std::max(s.delta_max, delta);
  const double k2 = p.k2();
  const double dn = std::pow(delta, p.n);
  const double dpn = std::pow(eepa_plastic_overlap(p, s.delta_max), p.n);

  // Branch selection: the unloading line clipped by the loading curve above, the adhesive curve below.
  const double f_load = p.k1 * dn;
  const double f_unload = k2 * (dn - dpn);
  double f = std::min(f_load, f_unload);
  double k_branch = (f_load <= f_unload) ? p.k1 : k2;
  const EepaAdhesion adh = eepa_adhesion(p, s.delta_max, dpn);
  if (adhesion) *adhesion = adh;
  if (adh.kadh > 0.0) {
    const double f_adh = -adh.kadh * (p.chi == p.n ? dn : std::pow(delta, p.chi));  // one pow when chi = n
    if (f_adh >= f) {
      f = f_adh;
      k_branch = k2;  // the dashpot keeps the material's unloading stiffness on the adhesive branch
    }
  }
  if (adh.kadh <= 0.0 && f < 0.0) f = 0.0;  // without adhesion the unloading line ends at dp

  // Dimensionally consistent dashpot (see the header comment).
  out.fn_elastic = p.f0 + f;
  out.stiffness = p.n * k_branch * std::pow(delta, p.n - 1.0);
  out.fn = out.fn_elastic + dashpot(p.damping, out.stiffness, m_eff) * delta_dot;
  out.contact_radius = std::sqrt(p.r_eff * delta);
  return out;
}

/// Tangential stiffness of EEPA: multiplier * 8 G* sqrt(R* delta) (N/m) (Hertz-Mindlin, scaled as
/// in Thakur et al. 2014). g_eff = G* (Pa).
inline double eepa_tangential_stiffness(const EepaParams& p, double g_eff, double delta) {
  return p.tangential_stiffness_multiplier * 8.0 * g_eff * std::sqrt(p.r_eff * std::max(delta, 0.0));
}

}  // namespace tdk::dem::models

// Material-pair constants, wall motion and the time-step formulas of model.hpp/contact.hpp.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tdk/core/error.hpp"
#include "tdk/dem/contact_models.hpp"
#include "tdk/dem/model.hpp"

namespace tdk::dem {

double restitution_beta(double e) { return models::hm_beta(e); }

void finalize_pair(PairParams& p) {
  p.hertz_k = 4.0 / 3.0 * p.e_star;  // Fn = (4/3) E* sqrt(R*) delta^(3/2)
  p.sn_coef = 2.0 * p.e_star;        // Sn = 2 E* sqrt(R* delta)
  p.st_coef = 8.0 * p.g_star;        // St = 8 G* sqrt(R* delta)
  // The damping role: gamma = damp_coef sqrt(S m*), e.g. -2 sqrt(5/6) beta (EDEM Hertz-Mindlin).
  p.damping = models_damping(p);
  p.damp_coef = damping_coefficient(p.damping, p.restitution);
  p.st_sn_sqrt = p.e_star > 0.0 ? std::sqrt(p.st_coef / p.sn_coef) : 0.0;
  p.interaction_gap = std::max(p.interaction_gap, models_interaction_gap(p));
}

ModelCombo combo_of(const PairParams& p) {
  // Hertz-Mindlin with none/CDT rolling has its own kernel instances (any damping law: they read
  // damp_coef; tdk's or the peer's conventions, a template flag); every other combination runs the
  // per-contact dispatch of tdk/dem/contact_models.hpp.
  if (p.normal != NormalModel::kHertz) return ModelCombo::kMixed;
  const bool peer = p.conventions == Conventions::kLiggghts;
  if (p.rolling == RollingModel::kCdt) return peer ? ModelCombo::kHertzCdtPeer : ModelCombo::kHertzCdt;
  if (p.rolling == RollingModel::kNone) return peer ? ModelCombo::kHertzNonePeer : ModelCombo::kHertzNone;
  return ModelCombo::kMixed;
}

double effective_modulus(const Material& a, const Material& b) {
  return models::effective_modulus(a.youngs_modulus, a.poisson_ratio, b.youngs_modulus, b.poisson_ratio);
}

double effective_shear_modulus(const Material& a, const Material& b) {
  return models::effective_shear_modulus(a.youngs_modulus, a.poisson_ratio, b.youngs_modulus, b.poisson_ratio);
}

void finalize_model(Model& m) {
  TDK_ASSERT(m.pairs.size() == m.materials.size() * m.materials.size());
  m.max_gap = 0.0;
  m.uses_aux = false;
  bool first = true;
  for (auto& p : m.pairs) {
    finalize_pair(p);
    m.max_gap = std::max(m.max_gap, p.interaction_gap);
    m.uses_aux = m.uses_aux || models_uses_aux(p);
    const ModelCombo c = combo_of(p);
    if (first)
      m.combo = c;
    else if (c != m.combo)
      m.combo = ModelCombo::kMixed;
    first = false;
  }
}

Vec3 WallMotion::displacement(double t) const {
  const double tm = std::clamp(t, start_s, stop_s) - start_s;
  Vec3 d = tm * velocity;
  if (frequency_hz > 0.0) d += std::sin(2.0 * std::numbers::pi * frequency_hz * t) * amplitude;
  return d;
}

Vec3 WallMotion::velocity_at(double t) const {
  Vec3 v = (t >= start_s && t < stop_s) ? velocity : Vec3{};
  if (frequency_hz > 0.0) {
    const double om = 2.0 * std::numbers::pi * frequency_hz;
    v += om * std::cos(om * t) * amplitude;
  }
  return v;
}

double rayleigh_time(const Material& mat, double radius) {
  const double g = mat.youngs_modulus / (2.0 * (1.0 + mat.poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(mat.density / g) / (0.1631 * mat.poisson_ratio + 0.8766);
}

double hertz_contact_time(double m_eff, double r_eff, double e_star, double v) {
  // Johnson 1985, sec. 11.4: t = 2 (delta*/v) int_0^1 dx / sqrt(1 - x^(5/2)), with the largest
  // overlap delta* = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5); the integral is (2/5) B(2/5, 1/2).
  const double dmax = std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
  const double integral = 0.4 * std::beta(0.4, 0.5);
  return 2.0 * integral * dmax / v;
}

}  // namespace tdk::dem

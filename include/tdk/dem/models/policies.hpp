#pragma once
// Contact laws as engine policies (the interface of tdk/dem/contact.hpp): linear spring-dashpot, JKR
// and EEPA normal laws, EPSD rolling resistance. Each wraps the pure force law of
// include/tdk/dem/models/<name>.hpp, so the engine and the closed-form tests run the same code; the
// table of tdk/dem/contact_models.hpp dispatches them.
// Per-contact history (ContactAux): JKR [0] = 1 while a neck holds; EEPA [0] = largest overlap (m);
// EPSD [1..3] = rolling spring torque (N m).
#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include "tdk/dem/contact.hpp"
#include "tdk/dem/models/eepa.hpp"
#include "tdk/dem/models/jkr.hpp"
#include "tdk/dem/models/linear.hpp"
#include "tdk/dem/models/rolling_epsd.hpp"

namespace tdk::dem {

/// Linear spring-dashpot (Cundall & Strack 1979); tangential spring kt, damped like the normal.
struct LinearNormal {
  static constexpr NormalModel kId = NormalModel::kLinear;
  static constexpr const char* kKeyword = "linear";
  static constexpr bool kUsesAux = false;
  static DampingModel default_damping(const PairParams&) { return DampingModel::kLinear; }
  static double interaction_gap(const PairParams&) { return 0.0; }
  static bool touching(const PairParams&, double delta, double, const double*) { return delta > 0.0; }
  static NormalOut eval(const PairParams& p, const NormalIn& in, double*) {
    models::LinearParams q = p.linear;
    q.damping = p.damp_coef;
    const models::NormalForce f = models::linear_normal(q, in.delta, in.delta_dot, in.m_eff);
    NormalOut o;
    o.fn = f.fn;
    o.fn_elastic = f.fn_elastic;
    o.kt = q.kt;
    o.ct = models::linear_tangential_damping(q, in.m_eff);
    o.mu_load = std::fabs(o.fn);
    o.kn = q.kn;
    return o;
  }
  static double energy(const PairParams& p, double delta, double, const double*) {
    return delta > 0.0 ? 0.5 * p.linear.kn * delta * delta : 0.0;
  }
  static void reset(double*) {}
};

/// JKR (Johnson et al. 1971) with W = p.jkr.work_of_adhesion; tangential as Hertz-Mindlin with
/// St = 8 G* a; Coulomb load fn + 2 Fc (Thornton & Yin 1991: friction vanishes at pull-off).
struct JkrNormal {
  static constexpr NormalModel kId = NormalModel::kJkr;
  static constexpr const char* kKeyword = "jkr";
  static constexpr bool kUsesAux = true;
  static DampingModel default_damping(const PairParams&) { return DampingModel::kHertzMindlin; }
  static models::JkrParams params(const PairParams& p, double r_eff) {
    models::JkrParams q = p.jkr;
    q.e_eff = p.e_star;
    q.r_eff = r_eff;
    q.damping = p.damp_coef;
    return q;
  }
  /// A neck holds out to a gap |delta_c|, largest for the largest R* (p.jkr.r_eff), so the neighbour
  /// list must reach that far.
  static double interaction_gap(const PairParams& p) {
    if (!(p.jkr.r_eff > 0.0 && p.e_star > 0.0)) return 0.0;
    models::JkrParams q = p.jkr;
    q.e_eff = p.e_star;
    return -models::jkr_break_overlap(q);
  }
  static bool touching(const PairParams& p, double delta, double r_eff, const double* aux) {
    if (aux && aux[0] != 0.0) return delta >= models::jkr_break_overlap(params(p, r_eff));
    return delta > 0.0;
  }
  static NormalOut eval(const PairParams& p, const NormalIn& in, double* aux) {
    const models::JkrParams q = params(p, in.r_eff);
    models::JkrState st{aux && aux[0] != 0.0};
    const models::NormalForce f = models::jkr_normal(q, st, in.delta, in.delta_dot, in.m_eff);
    if (aux) aux[0] = st.bonded ? 1.0 : 0.0;
    NormalOut o;
    o.fn = f.fn;
    o.fn_elastic = f.fn_elastic;
    o.kt = p.st_coef * f.contact_radius;  // St = 8 G* a
    o.ct = models::dashpot(p.damp_coef, o.kt, in.m_eff);
    o.mu_load = std::max(0.0, f.fn + 2.0 * models::jkr_pull_off_force(q));
    o.kn = f.stiffness;
    return o;
  }
  /// Work done on the contact from a = 0 (delta = 0) to its present radius, integral of F d(delta)
  /// in closed form: 8E*a^5/(15R^2) - (4/21)(E*/R) s a^3.5 - (4/7) sqrt(8 pi W E*)/R a^3.5 + pi W a^2,
  /// s = sqrt(2 pi W / E*) (J). Negative inside the adhesive range.
  static double energy(const PairParams& p, double delta, double r_eff, const double* aux) {
    if (!touching(p, delta, r_eff, aux)) return 0.0;
    const models::JkrParams q = params(p, r_eff);
    const double a = models::jkr_contact_radius(q, delta), w = q.work_of_adhesion, e = q.e_eff, r = q.r_eff;
    const double pi = std::numbers::pi, a35 = std::pow(a, 3.5);
    return 8.0 * e * std::pow(a, 5) / (15.0 * r * r) - 4.0 / 21.0 * e / r * std::sqrt(2.0 * pi * w / e) * a35 -
           4.0 / 7.0 * std::sqrt(8.0 * pi * w * e) / r * a35 + pi * w * a * a;
  }
  static void reset(double* aux) {
    if (aux) aux[0] = 0.0;
  }
};

/// EEPA (Thakur et al. 2014). k1 from the study, or when 0: (4/3) E* sqrt(R*) for n = 3/2 and
/// 2 E* R* for n = 1 (LIGGGHTS normal_model_edinburgh). Coulomb load fn - f_min (>= 0), so friction
/// acts in tension down to the pull-off force (as Lokisphere/LIGGGHTS-EEPA).
struct EepaNormal {
  static constexpr NormalModel kId = NormalModel::kEepa;
  static constexpr const char* kKeyword = "eepa";
  static constexpr bool kUsesAux = true;
  /// Linear-oscillator damping for the linear law (n = 1), Hertz-Mindlin otherwise (eepa.hpp).
  static DampingModel default_damping(const PairParams& p) {
    return p.eepa.n == 1.0 ? DampingModel::kLinear : DampingModel::kHertzMindlin;
  }
  static double interaction_gap(const PairParams&) { return 0.0; }
  static models::EepaParams params(const PairParams& p, double r_eff) {
    models::EepaParams q = p.eepa;
    q.r_eff = r_eff;
    q.damping = p.damp_coef;
    if (!(q.k1 > 0.0)) q.k1 = q.n == 1.0 ? 2.0 * p.e_star * r_eff : 4.0 / 3.0 * p.e_star * std::sqrt(r_eff);
    return q;
  }
  static bool touching(const PairParams&, double delta, double, const double*) { return delta > 0.0; }
  static NormalOut eval(const PairParams& p, const NormalIn& in, double* aux) {
    const models::EepaParams q = params(p, in.r_eff);
    models::EepaState st{aux ? aux[0] : 0.0};
    models::EepaAdhesion adh;
    const models::NormalForce f = models::eepa_normal(q, st, in.delta, in.delta_dot, in.m_eff, &adh);
    if (aux) aux[0] = st.delta_max;
    NormalOut o;
    o.fn = f.fn;
    o.fn_elastic = f.fn_elastic;
    o.kt = models::eepa_tangential_stiffness(q, p.g_star, in.delta);
    o.ct = models::dashpot(p.damp_coef, o.kt, in.m_eff);
    const double f_min = q.f0 - adh.drop;  // the adhesion of the updated history, as eepa_normal found it
    o.mu_load = std::max(0.0, f.fn - f_min);
    o.kn = f.stiffness;
    return o;
  }
  /// Recoverable elastic energy on the unloading line, k2 [(d^(n+1) - dp^(n+1))/(n+1) - dp^n (d - dp)]
  /// for d > dp (J); the constant f0 and the adhesive branch are not counted.
  static double energy(const PairParams& p, double delta, double r_eff, const double* aux) {
    if (delta <= 0.0) return 0.0;
    const models::EepaParams q = params(p, r_eff);
    const double dp = models::eepa_plastic_overlap(q, std::max(aux ? aux[0] : 0.0, delta));
    if (delta <= dp) return 0.0;
    const double n = q.n;
    return q.k2() * ((std::pow(delta, n + 1) - std::pow(dp, n + 1)) / (n + 1) - std::pow(dp, n) * (delta - dp));
  }
  static void reset(double* aux) {
    if (aux) aux[0] = 0.0;
  }
};

/// EPSD rolling resistance (Ai et al. 2011, type C), spring torque in aux[1..3].
struct EpsdRolling {
  static constexpr RollingModel kId = RollingModel::kEpsd;
  static constexpr const char* kKeyword = "epsd";
  static constexpr bool kUsesAux = true;
  static Vec3 torque(const PairParams& p, const RollingIn& in, double* aux) {
    if (!aux) return {};
    Eigen::Vector3d mk(aux[1], aux[2], aux[3]);
    // Keep the stored torque in the tangent plane (same magnitude), as the tangential history.
    const Eigen::Vector3d n(in.n.x, in.n.y, in.n.z);
    const double m2 = mk.squaredNorm();
    if (m2 > 0.0) {
      const Eigen::Vector3d mp = mk - mk.dot(n) * n;
      mk = mp.squaredNorm() > 0.0 ? Eigen::Vector3d(std::sqrt(m2 / mp.squaredNorm()) * mp) : Eigen::Vector3d::Zero();
    }
    const Eigen::Vector3d w(in.w_rel.x, in.w_rel.y, in.w_rel.z);
    const Eigen::Vector3d wr = w - w.dot(n) * n;
    const double kr = models::epsd_stiffness(p.epsd, in.kn, in.r_eff);
    const Eigen::Vector3d t = models::epsd_torque(p.epsd, mk, wr, in.dt, kr, in.i_roll, in.fn_elastic, in.r_eff);
    aux[1] = mk.x();
    aux[2] = mk.y();
    aux[3] = mk.z();
    return {t.x(), t.y(), t.z()};
  }
};

}  // namespace tdk::dem

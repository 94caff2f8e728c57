#pragma once
// The contact interface of the DEM engine: what a material pair's contact model is, what a contact
// remembers between steps, and the one function that turns a contact's geometry and kinematics into
// forces and torques. Particle–particle and particle–wall contacts both go through
// `contact_forces<Normal, Rolling>()`, so a model written once serves both.
//
// ---------------------------------------------------------------------------------------------
// HOW A MODEL PLUGS IN (for the dem-models branch: JKR, EEPA, linear, EPSD, bonds)
// ---------------------------------------------------------------------------------------------
// 1. The force law itself is a pure function in include/tdk/dem/models/<name>.hpp (no engine types
//    needed). Here, wrap it in a *policy*: a struct with static members, like HertzNormal below:
//      static constexpr bool kUsesAux;        // true: the model keeps per-contact history in `aux`
//      static bool touching(const PairParams&, double delta, double r_eff, const double* aux);
//                                             // is the contact active? (JKR: down to -delta_c, hysteretic)
//      static NormalOut eval(const PairParams&, const NormalIn&, double* aux);  // forces + stiffnesses
//      static double energy(const PairParams&, double delta, double r_eff, const double* aux);  // J
//      static void reset(double* aux);        // the contact opened: forget history
//    A rolling model is a policy with `static Vec3 torque(const PairParams&, const RollingIn&, double* aux)`
//    (the torque on body i; body j gets the opposite), like CdtRolling.
// 2. Add the enum value (NormalModel / RollingModel), the model's parameters as a member of
//    PairParams (in the block marked "dem-models"), and, when the model acts at a gap (JKR), set
//    `PairParams::interaction_gap` so the neighbour list reaches that far.
// 3. Add one `case` per (normal, rolling) combination to `dispatch_pair_kernel()` in
//    src/dem/forces.cpp: each combination is its own template instance, so Hertz–Mindlin + CDT stays
//    free of model branches in the hot loop. A study whose pairs all use one combination runs that
//    instance alone; a study mixing combinations runs the per-contact switch (`kMixed`).
// 4. Per-contact history: `ContactAux` has kAuxDoubles doubles per list entry, allocated only when
//    a pair's model has kUsesAux (Hertz–Mindlin + CDT never touches it). It survives every neighbour-
//    list rebuild and re-sort exactly like the tangential history (src/dem/neighbor.cpp remaps both).
//    Slots: EEPA [0] = largest overlap, [1] = plastic overlap; JKR [0] = 1 while in contact;
//    EPSD [1..3] = the rolling spring torque (shared by any normal model). Grow kAuxDoubles if needed.
// 5. Study-file keys: every pair key is parsed in ONE function, `parse_pair_models()` in
//    src/dem/spec.cpp, in the block marked "model keys". Add a model's keys there (units in names:
//    `surface_energy_J_per_m2`, `kn_N_per_m`), nowhere else.
// 6. Bonds (Potyondy & Cundall 2004) are not neighbour-list contacts: they are a persistent list
//    with their own state, computed by a separate pass `add_bond_forces()` hooked into step() in
//    src/dem/engine.cpp (it must add forces in a fixed order: serially over the bond list, or per
//    fixed block, never in thread order). Triangle-mesh walls likewise join the wall pass in
//    src/dem/forces.cpp (`wall_contacts()`), calling contact_forces() with r_j = 0.
// ---------------------------------------------------------------------------------------------
//
// Conventions (the same as include/tdk/dem/models/common.hpp on the dem-models branch):
//   n points from body j to body i (unit); overlap delta > 0 when interpenetrating (m);
//   delta_dot = d(delta)/dt > 0 while approaching (m/s); normal force fn > 0 repulsive (N);
//   the forces returned act on body i; body j gets -f.
#include <cstdint>
#include <numbers>

#include "tdk/dem/models/eepa.hpp"
#include "tdk/dem/models/jkr.hpp"
#include "tdk/dem/models/linear.hpp"
#include "tdk/dem/models/rolling_epsd.hpp"
#include "tdk/dem/vec3.hpp"

namespace tdk::dem {

/// The normal (elastic + damping + adhesion) law of a material pair.
enum class NormalModel : std::uint8_t { kHertz, kLinear, kJkr, kEepa };
/// The rolling-resistance law of a material pair.
enum class RollingModel : std::uint8_t { kNone, kCdt, kEpsd };
/// Whose definitions of the finer terms a pair uses (docs/dem-models.md, "tdk and LIGGGHTS-PUBLIC,
/// term by term"). kTdk: lever arms r, the history turned into the tangent plane at its length, the
/// Coulomb limit on spring + dashpot, the CDT torque of full size whenever the pair rolls. kLiggghts:
/// LIGGGHTS-PUBLIC 3.8's pair gran / wall/gran: lever arms r - delta/2, the history projected onto the
/// tangent plane, the Coulomb test on the spring alone (the dashpot only while sticking), the CDT
/// torque divided by the whole relative spin |w_i - w_j| before its twisting part is removed.
enum class Conventions : std::uint8_t { kTdk, kLiggghts };

/// Number of per-contact history doubles a model may keep besides the tangential displacement.
inline constexpr int kAuxDoubles = 4;
struct ContactAux {
  double v[kAuxDoubles] = {};
};

/// Everything about the contact between material a and material b, SI. Immutable during a run;
/// the derived members are filled by `finalize_pair()` (src/dem/model.cpp) from the inputs above them.
struct PairParams {
  NormalModel normal = NormalModel::kHertz;
  RollingModel rolling = RollingModel::kNone;
  Conventions conventions = Conventions::kTdk;
  // Inputs (study file).
  double restitution = 0.5;       ///< normal coefficient of restitution e in (0, 1]
  double friction = 0.5;          ///< sliding friction coefficient mu >= 0
  double rolling_friction = 0.0;  ///< rolling friction coefficient mu_r >= 0 (CDT)
  double e_star = 0.0;            ///< effective Young's modulus E* (Pa)
  double g_star = 0.0;            ///< effective shear modulus G* (Pa)
  double interaction_gap = 0.0;   ///< largest gap (m) at which the contact still acts (0: touching only)

  // Derived (finalize_pair).
  double hertz_k = 0.0;       ///< (4/3) E* (Pa): f = hertz_k sqrt(R* delta) delta
  double sn_coef = 0.0;       ///< 2 E* (Pa): Sn = sn_coef sqrt(R* delta)
  double st_coef = 0.0;       ///< 8 G* (Pa): St = st_coef sqrt(R* delta)
  double damp_coef = 0.0;     ///< -2 sqrt(5/6) beta >= 0: gamma = damp_coef sqrt(S m*)
  double st_sn_sqrt = 0.0;    ///< sqrt(St / Sn) = sqrt(4 G* / E*), so gamma_t = gamma_n st_sn_sqrt

  // ---- dem-models: parameters of further models (policies in tdk/dem/models/policies.hpp) ----
  models::LinearParams linear;  ///< kLinear: kn, kt, ...; its restitution is taken from `restitution`
  models::JkrParams jkr;        ///< kJkr: work_of_adhesion; e_eff/restitution come from the pair, and
                                ///< r_eff = the largest R* expected (m), used only to size interaction_gap
  models::EepaParams eepa;      ///< kEepa: k1 (0: from E*), plasticity_ratio, n, chi, f0, surface_energy, ...
  models::EpsdParams epsd;      ///< kEpsd: mu_r, eta_r, f_full
};

/// beta = ln e / sqrt(ln^2 e + pi^2) (Tsuji et al. 1992, as EDEM and LIGGGHTS write it). 0 < e <= 1.
double restitution_beta(double restitution);

/// Fills the derived members of `p` from its inputs.
void finalize_pair(PairParams& p);

/// What the kernel tells a normal model about one contact.
struct NormalIn {
  double delta;      ///< overlap (m)
  double delta_dot;  ///< overlap rate (m/s), > 0 approaching
  double r_eff;      ///< effective radius R* (m)
  double m_eff;      ///< effective mass m* (kg)
};

/// What a normal model returns.
struct NormalOut {
  double fn;          ///< total normal force (N), > 0 repulsive
  double fn_elastic;  ///< non-dissipative part (N), used by CDT rolling
  double kt;          ///< tangential stiffness (N/m)
  double ct;          ///< tangential damping (N s/m)
  double mu_load;     ///< the normal load the Coulomb limit multiplies (N, >= 0)
  double kn = 0.0;    ///< tangent normal stiffness (N/m), for EPSD rolling
};

/// Hertz normal force with damping from restitution; Mindlin no-slip tangential stiffness
/// (Hertz 1882; Mindlin 1949; Tsuji et al. 1992; the form of EDEM's "Hertz-Mindlin (no slip)").
struct HertzNormal {
  static constexpr bool kUsesAux = false;
  static bool touching(const PairParams&, double delta, double, const double*) { return delta > 0.0; }
  static NormalOut eval(const PairParams& p, const NormalIn& in, double*) {
    const double a = std::sqrt(in.r_eff * in.delta);  // contact radius, a = sqrt(R* delta)
    const double sn = p.sn_coef * a;                    // Sn = 2 E* sqrt(R* delta)
    const double gn = p.damp_coef * std::sqrt(sn * in.m_eff);  // 2 sqrt(5/6) |beta| sqrt(Sn m*)
    NormalOut o;
    o.fn_elastic = p.hertz_k * a * in.delta;           // (4/3) E* sqrt(R*) delta^(3/2)
    o.fn = o.fn_elastic + gn * in.delta_dot;
    o.kt = p.st_coef * a;                               // St = 8 G* sqrt(R* delta)
    o.ct = gn * p.st_sn_sqrt;                           // 2 sqrt(5/6) |beta| sqrt(St m*)
    o.mu_load = std::fabs(o.fn);
    o.kn = sn;                                          // dF/d(delta) = 2 E* sqrt(R* delta)
    return o;
  }
  /// Elastic energy of the Hertz spring, (8/15) E* sqrt(R*) delta^(5/2) = (2/5) f delta (J).
  static double energy(const PairParams& p, double delta, double r_eff, const double*) {
    if (delta <= 0.0) return 0.0;
    return 0.4 * p.hertz_k * std::sqrt(r_eff * delta) * delta * delta;
  }
  static void reset(double*) {}
};

/// What the kernel tells a rolling model.
struct RollingIn {
  Vec3 n;             ///< contact normal (unit, j to i)
  Vec3 w_rel;         ///< relative angular velocity w_i - w_j (rad/s)
  double fn_elastic;  ///< elastic normal force (N)
  double r_eff;       ///< effective radius (m)
  double dt;          ///< time step (s)
  double kn;          ///< tangent normal stiffness (N/m), from the normal model
  double i_roll;      ///< rolling inertia (kg m^2): 5.6 m* R*^2 between spheres (exact for equal
                      ///< spheres, Ai et al. 2011 eq. 20), 1.4 m R^2 against a wall
  bool whole_spin = false;  ///< CDT divides by |w_rel| instead of |w_perp| (Conventions::kLiggghts)
};

struct NoRolling {
  static constexpr bool kUsesAux = false;
  static Vec3 torque(const PairParams&, const RollingIn&, double*) { return {}; }
};

/// Constant directional torque, tau_i = -mu_r f_el R* w_perp / |w_perp| with w_perp the relative
/// angular velocity in the tangent plane (LIGGGHTS `rolling_friction cdt`; EDEM's type A after
/// Sakaguchi et al. 1993, with R* in place of R_i). No torque while the bodies do not roll.
struct CdtRolling {
  static constexpr bool kUsesAux = false;
  static Vec3 torque(const PairParams& p, const RollingIn& in, double*) {
    const Vec3 w = in.w_rel - dot(in.w_rel, in.n) * in.n;
    const double w2 = in.whole_spin ? norm2(in.w_rel) : norm2(w);
    if (w2 <= 0.0) return {};
    const double s = -p.rolling_friction * in.fn_elastic * in.r_eff / std::sqrt(w2);
    return s * w;
  }
};

/// Geometry and kinematics of one contact, as the kernel computes them.
struct ContactIn {
  Vec3 n;          ///< unit normal from j to i
  double delta;    ///< overlap (m)
  double r_i;      ///< lever arm from i's centre to the contact point (m)
  double r_j;      ///< the same for j (m); 0 for a wall (its contact point moves with v_j)
  double r_eff;    ///< effective radius (m)
  double m_eff;    ///< effective mass (kg)
  Vec3 v_rel;      ///< v_i - v_j at the centres (m/s)
  Vec3 w_i, w_j;   ///< angular velocities (rad/s); w_j = 0 for a translating wall
};

/// Forces of one contact: on i (f, t_i) and the torque on j (t_j); j's force is -f.
struct ContactOut {
  Vec3 f;
  Vec3 t_i;
  Vec3 t_j;
};

/// One step of one contact: normal law, tangential spring-dashpot on the history `shear`
/// (rotated into the current tangent plane, then incremented by v_t dt, capped by Coulomb's
/// mu * load with the history rescaled to the capped force), and rolling torque.
/// `shear` (m) is the tangential displacement of i relative to j; `aux` the model's history.
template <class Normal, class Rolling>
[[gnu::always_inline]] inline ContactOut contact_forces(const PairParams& p, const ContactIn& c, double dt, Vec3& shear, double* aux) {
  // Lever arms from the centres to the contact point: r (tdk), or r - delta/2, the middle of the
  // overlap, for spheres and walls alike (LIGGGHTS surface_model_default.h). A wall has none.
  const bool peer = p.conventions == Conventions::kLiggghts;
  const double arm_i = peer ? c.r_i - 0.5 * c.delta : c.r_i;
  const double arm_j = peer ? (c.r_j > 0.0 ? c.r_j - 0.5 * c.delta : 0.0) : c.r_j;
  // Relative velocity of the contact points: v_i + w_i x (-arm_i n) - v_j - w_j x (arm_j n).
  const Vec3 vc = c.v_rel - cross(arm_i * c.w_i + arm_j * c.w_j, c.n);
  const double vn = dot(vc, c.n);
  const Vec3 vt = vc - vn * c.n;

  const NormalOut no = Normal::eval(p, NormalIn{c.delta, -vn, c.r_eff, c.m_eff}, aux);

  Vec3 ft;
  const double lim = p.friction * no.mu_load;
  if (!peer) {
    // Tangential history: keep its length, turn it into the current tangent plane, add v_t dt.
    const double s2 = norm2(shear);
    if (s2 > 0.0) {
      const Vec3 sp = shear - dot(shear, c.n) * c.n;
      const double sp2 = norm2(sp);
      shear = sp2 > 0.0 ? std::sqrt(s2 / sp2) * sp : Vec3{};
    }
    shear += dt * vt;
    ft = -no.kt * shear - no.ct * vt;
    const double ft2 = norm2(ft);
    if (ft2 > lim * lim) {
      // Coulomb: slide at the limit; the spring alone carries it (Cundall & Strack 1979).
      ft *= lim / std::sqrt(ft2);
      shear = no.kt > 0.0 ? (-1.0 / no.kt) * ft : Vec3{};
    }
  } else {
    // LIGGGHTS tangential_model_history.h: add v_t dt, then project onto the tangent plane (the
    // history shortens as the normal turns); the Coulomb test on the spring force alone; the dashpot
    // only while sticking, so a sticking contact may carry more than mu |Fn|.
    shear += dt * vt;
    shear -= dot(shear, c.n) * c.n;
    ft = -no.kt * shear;
    const double fs2 = norm2(ft);
    if (fs2 > lim * lim) {
      ft *= lim / std::sqrt(fs2);
      shear = no.kt > 0.0 ? (-1.0 / no.kt) * ft : Vec3{};
    } else {
      ft -= no.ct * vt;
    }
  }

  ContactOut o;
  o.f = no.fn * c.n + ft;
  // Torques of the tangential force about each centre: arms -arm_i n and +arm_j n.
  const Vec3 nxf = cross(c.n, ft);
  o.t_i = -arm_i * nxf;
  o.t_j = -arm_j * nxf;
  const double i_roll = (c.r_j > 0.0 ? 5.6 : 1.4) * c.m_eff * c.r_eff * c.r_eff;
  const Vec3 tr =
      Rolling::torque(p, RollingIn{c.n, c.w_i - c.w_j, no.fn_elastic, c.r_eff, dt, no.kn, i_roll, peer}, aux);
  o.t_i += tr;
  o.t_j -= tr;
  return o;
}

/// The (normal, rolling) combination of a pair, one template instance each (see dispatch above).
enum class ModelCombo : std::uint8_t { kHertzNone, kHertzCdt, kMixed, kHertzNonePeer, kHertzCdtPeer };
ModelCombo combo_of(const PairParams& p);
/// Does the pair's model keep ContactAux history? (Add each new model's kUsesAux in model.cpp.)
bool pair_uses_aux(const PairParams& p);

}  // namespace tdk::dem

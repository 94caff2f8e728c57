#pragma once
// The contact interface of the DEM engine: what a material pair's contact model is, what a contact
// remembers between steps, and the one function that turns a contact's geometry and kinematics into
// forces and torques. Particle–particle and particle–wall contacts both go through
// `contact_forces<Normal, Rolling>()`, so a model written once serves both.
//
// HOW A MODEL PLUGS IN
// A contact is split by role, as LAMMPS GRANULAR splits it: the normal law (elastic force, adhesion,
// the stiffnesses the other roles use), the damping law (the dashpot coefficient from the restitution,
// models/common.hpp), the tangential law (the Coulomb-capped spring, models/tangential.hpp) and the
// rolling law. Each normal and rolling law is a policy, a struct of static members, in one file:
//   static constexpr NormalModel kId; static constexpr const char* kKeyword;   // "hertz": study key value
//   static constexpr bool kUsesAux;        // true: the model keeps per-contact history in `aux`
//   static bool touching(const PairParams&, double delta, double r_eff, const double* aux);
//   static NormalOut eval(const PairParams&, const NormalIn&, double* aux);  // forces + stiffnesses
//   static double energy(const PairParams&, double delta, double r_eff, const double* aux);  // J
//   static void reset(double* aux);        // the contact opened: forget history
//   static DampingModel default_damping(const PairParams&);  // when the study names none
//   static double interaction_gap(const PairParams&);        // > 0 when it acts across a gap (JKR)
// (a rolling law: kId, kKeyword, kUsesAux and `static Vec3 torque(const PairParams&, const RollingIn&,
// double* aux)`, the torque on body i). Adding a law takes its file, its enum value, its parameters as
// a member of PairParams, and one entry in the table of tdk/dem/contact_models.hpp, which dispatches
// every (normal, rolling) pair. Its study keys are read in parse_pair_models() (src/dem/spec.cpp).
// Hertz-Mindlin with no or CDT rolling also has a batched kernel instance (src/dem/forces.cpp).
// Per-contact history: ContactAux has kAuxDoubles doubles per list entry, allocated only when a pair's
// model has kUsesAux; it survives every neighbour-list rebuild like the tangential history. Slots:
// EEPA [0] = largest overlap; JKR [0] = 1 while in contact; EPSD [1..3] = the rolling spring torque.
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
#include "tdk/dem/models/tangential.hpp"
#include "tdk/dem/vec3.hpp"

namespace tdk::dem {

/// The normal (elastic + damping + adhesion) law of a material pair.
enum class NormalModel : std::uint8_t { kHertz, kLinear, kJkr, kEepa };
/// The rolling-resistance law of a material pair.
enum class RollingModel : std::uint8_t { kNone, kCdt, kEpsd };
/// The damping law of a material pair (models/common.hpp); kAuto: the normal law's default.
enum class DampingModel : std::uint8_t { kHertzMindlin, kLinear, kAuto };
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
  DampingModel damping = DampingModel::kAuto;  ///< finalize_pair resolves kAuto to the normal law's default
  Conventions conventions = Conventions::kTdk;
  // Inputs (study file).
  double restitution = 0.5;       ///< normal coefficient of restitution e in (0, 1]
  double friction = 0.5;          ///< sliding friction coefficient mu >= 0
  double rolling_friction = 0.0;  ///< rolling friction coefficient mu_r >= 0 (CDT)
  double e_star = 0.0;            ///< effective Young's modulus E* (Pa)
  double g_star = 0.0;            ///< effective shear modulus G* (Pa)
  double interaction_gap = 0.0;   ///< largest gap (m) at which the contact still acts (0: touching only)

  // Derived (finalize_pair).
  double hertz_k = 0.0;  ///< (4/3) E* (Pa): f = hertz_k sqrt(R* delta) delta
  double sn_coef = 0.0;  ///< 2 E* (Pa): Sn = sn_coef sqrt(R* delta)
  double st_coef = 0.0;  ///< 8 G* (Pa): St = st_coef sqrt(R* delta)
  double damp_coef =
      0.0;  ///< the damping law's c >= 0: gamma = damp_coef sqrt(S m*) (-2 sqrt(5/6) beta for Hertz-Mindlin)
  double st_sn_sqrt = 0.0;  ///< sqrt(St / Sn) = sqrt(4 G* / E*), so gamma_t = gamma_n st_sn_sqrt

  // ---- dem-models: parameters of further models (policies in tdk/dem/models/policies.hpp) ----
  models::LinearParams linear;  ///< kLinear: kn, kt, ...; its damping is taken from `damp_coef`
  models::JkrParams jkr;        ///< kJkr: work_of_adhesion; e_eff/damping come from the pair, and
                                ///< r_eff = the largest R* expected (m), used only to size interaction_gap
  models::EepaParams eepa;      ///< kEepa: k1 (0: from E*), plasticity_ratio, n, chi, f0, surface_energy, ...
  models::EpsdParams epsd;      ///< kEpsd: mu_r, eta_r, f_full
};

/// beta = ln e / sqrt(ln^2 e + pi^2) (Tsuji et al. 1992, as EDEM and LIGGGHTS write it). 0 < e <= 1.
double restitution_beta(double restitution);

/// Fills the derived members of `p` from its inputs (and resolves damping kAuto).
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
  static constexpr NormalModel kId = NormalModel::kHertz;
  static constexpr const char* kKeyword = "hertz";
  static constexpr bool kUsesAux = false;
  static DampingModel default_damping(const PairParams&) { return DampingModel::kHertzMindlin; }
  static double interaction_gap(const PairParams&) { return 0.0; }
  static bool touching(const PairParams&, double delta, double, const double*) { return delta > 0.0; }
  static NormalOut eval(const PairParams& p, const NormalIn& in, double*) {
    const double a = std::sqrt(in.r_eff * in.delta);               // contact radius, a = sqrt(R* delta)
    const double sn = p.sn_coef * a;                               // Sn = 2 E* sqrt(R* delta)
    const double gn = models::dashpot(p.damp_coef, sn, in.m_eff);  // 2 sqrt(5/6) |beta| sqrt(Sn m*)
    NormalOut o;
    o.fn_elastic = p.hertz_k * a * in.delta;  // (4/3) E* sqrt(R*) delta^(3/2)
    o.fn = o.fn_elastic + gn * in.delta_dot;
    o.kt = p.st_coef * a;      // St = 8 G* sqrt(R* delta)
    o.ct = gn * p.st_sn_sqrt;  // 2 sqrt(5/6) |beta| sqrt(St m*)
    o.mu_load = std::fabs(o.fn);
    o.kn = sn;  // dF/d(delta) = 2 E* sqrt(R* delta)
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
  Vec3 n;                   ///< contact normal (unit, j to i)
  Vec3 w_rel;               ///< relative angular velocity w_i - w_j (rad/s)
  double fn_elastic;        ///< elastic normal force (N)
  double r_eff;             ///< effective radius (m)
  double dt;                ///< time step (s)
  double kn;                ///< tangent normal stiffness (N/m), from the normal model
  double i_roll;            ///< rolling inertia (kg m^2): 5.6 m* R*^2 between spheres (exact for equal
                            ///< spheres, Ai et al. 2011 eq. 20), 1.4 m R^2 against a wall
  bool whole_spin = false;  ///< CDT divides by |w_rel| instead of |w_perp| (Conventions::kLiggghts)
};

struct NoRolling {
  static constexpr RollingModel kId = RollingModel::kNone;
  static constexpr const char* kKeyword = "none";
  static constexpr bool kUsesAux = false;
  static Vec3 torque(const PairParams&, const RollingIn&, double*) { return {}; }
};

/// Constant directional torque, tau_i = -mu_r f_el R* w_perp / |w_perp| with w_perp the relative
/// angular velocity in the tangent plane (LIGGGHTS `rolling_friction cdt`; EDEM's type A after
/// Sakaguchi et al. 1993, with R* in place of R_i). No torque while the bodies do not roll.
struct CdtRolling {
  static constexpr RollingModel kId = RollingModel::kCdt;
  static constexpr const char* kKeyword = "cdt";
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
  Vec3 n;         ///< unit normal from j to i
  double delta;   ///< overlap (m)
  double r_i;     ///< lever arm from i's centre to the contact point (m)
  double r_j;     ///< the same for j (m); 0 for a wall (its contact point moves with v_j)
  double r_eff;   ///< effective radius (m)
  double m_eff;   ///< effective mass (kg)
  Vec3 v_rel;     ///< v_i - v_j at the centres (m/s)
  Vec3 w_i, w_j;  ///< angular velocities (rad/s); w_j = 0 for a translating wall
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
[[gnu::always_inline]] inline ContactOut contact_forces(const PairParams& p, const ContactIn& c, double dt, Vec3& shear,
                                                        double* aux) {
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

  // Tangential role: tdk's (the history turned into the current tangent plane, then the spring and
  // dashpot capped together) or the peer's (models/tangential.hpp).
  const double lim = p.friction * no.mu_load;
  Vec3 ft;
  if (!peer) {
    models::rotate_history(shear, c.n);
    ft = models::tangential_force(shear, vt, dt, no.kt, no.ct, lim);
  } else {
    ft = models::tangential_force_spring_tested(shear, c.n, vt, dt, no.kt, no.ct, lim);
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

/// The kernel a pair runs in: the batched Hertz-Mindlin instances (no or CDT rolling; with tdk's or
/// the peer's conventions), or the per-contact dispatch of contact_models.hpp for every other pair.
enum class ModelCombo : std::uint8_t { kHertzNone, kHertzCdt, kMixed, kHertzNonePeer, kHertzCdtPeer };
ModelCombo combo_of(const PairParams& p);

}  // namespace tdk::dem

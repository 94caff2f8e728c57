// Contact force laws of tdk::dem::models against closed forms: linear spring-dashpot restitution and
// duration, JKR pull-off and branches, EEPA loading/unloading/adhesion and plastic overlap, the
// dimensional consistency of EEPA's dashpot, oblique impact regimes, EPSD rolling deceleration.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <numbers>

#include "tdk/dem/models/eepa.hpp"
#include "tdk/dem/models/jkr.hpp"
#include "tdk/dem/models/linear.hpp"
#include "tdk/dem/models/rolling_epsd.hpp"
#include "tdk/dem/models/tangential.hpp"

namespace m = tdk::dem::models;
using Eigen::Vector3d;
using tdk::dem::Vec3;
constexpr double kPi = std::numbers::pi;

namespace {

// A binary normal impact in the relative coordinate: m* delta'' = -fn(delta, delta'). Semi-implicit
// Euler with `steps_per_unit` steps per `t_scale`: first order, so 2e4 steps per collision time keep
// the integration error near 1e-4, far below the tolerances used here.
struct ImpactResult {
  double rebound_speed = 0.0;  // m/s, separation speed when the force first returns to zero
  double duration = 0.0;       // s
  double delta_max = 0.0;      // m
  double delta_end = 0.0;      // m, overlap when the force vanished (plastic dent for EEPA)
};
// until_separation: the impact ends when delta returns to 0 (else already when the force vanishes
// while separating, as for a plastic dent).
ImpactResult normal_impact(double v0, double m_eff, double t_scale, const std::function<double(double, double)>& fn,
                           bool until_separation = false) {
  const double dt = t_scale / 2e4;
  double d = 0.0, v = v0, t = 0.0;
  ImpactResult r;
  for (int i = 0; i < 10000000; ++i) {
    const double f = (d > 0.0) ? fn(d, v) : 0.0;
    v -= f / m_eff * dt;
    d += v * dt;
    t += dt;
    r.delta_max = std::max(r.delta_max, d);
    if (v < 0.0 && (d <= 0.0 || (!until_separation && t > dt * 10 && f <= 0.0 && fn(d, v) <= 0.0))) {
      r.rebound_speed = -v;
      r.duration = t;
      r.delta_end = d;
      return r;
    }
  }
  ADD_FAILURE() << "impact did not end";
  return r;
}

// A sphere against the plane z = 0 (outward normal +z) with a normal law, a tangential spring and an
// optional rolling torque; symplectic Euler on translation and rotation.
struct Sphere {
  double r, mass, inertia;
  Vector3d x, v, w;
};
struct WallLaws {
  std::function<double(double, double)> normal;  // (delta, delta_dot) -> fn
  double kt = 0.0, ct = 0.0, mu = 0.0;
  std::function<Vector3d(const Vector3d& omega_r, double fn, double dt)> rolling;  // torque on sphere
  Vector3d gravity = Vector3d::Zero();
};
// Advances one step; returns whether the sphere touches the wall.
bool wall_step(Sphere& s, const WallLaws& law, Vector3d& xi, double dt, bool* sliding = nullptr) {
  const Vector3d n(0, 0, 1);
  const double delta = s.r - s.x.z();
  Vector3d f = s.mass * law.gravity, tq = Vector3d::Zero();
  const bool touching = delta > 0.0;
  if (touching) {
    const Vector3d arm = -s.r * n;
    const Vector3d vc = s.v + s.w.cross(arm);
    const double dd = -vc.dot(n);  // approach rate
    const double fn = law.normal(delta, dd);
    const Vector3d vt = vc - vc.dot(n) * n;
    bool sl = false;
    // The engine's tangential role (contact_forces runs the same function on Vec3).
    Vec3 shear{xi.x(), xi.y(), xi.z()};
    const Vec3 ftv =
        m::tangential_force(shear, Vec3{vt.x(), vt.y(), vt.z()}, dt, law.kt, law.ct, law.mu * std::abs(fn), &sl);
    xi = Vector3d(shear.x, shear.y, shear.z);
    const Vector3d ft(ftv.x, ftv.y, ftv.z);
    if (sliding) *sliding = *sliding || sl;
    f += fn * n + ft;
    tq += arm.cross(ft);
    if (law.rolling) {
      const Vector3d wr = s.w - s.w.dot(n) * n;
      tq += law.rolling(wr, fn, dt);
    }
  } else {
    xi.setZero();
  }
  s.v += f / s.mass * dt;
  s.w += tq / s.inertia * dt;
  s.x += s.v * dt;
  return touching;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Linear spring-dashpot
TEST(LinearSpringDashpot, RestitutionAndDurationAreExact) {
  const double m_eff = 1e-5;
  for (double e : {0.3, 0.6, 0.9, 1.0}) {
    m::LinearParams p{.kn = 1e4, .kt = 0.0, .damping = m::LinearDamping::coefficient(e), .allow_tension = true};
    const double tc = m::linear_contact_time(p, m_eff);
    const auto r = normal_impact(
        0.5, m_eff, tc, [&](double d, double dd) { return m::linear_normal(p, d, dd, m_eff).fn; },
        /*until_separation=*/true);
    // The damped oscillator's rebound/approach ratio over a half period is e exactly; 2e4 first-order
    // steps per contact leave ~1e-4 relative error, so 1e-3 is a safe bound.
    EXPECT_NEAR(r.rebound_speed / 0.5, e, 1e-3) << "e=" << e;
    EXPECT_NEAR(r.duration / tc, 1.0, 1e-3) << "e=" << e;
  }
}

// ---------------------------------------------------------------------------------------------
// JKR
TEST(Jkr, PullOffForceIsThreeHalvesPiWR) {
  const m::JkrParams p{.e_eff = 5e6, .r_eff = 3e-4, .work_of_adhesion = 0.05};
  // Minimise F(a) on a fine grid around a0/4^(1/3) and refine by golden section: independent of the
  // closed form used by jkr_pull_off_force.
  double lo = 0.0, hi = jkr_zero_load_radius(p);
  for (int i = 0; i < 200; ++i) {
    const double a1 = lo + (hi - lo) * 0.381966, a2 = lo + (hi - lo) * 0.618034;
    if (m::jkr_force_of_radius(p, a1) < m::jkr_force_of_radius(p, a2))
      hi = a2;
    else
      lo = a1;
  }
  const double fmin = m::jkr_force_of_radius(p, 0.5 * (lo + hi));
  EXPECT_NEAR(-fmin / (1.5 * kPi * p.work_of_adhesion * p.r_eff), 1.0, 1e-9);
  EXPECT_NEAR(m::jkr_pull_off_force(p), -fmin, 1e-12);
  // EDEM's gamma is W/2: its force law with gamma = W/2 gives the same minimum.
}

TEST(Jkr, LoadingUnloadingCycleFollowsThorntonsNormalisedCurve) {
  const m::JkrParams p{.e_eff = 5e6, .r_eff = 3e-4, .work_of_adhesion = 0.05, .damping = 0.0};
  const double a0 = m::jkr_zero_load_radius(p);
  const double fc = m::jkr_pull_off_force(p);
  const double dc = m::jkr_break_overlap(p);
  // Thornton's normalised form: F/Fc = 4[(a/a0)^3 - (a/a0)^1.5], d/|dc| = 6^(1/3)[2(a/a0)^2 - 4/3 (a/a0)^0.5].
  auto check = [&](double d, double fn, double a) {
    const double s = a / a0;
    EXPECT_NEAR(fn / fc, 4.0 * (s * s * s - std::pow(s, 1.5)), 1e-9) << "d=" << d;
    EXPECT_NEAR(d / -dc, std::cbrt(6.0) * (2.0 * s * s - 4.0 / 3.0 * std::sqrt(s)), 1e-9) << "d=" << d;
  };
  m::JkrState st;
  // Approaching from a gap: no force until touch (no neck yet).
  EXPECT_EQ(m::jkr_normal(p, st, 0.5 * dc, 0.0, 1.0).fn, 0.0);
  const double dmax = 20.0 * -dc;
  const int n = 400;
  for (int i = 1; i <= n; ++i) {  // load
    const double d = dmax * i / n;
    const auto f = m::jkr_normal(p, st, d, 0.0, 1.0);
    check(d, f.fn, f.contact_radius);
  }
  double last = 0.0;
  for (int i = n; i >= -n; --i) {  // unload through zero into tension, down to just above dc
    const double d = (i >= 0) ? dmax * i / n : dc * (-i) / n * (1.0 - 1e-9);
    const auto f = m::jkr_normal(p, st, d, 0.0, 1.0);
    ASSERT_TRUE(st.bonded) << d;
    check(d, f.fn, f.contact_radius);
    last = f.fn;
  }
  // At the snap point of displacement control the force is -(5/6) pi W R* (a = a0/6^(2/3)); the
  // Newton solve near the fold converges like sqrt(d - dc), so compare to 1e-4.
  EXPECT_NEAR(last / (-5.0 / 6.0 * kPi * p.work_of_adhesion * p.r_eff), 1.0, 1e-4);
  EXPECT_EQ(m::jkr_normal(p, st, dc * 1.001, 0.0, 1.0).fn, 0.0);
  EXPECT_FALSE(st.bonded);
  EXPECT_EQ(m::jkr_normal(p, st, 0.5 * dc, 0.0, 1.0).fn, 0.0);  // no neck again until touched
}

// ---------------------------------------------------------------------------------------------
// EEPA
namespace {
m::EepaParams eepa_params() {
  m::EepaParams p;
  p.r_eff = 3e-4;
  p.k1 = 4.0 / 3.0 * 5e6 * std::sqrt(p.r_eff);
  p.plasticity_ratio = 0.5;
  p.n = 1.5;
  p.chi = 1.5;
  p.f0 = 0.0;
  p.surface_energy = 0.0;
  return p;
}
}  // namespace

TEST(Eepa, QuasiStaticCycleFollowsTheThreeBranches) {
  m::EepaParams p = eepa_params();
  p.f0 = -2e-5;
  p.surface_energy = 0.2;
  m::EepaState st;
  const double dmax = 1e-5;
  const int n = 500;
  for (int i = 1; i <= n; ++i) {  // virgin loading: f0 + k1 d^n
    const double d = dmax * i / n;
    EXPECT_NEAR(m::eepa_normal(p, st, d, 0.0, 1.0).fn, p.f0 + p.k1 * std::pow(d, p.n), 1e-12 * p.k1);
  }
  const double dp = dmax * std::pow(p.plasticity_ratio, 1.0 / p.n);
  const double k2 = p.k1 / (1.0 - p.plasticity_ratio);
  const double a = std::sqrt(p.r_eff * dmax);
  const double fmin = p.f0 - 1.5 * kPi * p.surface_energy * a;  // Thakur et al. 2014
  ASSERT_LT(1.5 * kPi * p.surface_energy * a, 0.5 * k2 * std::pow(dp, p.n)) << "test must not hit the cap";
  const double dmin = std::pow(std::pow(dp, p.n) - (p.f0 - fmin) / k2, 1.0 / p.n);
  const double kadh = (p.f0 - fmin) / std::pow(dmin, p.chi);
  double lowest = 0.0;
  for (int i = n; i >= 1; --i) {  // unloading line, then the adhesive branch
    const double d = dmax * i / n;
    const double f = m::eepa_normal(p, st, d, 0.0, 1.0).fn;
    const double expect = p.f0 + std::max(k2 * (std::pow(d, p.n) - std::pow(dp, p.n)), -kadh * std::pow(d, p.chi));
    EXPECT_NEAR(f, expect, 1e-9 * std::abs(fmin)) << "d=" << d;
    lowest = std::min(lowest, f);
  }
  // The most tensile force on the way out is f_min (reached at d_min, between grid points: the
  // branches are smooth there to first order, so the grid minimum is within (dmax/n)^2 of it).
  EXPECT_NEAR(lowest / fmin, 1.0, 1e-3);
  // Reloading from inside the adhesive branch goes back up the unloading line, not the virgin curve.
  const double d = 0.9 * dmax;
  EXPECT_NEAR(m::eepa_normal(p, st, d, 0.0, 1.0).fn, p.f0 + k2 * (std::pow(d, p.n) - std::pow(dp, p.n)), 1e-12);
  EXPECT_EQ(st.delta_max, dmax);
}

TEST(Eepa, ImpactLeavesThePlasticOverlapAndReboundOfTheModel) {
  // Without damping or adhesion, energy balance gives the answer in closed form:
  //   1/2 m* v0^2 = k1 dmax^(n+1)/(n+1);  the contact ends at dp = lambda_p^(1/n) dmax;
  //   1/2 m* v1^2 = k2 [(dmax^(n+1) - dp^(n+1))/(n+1) - dp^n (dmax - dp)].
  for (double n : {1.0, 1.5}) {
    m::EepaParams p = eepa_params();
    p.n = n;
    if (n == 1.0) p.k1 = 1e4;
    const double m_eff = 1e-6, v0 = 0.3;
    const double k2 = p.k2();
    const double dmax = std::pow(0.5 * m_eff * v0 * v0 * (n + 1.0) / p.k1, 1.0 / (n + 1.0));
    const double dp = dmax * std::pow(p.plasticity_ratio, 1.0 / n);
    const double e_back =
        k2 * ((std::pow(dmax, n + 1) - std::pow(dp, n + 1)) / (n + 1) - std::pow(dp, n) * (dmax - dp));
    const double v1 = std::sqrt(2.0 * e_back / m_eff);
    m::EepaState st;
    const double t_scale = dmax / v0;
    const auto r =
        normal_impact(v0, m_eff, t_scale, [&](double d, double dd) { return m::eepa_normal(p, st, d, dd, m_eff).fn; });
    // Tolerance: 2e4 first-order steps per dmax/v0 give ~1e-4; the end is detected within one step.
    EXPECT_NEAR(r.delta_max / dmax, 1.0, 1e-3) << "n=" << n;
    EXPECT_NEAR(r.delta_end / dp, 1.0, 2e-3) << "n=" << n;
    EXPECT_NEAR(r.rebound_speed / v1, 1.0, 2e-3) << "n=" << n;
  }
}

TEST(Eepa, ReducesToHertzMindlinWithoutPlasticityOrAdhesion) {
  m::EepaParams p = eepa_params();
  p.plasticity_ratio = 0.0;
  p.damping = m::HertzMindlinDamping::coefficient(0.5);
  const double e_eff = 5e6, m_eff = 2e-6;
  m::EepaState st;
  for (double d : {1e-7, 1e-6, 5e-6}) {
    const double dd = 0.2;
    const double sn = 2.0 * e_eff * std::sqrt(p.r_eff * d);  // EDEM Hertz-Mindlin
    const double hm = 4.0 / 3.0 * e_eff * std::sqrt(p.r_eff) * std::pow(d, 1.5) -
                      2.0 * std::sqrt(5.0 / 6.0) * m::hm_beta(0.5) * std::sqrt(sn * m_eff) * dd;
    EXPECT_NEAR(m::eepa_normal(p, st, d, dd, m_eff).fn / hm, 1.0, 1e-12);
  }
}

TEST(Eepa, DampingIsDimensionallyConsistentSoRestitutionIgnoresImpactSpeed) {
  // A Hertzian dashpot with c ~ sqrt(S(delta)) is scale invariant: e does not depend on v0 (a
  // property of the n = 3/2 law with c ~ delta^(1/4)). A constant c built from k1 in N/m^1.5, as
  // LIGGGHTS' edinburgh model does, makes e depend on v0. Both are integrated here.
  m::EepaParams p = eepa_params();
  const double restitution = 0.5;
  p.plasticity_ratio = 0.0;
  p.damping = m::HertzMindlinDamping::coefficient(restitution);
  const double m_eff = 2e-6;
  auto cor = [&](double v0, bool liggghts_like) {
    m::EepaState st;
    const double dmax = std::pow(0.5 * m_eff * v0 * v0 * 2.5 / p.k1, 0.4);
    const double l = std::log(restitution);
    const double c_const = std::sqrt(4.0 * m_eff * p.k1 / (1.0 + kPi * kPi / (l * l)));
    return normal_impact(v0, m_eff, dmax / v0,
                         [&](double d, double dd) {
                           if (!liggghts_like) return m::eepa_normal(p, st, d, dd, m_eff).fn;
                           return p.k1 * std::pow(d, 1.5) + c_const * dd;
                         })
               .rebound_speed /
           v0;
  };
  const double e_slow = cor(0.05, false), e_fast = cor(2.0, false);
  EXPECT_NEAR(e_slow / e_fast, 1.0, 2e-3);  // integration error ~1e-4 each
  const double l_slow = cor(0.05, true), l_fast = cor(2.0, true);
  EXPECT_GT(std::abs(l_slow / l_fast - 1.0), 0.05);  // the inconsistent form drifts by well over 5 %
}

// ---------------------------------------------------------------------------------------------
// Oblique impact of a sphere on a wall (linear normal + tangential spring, Coulomb)
namespace {
struct Oblique {
  double vt_cp_out, vt_cp_in, v_t_out, w_out, vn_out;
  bool slid;
};
Oblique oblique(double vn, double vt, double mu, double e) {
  Sphere s{.r = 1e-3,
           .mass = 1e-5,
           .inertia = 0.4 * 1e-5 * 1e-6,
           .x = Vector3d(0, 0, 1e-3),
           .v = Vector3d(vt, 0, -vn),
           .w = Vector3d::Zero()};
  m::LinearParams p{.kn = 1e4,
                    .kt = 2.0 / 7.0 * 1e4,
                    .damping = m::LinearDamping::coefficient(e),
                    .tangential_damping_fraction = 0.0};
  WallLaws law;
  law.normal = [&](double d, double dd) { return m::linear_normal(p, d, dd, s.mass).fn; };
  law.kt = p.kt;
  law.mu = mu;
  const double tc = m::linear_contact_time(p, s.mass);
  const double dt = tc / 2e4;
  Vector3d xi = Vector3d::Zero();
  bool slid = false, was = false;
  for (int i = 0; i < 100000; ++i) {
    const bool t = wall_step(s, law, xi, dt, &slid);
    if (was && !t) break;
    was = was || t;
  }
  // Contact-point velocity along x: v_x + (w x (-r z))_x = v_x - r w_y.
  return {s.v.x() - s.r * s.w.y(), vt, s.v.x(), s.w.y(), s.v.z(), slid};
}
}  // namespace

TEST(ObliqueImpact, NoSlipRegimeReversesTheContactPointVelocity) {
  // kt/kn = 2/7 gives the tangential oscillation (effective mass 2m/7 for a solid sphere) the same
  // period as the normal one; with e = 1 and no slip the contact-point tangential velocity is exactly
  // reversed at separation (Maw, Barber & Fawcett 1976, the beta = 1 case).
  const auto r = oblique(0.2, 0.02, 0.5, 1.0);
  EXPECT_FALSE(r.slid);
  EXPECT_NEAR(r.vt_cp_out / r.vt_cp_in, -1.0, 2e-3);  // first-order steps, 2e4 per contact
}

TEST(ObliqueImpact, SlidingRegimeLosesMuOnePlusETimesVn) {
  // Gross sliding throughout (vt/vn > 7/2 mu (1+e)): the friction impulse is mu times the normal
  // impulse m (vn + vn'), so vt' = vt - mu (vn + vn') and R w' = 5/2 mu (vn + vn') (rigid-body
  // Coulomb). Undamped (e = 1): a dashpot's force jump at first touch would let the spring stick
  // for the first steps, which the rigid-body result does not have.
  const double vn = 0.2, vt = 0.4, mu = 0.2, e = 1.0;
  const auto r = oblique(vn, vt, mu, e);
  EXPECT_TRUE(r.slid);
  EXPECT_NEAR(r.vn_out / vn, e, 1e-3);
  const double dv = mu * (vn + r.vn_out);
  EXPECT_NEAR(r.v_t_out, vt - dv, 2e-3 * dv);
  EXPECT_NEAR(r.w_out * 1e-3, 2.5 * dv, 2e-3 * 2.5 * dv);  // friction along -x spins w_y > 0
  EXPECT_GT(r.vt_cp_out, 0.0);                             // still slipping forward at separation
}

// ---------------------------------------------------------------------------------------------
// EPSD rolling resistance
TEST(EpsdRolling, RollingSphereDeceleratesAtFiveSeventhsMuRG) {
  // At full mobilisation the torque mu_r R m g opposes rolling; rolling without slip then gives
  // a = (5/7) mu_r g for a solid sphere, so it stops after v0^2 / (2 a).
  const double r = 1e-3, rho = 2500.0, mass = rho * 4.0 / 3.0 * kPi * r * r * r, g = 9.81;
  const double v0 = 0.05, mu_r = 0.1;
  Sphere s{.r = r,
           .mass = mass,
           .inertia = 0.4 * mass * r * r,
           .x = Vector3d::Zero(),
           .v = Vector3d(v0, 0, 0),
           .w = Vector3d(0, v0 / r, 0)};
  m::LinearParams lp{.kn = 1e4, .kt = 2.0 / 7.0 * 1e4, .damping = m::LinearDamping::coefficient(0.3)};
  s.x.z() = r - mass * g / lp.kn;  // start at the static overlap
  const m::EpsdParams rp{.mu_r = mu_r, .eta_r = 0.3};
  const double kr = m::epsd_stiffness(rp, lp.kn, r);
  const double ir = m::epsd_inertia(s.inertia, mass, r, INFINITY, INFINITY, 0.0);
  Vector3d mk = Vector3d::Zero(), xi = Vector3d::Zero();
  WallLaws law;
  law.gravity = Vector3d(0, 0, -g);
  law.normal = [&](double d, double dd) { return m::linear_normal(lp, d, dd, mass).fn; };
  law.kt = lp.kt;
  law.ct = m::linear_tangential_damping(lp, mass);
  law.mu = 0.5;
  law.rolling = [&](const Vector3d& wr, double fn, double dt) { return m::epsd_torque(rp, mk, wr, dt, kr, ir, fn, r); };
  const double dt = 2e-6;
  const double a = 5.0 / 7.0 * mu_r * g;
  double t = 0.0, x0 = s.x.x();
  while (s.v.x() > 0.0 && t < 1.0) {
    wall_step(s, law, xi, dt);
    t += dt;
  }
  // The spring mobilises within a few 1e-5 rad and the normal spring barely oscillates: the stop time
  // and distance agree with the rigid closed form within 1 %.
  EXPECT_NEAR(t / (v0 / a), 1.0, 1e-2);
  EXPECT_NEAR((s.x.x() - x0) / (v0 * v0 / (2 * a)), 1.0, 1e-2);
  // Once stopped, the elastic rolling spring holds it (no creep): it stays put for another 0.05 s.
  const double x_stop = s.x.x();
  for (int i = 0; i < 25000; ++i) wall_step(s, law, xi, dt);
  EXPECT_LT(std::abs(s.x.x() - x_stop), 1e-3 * (x_stop - x0));
}

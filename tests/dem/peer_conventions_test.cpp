// The peer's definitions (`conventions = "liggghts"`, Conventions::kLiggghts): one contact step of
// Hertz-Mindlin + history + CDT pinned against an independent computation with LIGGGHTS-PUBLIC 3.8.0's
// formulas (tests/dem/testdata/peer_two_spheres.py, which prints the numbers below), the terms where
// the two conventions part, and the study file the peer comparison and the benchmark share.
#include <gtest/gtest.h>

#include <cmath>

#include "common/paths.hpp"
#include "helpers.hpp"
#include "tdk/dem/bench_case.hpp"
#include "tdk/dem/forces.hpp"

namespace tdk::dem {
namespace {

constexpr double kE = 5e6, kNu = 0.3, kRho = 1500.0;

PairParams peer_pair(Conventions c) {
  const Material m{"bed", kRho, kE, kNu};
  PairParams p;
  p.normal = NormalModel::kHertz;
  p.rolling = RollingModel::kCdt;
  p.conventions = c;
  p.restitution = 0.3;
  p.friction = 0.5;
  p.rolling_friction = 0.1;
  p.e_star = effective_modulus(m, m);
  p.g_star = effective_shear_modulus(m, m);
  finalize_pair(p);
  return p;
}

double mass(double r) { return kRho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }
Vec3 unit(Vec3 a) { return (1.0 / norm(a)) * a; }

struct Expected {
  Vec3 f, t_i, t_j, shear;
};

// The two-sphere scene of peer_two_spheres.py: i (r = 0.6 mm) above j (r = 0.5 mm) along a tilted
// normal, overlap 4 um, both moving and spinning, with a stored history that has a normal part.
ContactIn pair_scene() {
  const double ri = 0.6e-3, rj = 0.5e-3, delta = 4e-6;
  const double mi = mass(ri), mj = mass(rj);
  return ContactIn{unit({0.3, -0.2, 1.0}),
                   delta,
                   ri,
                   rj,
                   ri * rj / (ri + rj),
                   mi * mj / (mi + mj),
                   Vec3{0.004, -0.002, -0.003} - Vec3{-0.001, 0.003, 0.001},
                   {20.0, -35.0, 12.0},
                   {-8.0, 14.0, 30.0}};
}
// A sphere (r = 0.6 mm) on a floor at an overlap of 3 um, sliding and spinning.
ContactIn wall_scene() {
  const double r = 0.6e-3;
  return ContactIn{{0, 0, 1}, 3e-6, r, 0.0, r, mass(r), {0.003, -0.001, -0.002}, {15.0, 25.0, -40.0}, {}};
}

// |a - b| <= tol |b|: the same formulas in another order of operations agree to a few ulps (1e-11
// leaves room for the cancellation in small components); a wrong term is orders larger (the lever
// arm's delta/2r alone is 3e-3).
void expect_vec(const Vec3& a, const Vec3& b, const char* what) {
  EXPECT_LE(norm(a - b), 1e-11 * norm(b))
      << what << ": (" << a.x << ", " << a.y << ", " << a.z << ") vs (" << b.x << ", " << b.y << ", " << b.z << ")";
}

void expect_step(const PairParams& p, const ContactIn& c, Vec3 shear, const Expected& e) {
  const ContactOut o = contact_forces<HertzNormal, CdtRolling>(p, c, 1e-6, shear, nullptr);
  expect_vec(o.f, e.f, "force on i");
  expect_vec(o.t_i, e.t_i, "torque on i");
  expect_vec(o.t_j, e.t_j, "torque on j");
  expect_vec(shear, e.shear, "history");
}

TEST(PeerConventions, StickingPairMatchesLiggghtsFormulasWorkedIndependently) {
  // Spring 5.2e-6 N, dashpot 8.9e-5 N, limit 2.5e-4 N: sticks.
  expect_step(peer_pair(Conventions::kLiggghts), pair_scene(), {2e-8, -1e-8, 5e-9},
              {{5.3483326996962225e-05, -6.839343158266661e-05, 0.0004940237891002346},
               {1.0881163458731776e-08, 6.419662936551763e-08, 9.574976835483994e-09},
               {2.047382841375915e-08, 3.3466466979892824e-08, 5.511448718508214e-10},
               {3.091648799073118e-08, -1.1702906941235424e-08, -1.161552778546644e-08}});
}

TEST(PeerConventions, SlidingPairMatchesLiggghtsFormulasWorkedIndependently) {
  // Spring 3.3e-4 N over the limit 2.5e-4 N: slides at the limit along the spring, no dashpot.
  expect_step(peer_pair(Conventions::kLiggghts), pair_scene(), {2e-6, -1.4e-6, 3e-7},
              {{-5.05826660838259e-05, 4.0532044301033976e-05, 0.0005470286822012112},
               {7.812089944401084e-08, 1.3168445403738915e-07, 2.900620974274575e-09},
               {7.646946139146647e-08, 8.966870224175239e-08, -5.007097969089466e-09},
               {1.2688391429962506e-06, -8.914609885273045e-07, -5.589439406043361e-07}});
}

TEST(PeerConventions, WallContactMatchesLiggghtsFormulasWorkedIndependently) {
  // Spring 1.55e-4 N under the limit 2.45e-4 N, but spring + dashpot 3.1e-4 N over it: LIGGGHTS
  // sticks and carries the whole 3.1e-4 N.
  expect_step(peer_pair(Conventions::kLiggghts), wall_scene(), {-6.6e-7, 4.4e-7, 0.0},
              {{0.00025515634203546504, -0.00017013107296523104, 0.0004894665076078879},
               {-1.1030068421835625e-07, -1.6683979912266825e-07, 0.0},
               {8.477237048665467e-09, 1.4128728414442446e-08, 0.0},
               {-6.719625e-07, 4.479775e-07, 0.0}});
}

// Where the conventions part, on the same contact: tdk caps spring + dashpot at mu |Fn|, LIGGGHTS
// caps the spring alone; the default (tdk) stays as it was.
TEST(PeerConventions, CoulombLimitCapsTheWholeForceOnlyWithTdkConventions) {
  const ContactIn c = wall_scene();
  const Vec3 shear0{-6.6e-7, 4.4e-7, 0.0};
  for (const Conventions conv : {Conventions::kTdk, Conventions::kLiggghts}) {
    const PairParams p = peer_pair(conv);
    Vec3 shear = shear0;
    const ContactOut o = contact_forces<HertzNormal, CdtRolling>(p, c, 1e-6, shear, nullptr);
    const double fn = dot(o.f, c.n), ft = norm(o.f - fn * c.n);
    if (conv == Conventions::kTdk)
      EXPECT_NEAR(ft / (p.friction * fn), 1.0, 1e-12);  // capped: slides
    else
      EXPECT_GT(ft / (p.friction * fn), 1.2);  // 3.07e-4 / 2.45e-4 = 1.25: sticks above the limit
  }
}

// CDT: the same rolling torque direction (the tangent-plane part of w_i - w_j); tdk's size is
// mu_r Fn R* whenever the pair rolls, LIGGGHTS's is that times |w_perp| / |w_rel|. With
// w_rel = (0, 3, 4) rad/s on n = z: 3/5.
TEST(PeerConventions, CdtTorqueIsReducedByTheTwistOnlyWithLiggghtsConventions) {
  const double fn = 2e-4, r_eff = 3e-4;
  for (const Conventions conv : {Conventions::kTdk, Conventions::kLiggghts}) {
    const PairParams p = peer_pair(conv);
    const RollingIn in{{0, 0, 1}, {0, 3, 4}, fn, r_eff, 1e-6, 0.0, 0.0, conv == Conventions::kLiggghts};
    const Vec3 t = CdtRolling::torque(p, in, nullptr);
    const double full = p.rolling_friction * fn * r_eff;
    EXPECT_NEAR(t.x, 0.0, 1e-20);
    EXPECT_NEAR(t.z, 0.0, 1e-20);  // no twisting torque
    EXPECT_NEAR(-t.y / full, conv == Conventions::kTdk ? 1.0 : 0.6, 1e-14);
  }
}

// The study both codes run (bench/peer.py) and `tdk dem bench` times: the peer's definitions on the
// batched Hertz-Mindlin + CDT kernel, 20,000 spheres, six walls, 4.41 contacts per particle at rest.
TEST(PeerConventions, PeerBedStudySelectsThePeersDefinitions) {
  const BenchCase c = load_bench_case(TDK_SOURCE_DIR + "/examples/dem_peer_bed.toml");
  ASSERT_EQ(c.particles.size(), 20000u);
  ASSERT_EQ(c.model.pairs.size(), 1u);
  EXPECT_EQ(c.model.pairs[0].conventions, Conventions::kLiggghts);
  EXPECT_EQ(c.model.combo, ModelCombo::kHertzCdtPeer);
  EXPECT_EQ(c.model.walls.size(), 6u);
  EXPECT_DOUBLE_EQ(c.model.dt, 1e-6);
  EXPECT_DOUBLE_EQ(c.model.skin, 3e-4);
  const BenchCase t = tile_bench_case(c, 2);
  EXPECT_EQ(t.particles.size(), 80000u);
  EXPECT_DOUBLE_EQ(t.model.domain_hi.x, 0.06);
  EXPECT_DOUBLE_EQ(t.model.walls[1].point.x, 0.06);  // x_max moved out with the box
}

}  // namespace
}  // namespace tdk::dem

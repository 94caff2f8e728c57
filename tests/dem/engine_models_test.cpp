// The dem-models laws inside the engine (make_state/advance): binary impacts of two spheres with
// the linear, EEPA and JKR laws against the same closed forms as the stand-alone tests, and EPSD
// rolling on a plane wall. These check the wiring (policies, history slots, neighbour reach).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tdk/dem/engine.hpp"
#include "tdk/dem/model.hpp"

using namespace tdk::dem;
constexpr double kPi = std::numbers::pi;

namespace {
constexpr double kR = 1e-3, kRho = 1500.0, kE = 5e6, kNu = 0.3;

Model two_body_model(const PairParams& pair, double dt) {
  Model m;
  m.materials = {Material{"grain", kRho, kE, kNu}};
  PairParams p = pair;
  p.e_star = effective_modulus(m.materials[0], m.materials[0]);
  p.g_star = effective_shear_modulus(m.materials[0], m.materials[0]);
  m.pairs = {p};
  m.gravity = {0, 0, 0};
  m.dt = dt;
  m.skin = 0.2 * kR;
  m.domain_lo = {-0.01, -0.01, -0.01};
  m.domain_hi = {0.01, 0.01, 0.01};
  finalize_model(m);
  return m;
}
// Head-on impact at relative speed v0 from a small gap; returns the relative speed after `steps`
// (positive: separating) and the final centre distance.
std::pair<double, double> collide(const Model& m, double v0, long steps, double gap = 0.02 * kR) {
  std::vector<ParticleInit> ps(2);
  ps[0].x = {-kR - 0.5 * gap, 0, 0};
  ps[0].v = {0.5 * v0, 0, 0};
  ps[0].radius = kR;
  ps[1].x = {kR + 0.5 * gap, 0, 0};
  ps[1].v = {-0.5 * v0, 0, 0};
  ps[1].radius = kR;
  State s = make_state(m, ps);
  EXPECT_TRUE(advance(m, s, steps));
  const std::size_t a = s.id[0] == 0 ? 0 : 1, b = 1 - a;
  return {s.v[b].x - s.v[a].x, s.x[b].x - s.x[a].x};
}
double mass() { return kRho * 4.0 / 3.0 * kPi * kR * kR * kR; }
}  // namespace

TEST(EngineModels, LinearImpactReboundsWithTheRestitution) {
  PairParams p;
  p.normal = NormalModel::kLinear;
  p.restitution = 0.6;
  p.linear.kn = 2e3;
  p.linear.kt = 2.0 / 7.0 * 2e3;
  p.linear.allow_tension = true;  // the exact damped-oscillator result needs the dashpot's tension
  const double m_eff = 0.5 * mass();
  const double tc = models::linear_contact_time(p.linear, m_eff);
  const Model m = two_body_model(p, tc / 2000.0);
  const auto [v1, d] = collide(m, 0.2, static_cast<long>(3.0 * tc / m.dt));
  // Velocity Verlet with the dashpot on half-step velocities: ~1e-3 of e at 2000 steps per contact.
  EXPECT_NEAR(v1 / 0.2, 0.6, 2e-3);
  EXPECT_GT(d, 2 * kR);
}

TEST(EngineModels, EepaImpactGivesTheClosedFormPlasticRebound) {
  PairParams p;
  p.normal = NormalModel::kEepa;
  p.restitution = 1.0;  // no dashpot: energy balance gives the answer
  p.eepa.plasticity_ratio = 0.4;
  const double v0 = 0.5, m_eff = 0.5 * mass(), r_eff = 0.5 * kR;
  Model m = two_body_model(p, 2e-8);
  const double k1 = 4.0 / 3.0 * m.pairs[0].e_star * std::sqrt(r_eff), k2 = k1 / 0.6, n = 1.5;
  const double dmax = std::pow(0.5 * m_eff * v0 * v0 * (n + 1) / k1, 1 / (n + 1));
  const double dp = dmax * std::pow(0.4, 1 / n);
  const double e_back = k2 * ((std::pow(dmax, n + 1) - std::pow(dp, n + 1)) / (n + 1) - std::pow(dp, n) * (dmax - dp));
  const double v1 = std::sqrt(2 * e_back / m_eff);
  const auto [v, d] = collide(m, v0, 20000);  // approach 2000 steps, contact ~7500, then the dent
  EXPECT_NEAR(v / v1, 1.0, 2e-3);             // ~300 steps per contact with velocity Verlet
  EXPECT_GT(d, 2 * kR);
}

TEST(EngineModels, JkrCapturesASlowSphereAndReleasesAFastOne) {
  PairParams p;
  p.normal = NormalModel::kJkr;
  p.restitution = 0.5;
  p.jkr.work_of_adhesion = 0.05;
  p.jkr.r_eff = 0.5 * kR;  // sizes the neighbour reach to the snap-off gap
  const Model m = two_body_model(p, 5e-8);
  ASSERT_GT(m.max_gap, 0.0);
  models::JkrParams q = p.jkr;
  q.e_eff = m.pairs[0].e_star;
  // 1 mm/s from a 0.1 um gap: touches after 5000 steps, then the neck holds it (the kinetic energy
  // is far below the work needed to pull the neck to snap-off).
  const auto [v_slow, d_slow] = collide(m, 1e-3, 24000, 1e-7);
  EXPECT_LT(d_slow, 2 * kR - models::jkr_break_overlap(q));  // still inside the neck's reach
  EXPECT_LT(std::abs(v_slow), 1e-3);
  const auto [v_fast, d_fast] = collide(m, 1.0, 8000);
  EXPECT_GT(v_fast, 0.0);                                    // rebounds and separates
  EXPECT_GT(d_fast, 2 * kR - models::jkr_break_overlap(q));  // beyond the snap-off gap
}

TEST(EngineModels, EpsdStopsARollingSphereOnAWall) {
  PairParams p;
  p.normal = NormalModel::kHertz;
  p.rolling = RollingModel::kEpsd;
  p.restitution = 0.3;
  p.friction = 0.5;
  p.epsd.mu_r = 0.1;
  // No rolling dashpot here: with this soft contact the spring takes ~1e-4 s to mobilise, and Ai et
  // al.'s dashpot (active until then, not capped) would add an impulse the closed form ignores.
  p.epsd.eta_r = 0.0;
  Model m = two_body_model(p, 4e-6);  // the floor contact's period is ~1.3e-3 s
  m.gravity = {0, 0, -9.81};
  m.walls = {PlaneWall{"floor", {0, 0, 0}, {0, 0, 1}, 0, {}}};
  finalize_model(m);
  // Start resting on the floor at the Hertz static overlap, rolling at v0.
  const double g = 9.81, e_star = m.pairs[0].e_star;
  const double delta0 = std::pow(mass() * g / (4.0 / 3.0 * e_star * std::sqrt(kR)), 2.0 / 3.0);
  std::vector<ParticleInit> ps(1);
  const double v0 = 0.02;
  ps[0].x = {0, 0, kR - delta0};
  ps[0].v = {v0, 0, 0};
  ps[0].w = {0, v0 / kR, 0};
  ps[0].radius = kR;
  State s = make_state(m, ps);
  const double a = 5.0 / 7.0 * p.epsd.mu_r * g;
  long steps = 0;
  while (s.v[0].x > 0.0 && steps < 50000) {
    ASSERT_TRUE(advance(m, s, 10));
    steps += 10;
  }
  // Stop time v0 / a within 2 % (the spring's mobilisation and the 10-step sampling are small).
  EXPECT_NEAR(steps * m.dt / (v0 / a), 1.0, 0.02);
  EXPECT_NEAR(s.x[0].x / (v0 * v0 / (2 * a)), 1.0, 0.02);
}

namespace {
// A flat square mesh in z = 0 of side 2a centred at the origin, 2 triangles, normal +z.
TriangleMesh floor_mesh(double a) {
  TriangleMesh m;
  m.name = "floor";
  m.vertices = {{-a, -a, 0}, {a, -a, 0}, {a, a, 0}, {-a, a, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}
}  // namespace

TEST(EngineMeshWalls, FlatMeshActsExactlyLikeAPlaneWall) {
  // A sphere dropped obliquely with spin onto a two-triangle floor crossing the shared diagonal,
  // against the same drop onto a plane wall: same contact law, same numbers.
  PairParams p;
  p.restitution = 0.5;
  p.friction = 0.3;
  Model plane = two_body_model(p, 1e-6);
  plane.gravity = {0, 0, -9.81};
  plane.walls = {PlaneWall{"floor", {0, 0, 0}, {0, 0, 1}, 0, {}}};
  finalize_model(plane);
  Model mesh = two_body_model(p, 1e-6);
  mesh.gravity = {0, 0, -9.81};
  mesh.meshes = {make_mesh_wall("floor", floor_mesh(0.01), PrescribedMotion{}, 0)};
  finalize_model(mesh);
  std::vector<ParticleInit> ps(1);
  ps[0].x = {-0.2e-3, -0.25e-3, 1.2 * kR};  // lands near the diagonal x = y and slides across it
  ps[0].v = {0.1, 0.1, -0.2};
  ps[0].w = {30, -10, 5};
  ps[0].radius = kR;
  State a = make_state(plane, ps), b = make_state(mesh, ps);
  bool touched = false;
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(advance(plane, a, 100));
    ASSERT_TRUE(advance(mesh, b, 100));
    // Same arithmetic but for the order of a few additions: agree to rounding.
    EXPECT_NEAR(norm(a.x[0] - b.x[0]), 0.0, 1e-12) << k;
    EXPECT_NEAR(norm(a.v[0] - b.v[0]), 0.0, 1e-9) << k;
    EXPECT_NEAR(norm(a.w[0] - b.w[0]), 0.0, 1e-6) << k;
    touched = touched || b.mesh_walls.contacts > 0;
  }
  EXPECT_TRUE(touched);
  EXPECT_GT(a.v[0].z, 0.0);  // it bounced
}

TEST(EngineMeshWalls, MovingMeshLoadBalancesTheParticleAndFollowsItsMotion) {
  // A sphere resting on a mesh floor that moves down at constant speed: it follows the floor, and
  // the load on the mesh is the sphere's weight (Newton's third law), once settled.
  PairParams p;
  p.restitution = 0.2;
  p.friction = 0.5;
  Model m = two_body_model(p, 2e-6);
  m.gravity = {0, 0, -9.81};
  const double vz = -0.01;
  m.meshes = {make_mesh_wall(
      "plate", floor_mesh(0.01),
      PrescribedMotion::programme({{1.0, Eigen::Vector3d(0, 0, vz), Eigen::Vector3d::Zero()}}, Eigen::Vector3d::Zero()),
      0)};
  finalize_model(m);
  const double e_star = m.pairs[0].e_star;
  const double delta0 = std::pow(mass() * 9.81 / (4.0 / 3.0 * e_star * std::sqrt(kR)), 2.0 / 3.0);
  std::vector<ParticleInit> ps(1);
  ps[0].x = {0, 0, kR - delta0};
  ps[0].v = {0, 0, vz};
  ps[0].radius = kR;
  State s = make_state(m, ps);
  ASSERT_TRUE(advance(m, s, 5000));  // 0.01 s, about 8 contact periods
  const double t = 0.01;
  EXPECT_NEAR(s.x[0].z, kR - delta0 + vz * t, 0.05 * delta0);
  // The sphere moves at constant velocity: the floor carries exactly its weight (0.5 % for the
  // remaining contact oscillation, damped by e = 0.2).
  EXPECT_NEAR(s.mesh_walls.force[0].z / (-mass() * 9.81), 1.0, 5e-3);
  EXPECT_EQ(s.mesh_walls.contacts, 1);
}

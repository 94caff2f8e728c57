// dem-walls: moving meshes and plane walls in the engine. Mesh contact history in checkpoints
// (a continued run is bit-identical), the mesh pass at 1 and 2 threads (bit-identical), its broad
// phase against a full search at every step (bit-identical), a JKR neck
// to a mesh triangle releasing where it does off a plane, turning plane walls (same as a turning
// flat mesh; torque about the documented pivot; the neighbour list catches a wall that sweeps).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "tdk/core/error.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/forces.hpp"
#include "tdk/dem/model.hpp"
#include "tdk/io/atomic_file.hpp"

namespace tdk::dem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 1e-3, kRho = 1500.0, kE = 5e6, kNu = 0.3;

double mass() { return kRho * 4.0 / 3.0 * kPi * kR * kR * kR; }

Model one_material(const PairParams& pair, double dt) {
  Model m;
  m.materials = {Material{"grain", kRho, kE, kNu}};
  PairParams p = pair;
  p.e_star = effective_modulus(m.materials[0], m.materials[0]);
  p.g_star = effective_shear_modulus(m.materials[0], m.materials[0]);
  m.pairs = {p};
  m.gravity = {0, 0, -9.81};
  m.dt = dt;
  m.skin = 0.2 * kR;
  m.domain_lo = {-0.02, -0.02, -0.01};
  m.domain_hi = {0.02, 0.02, 0.02};
  finalize_model(m);
  return m;
}

// A flat square in z = 0 of side 2a centred at the origin, two triangles, normal +z.
TriangleMesh floor_mesh(double a) {
  TriangleMesh m;
  m.name = "floor";
  m.vertices = {{-a, -a, 0}, {a, -a, 0}, {a, a, 0}, {-a, a, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

PrescribedMotion slide_and_turn() {
  // Slides along x at 20 mm/s while turning about z at 30 r/min, then about y at 5 r/min.
  return PrescribedMotion::programme({{0.004, Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0, 0, kPi)},
                                      {1.0, Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0, kPi / 6, 0)}},
                                     Eigen::Vector3d(1e-3, 0, 0));
}

// n spheres of radius kR on a square lattice, resting on z = 0 with a small overlap.
std::vector<ParticleInit> resting_layer(int side, double spacing) {
  std::vector<ParticleInit> ps;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      ParticleInit p;
      p.x = {(i - 0.5 * (side - 1)) * spacing, (j - 0.5 * (side - 1)) * spacing,
             kR * (0.999 + 0.0002 * ((i * 7 + j * 3) % 5))};
      p.v = {0.01 * ((i + 2 * j) % 3 - 1), 0.005 * ((2 * i + j) % 3 - 1), 0};
      p.w = {0, 0, 20.0 * ((i + j) % 2)};
      p.radius = kR;
      ps.push_back(p);
    }
  return ps;
}

}  // namespace

TEST(MeshCheckpoint, MovingMeshWithTangentialHistoryContinuesBitIdentically) {
  // Nine spheres on a floor mesh that slides and turns under them: every contact carries a
  // tangential spring. N steps straight against N/2, checkpoint, reload, N/2.
  PairParams p;
  p.restitution = 0.3;
  p.friction = 0.6;
  p.rolling = RollingModel::kCdt;
  p.rolling_friction = 0.05;
  Model m = one_material(p, 2e-6);
  m.meshes = {make_mesh_wall("floor", floor_mesh(0.015), slide_and_turn(), 0)};
  const std::vector<ParticleInit> ps = resting_layer(3, 2.5 * kR);
  const long n = 3000;  // 6 ms, across the change of segment at 4 ms

  State a = make_state(m, ps);
  ASSERT_TRUE(advance(m, a, n));

  State b = make_state(m, ps);
  ASSERT_TRUE(advance(m, b, n / 2));
  // The history to be saved is there: one contact per sphere, each with a stretched spring.
  ASSERT_EQ(b.mesh_walls.history.size(), ps.size());
  for (const auto& [key, hs] : b.mesh_walls.history) {
    ASSERT_EQ(hs.size(), 1u);
    EXPECT_GT(norm(hs[0].shear), 1e-9) << key;
  }
  const auto file = std::filesystem::temp_directory_path() / "tdk_walls_mesh_checkpoint.bin";
  save_checkpoint(file, b, 7);
  State c = load_checkpoint(file, 7, m);
  EXPECT_EQ(c.mesh_walls.history.size(), b.mesh_walls.history.size());
  State d = c;
  ASSERT_TRUE(advance(m, c, n - n / 2));
  EXPECT_EQ(state_hash(c), state_hash(a));
  for (int k = 0; k < 3; ++k) {  // the mesh's load too, bit for bit
    EXPECT_EQ((&c.mesh_walls.force[0].x)[k], (&a.mesh_walls.force[0].x)[k]);
    EXPECT_EQ((&c.mesh_walls.torque[0].x)[k], (&a.mesh_walls.torque[0].x)[k]);
  }
  // The test can fail: losing the mesh history (as format 01 did) changes the result.
  d.mesh_walls.history.clear();
  ASSERT_TRUE(advance(m, d, n - n / 2));
  EXPECT_NE(state_hash(d), state_hash(a));

  // A file of another format version is refused, saying so.
  std::string bytes = io::read_file(file);
  bytes[7] = '1';
  io::write_file_atomic(file, bytes);
  try {
    load_checkpoint(file, 7, m);
    ADD_FAILURE() << "a format-01 checkpoint was accepted";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("format version 01"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}

TEST(MeshPass, IsBitIdenticalAtOneAndTwoThreads) {
  // 289 spheres (three chunks of the mesh pass) on a sliding, turning floor mesh, with pair contacts.
  PairParams p;
  p.restitution = 0.4;
  p.friction = 0.5;
  Model m = one_material(p, 2e-6);
  m.meshes = {make_mesh_wall("floor", floor_mesh(0.019), slide_and_turn(), 0)};
  std::vector<ParticleInit> ps = resting_layer(17, 1.9 * kR);  // 289, touching neighbours
  ASSERT_GT(ps.size(), 2 * kMeshChunk);
  State a = make_state(m, ps, 1), b = make_state(m, ps, 2);
  ASSERT_TRUE(advance(m, a, 100, 1));
  ASSERT_TRUE(advance(m, b, 100, 2));
  EXPECT_GT(a.mesh_walls.contacts, 250);
  EXPECT_EQ(a.mesh_walls.contacts, b.mesh_walls.contacts);
  EXPECT_EQ(state_hash(a), state_hash(b));
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ((&a.mesh_walls.force[0].x)[k], (&b.mesh_walls.force[0].x)[k]);
    EXPECT_EQ((&a.mesh_walls.torque[0].x)[k], (&b.mesh_walls.torque[0].x)[k]);
  }
}

namespace {
// A vertical blade (two triangles in x = x0, y in [-a, a], z in [0, h]).
TriangleMesh blade_mesh(double x0, double a, double h) {
  TriangleMesh m;
  m.name = "blade";
  m.vertices = {{x0, -a, 0}, {x0, a, 0}, {x0, a, h}, {x0, -a, h}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}
}  // namespace

TEST(MeshBroadPhase, GivesTheStateOfASearchAtEveryStepAndRebuildsRarely) {
  // 289 spheres at rest on a floor, a blade coming at 0.2 m/s (a skin in 500 steps) that reaches them
  // after 3,000 steps and pushes into the first row: the
  // broad phase's lists against the same run with the lists dropped before every step (a full
  // search each step, what the pass did before it had a broad phase). Bit for bit.
  PairParams p;
  p.restitution = 0.4;
  p.friction = 0.5;
  Model m = one_material(p, 2e-6);
  m.meshes = {make_mesh_wall("floor", floor_mesh(0.019), PrescribedMotion{}, 0),
              make_mesh_wall("blade", blade_mesh(-0.0182, 0.019, 3 * kR),
                             PrescribedMotion::programme({{1.0, Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d::Zero()}},
                                                         Eigen::Vector3d::Zero()),
                             0)};
  std::vector<ParticleInit> ps = resting_layer(17, 2.0 * kR);  // side by side, edges at +-17 mm
  for (auto& q : ps) q.v = q.w = Vec3{};                       // at rest: the blade is what moves
  const long n = 4000;                                         // 1.6 mm: 1.2 mm to the first row, then 0.4 mm into it
  State a = make_state(m, ps), b = make_state(m, ps), c = make_state(m, ps);
  double blade_max = 0.0;
  for (long k = 0; k < n; ++k) {
    ASSERT_TRUE(advance(m, a, 1));
    blade_max = std::max(blade_max, norm(a.mesh_walls.force[1]));
  }
  for (long k = 0; k < n; ++k) {
    b.mesh_walls.broad = MeshBroadPhase{};
    ASSERT_TRUE(advance(m, b, 1));
  }
  EXPECT_GT(a.mesh_walls.contacts, 250);
  EXPECT_EQ(a.mesh_walls.contacts, b.mesh_walls.contacts);
  EXPECT_EQ(state_hash(a), state_hash(b));
  EXPECT_EQ(a.nl.builds, b.nl.builds);
  for (std::size_t q = 0; q < 2; ++q)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ((&a.mesh_walls.force[q].x)[k], (&b.mesh_walls.force[q].x)[k]) << q;
      EXPECT_EQ((&a.mesh_walls.torque[q].x)[k], (&b.mesh_walls.torque[q].x)[k]) << q;
    }
  // It did prune: the blade was rebuilt alone every few hundred steps, everything at the neighbour
  // list's rebuilds; far fewer searches than steps.
  const MeshBroadPhase& bp = a.mesh_walls.broad;
  EXPECT_GE(bp.mesh_builds, 5);
  EXPECT_LT(bp.full_builds + bp.mesh_builds, n / 20);
  EXPECT_GT(blade_max, 0.0) << "the blade never touched the bed";
  // The test can fail: lists that never learn the blade moved (its corners taken as they are now at
  // every step) lose the contacts it sweeps into.
  for (long k = 0; k < n; ++k) {
    if (!c.mesh_walls.broad.meshes.empty()) {
      const Pose pose = m.meshes[1].motion.at(static_cast<double>(c.step + 1) * m.dt);
      for (int j = 0; j < 8; ++j) {
        const MeshGeometry& g = *m.meshes[1].geometry;
        const Eigen::Vector3d bc{(j & 1) ? g.hi.x() : g.lo.x(), (j & 2) ? g.hi.y() : g.lo.y(),
                                 (j & 4) ? g.hi.z() : g.lo.z()};
        c.mesh_walls.broad.meshes[1].corners[static_cast<std::size_t>(j)] =
            to_vec3(m.meshes[1].motion.to_world(pose, bc));
      }
    }
    ASSERT_TRUE(advance(m, c, 1));
  }
  EXPECT_NE(state_hash(c), state_hash(a));
}

namespace {
// A sphere stuck by a JKR neck at zero load to a wall under it, launched upwards at v0: steps one
// at a time and returns the step of release (the first with no force after contact), the overlap
// at the last step with a force and that force on the particle (N, z).
struct Release {
  long step = -1;
  double overlap = 0.0, force = 0.0;
};
Release pull_off(const Model& m, bool mesh, double delta0, double v0) {
  std::vector<ParticleInit> ps(1);
  ps[0].x = {0.2e-3, 0.1e-3, kR - delta0};
  ps[0].v = {0, 0, v0};
  ps[0].radius = kR;
  State s = make_state(m, ps);
  Release r;
  double last_f = 0.0, last_d = 0.0;
  for (long k = 1; k <= 20000; ++k) {
    EXPECT_TRUE(advance(m, s, 1));
    const double fz = mesh ? -s.mesh_walls.force[0].z : -s.wall_force[0].z;
    if (fz == 0.0) {
      r = {k, last_d, last_f};
      return r;
    }
    last_f = fz;
    last_d = kR - s.x[0].z;
  }
  return r;
}
}  // namespace

TEST(MeshJkr, NeckToAMeshTriangleReleasesAtTheSameSeparationAndForceAsOffAPlane) {
  PairParams p;
  p.normal = NormalModel::kJkr;
  p.restitution = 1.0;  // no dashpot: the force at release is the neck's alone
  p.friction = 0.3;
  p.jkr.work_of_adhesion = 0.05;
  p.jkr.r_eff = kR;  // a sphere on a wall: R* = r; sizes the reach to the snap-off gap
  Model plane = one_material(p, 2e-8);
  plane.gravity = {0, 0, 0};
  plane.walls = {PlaneWall{"floor", {0, 0, 0}, {0, 0, 1}, 0, {}}};
  Model mesh = one_material(p, 2e-8);
  mesh.gravity = {0, 0, 0};
  mesh.meshes = {make_mesh_wall("floor", floor_mesh(0.01), PrescribedMotion{}, 0)};
  models::JkrParams q = p.jkr;
  q.e_eff = plane.pairs[0].e_star;
  const double delta0 = models::jkr_overlap_of_radius(q, models::jkr_zero_load_radius(q));
  const double delta_c = models::jkr_break_overlap(q);  // -1.1 um here
  ASSERT_LT(delta_c, -1e-7);
  ASSERT_GT(mesh.max_gap, -delta_c * 0.999);
  const double v0 = 0.05;  // escapes: its kinetic energy exceeds the neck's work to snap-off
  const Release a = pull_off(plane, false, delta0, v0), b = pull_off(mesh, true, delta0, v0);
  ASSERT_GT(a.step, 0);
  ASSERT_GT(b.step, 0);
  // Same step, same separation and force (the mesh contact is the plane's law; rounding only).
  EXPECT_EQ(a.step, b.step);
  EXPECT_NEAR(b.overlap, a.overlap, 1e-15);
  EXPECT_NEAR(b.force / a.force, 1.0, 1e-9);
  // Both release at the JKR separation (within one step of travel, |v| dt < 1e-9 m), not at contact.
  EXPECT_GE(b.overlap, delta_c);
  EXPECT_LT(b.overlap - delta_c, 2e-9);
  // The last force is the neck's tension near its break value -(5/6) pi W R*; F(delta) has a
  // square-root cusp at delta_c, so within about sqrt(2e-9 / 1.1e-6) ~ 4 %.
  const double f_break = -5.0 / 6.0 * kPi * q.work_of_adhesion * kR;
  EXPECT_NEAR(b.force / f_break, 1.0, 0.1);
}

TEST(TurningPlane, PoseCarriesThePointAndTurnsTheNormal) {
  PlaneWall w{"lid", {0.01, 0, 0.02}, {0, 0, -1}, 0, {}};
  w.motion.prescribed =
      PrescribedMotion::table({{0.0, Eigen::Vector3d::Zero(), 0.0}, {1.0, Eigen::Vector3d(0, 0, -0.01), kPi / 2}},
                              Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 0.02));
  const PlaneNow p = plane_at(w, 0.5);  // 5 mm down, turned 45 degrees about y through (0, 0, 20) mm
  const double c = std::cos(kPi / 4), s = std::sin(kPi / 4);
  EXPECT_NEAR(p.normal.x, -s, 1e-15);  // R_y(45) (0, 0, -1) = (-sin, 0, -cos)
  EXPECT_NEAR(p.normal.z, -c, 1e-15);
  EXPECT_NEAR(p.point.x, 0.01 * c, 1e-15);  // R_y(45) (10, 0, 0) mm + pivot + translation
  EXPECT_NEAR(p.point.z, 0.02 - 0.01 * s - 0.005, 1e-15);
  EXPECT_NEAR(p.pivot.z, 0.015, 1e-15);
  EXPECT_NEAR(p.omega.y, kPi / 2, 1e-12);
  EXPECT_NEAR(p.velocity.z, -0.01, 1e-15);
  // Without prescribed motion the old translation keys still apply.
  PlaneWall old{"floor", {0, 0, 0}, {0, 0, 1}, 0, {}};
  old.motion.velocity = {0, 0, 0.1};
  const PlaneNow o = plane_at(old, 0.2);
  EXPECT_NEAR(o.point.z, 0.02, 1e-15);
  EXPECT_EQ(o.pivot.z, o.point.z);
  EXPECT_EQ(norm(o.omega), 0.0);
}

TEST(TurningPlane, ActsLikeATurningFlatMeshAndReportsTorqueAboutThePivot) {
  // A sphere dropped with spin from just above a floor that slides and turns (about z, then about y through a
  // pivot 1 mm off the origin): the plane and a flat mesh under the same motion agree to rounding,
  // force and torque about the pivot included.
  PairParams p;
  p.restitution = 0.2;
  p.friction = 0.3;
  Model plane = one_material(p, 1e-6);
  plane.walls = {PlaneWall{"floor", {0, 0, 0}, {0, 0, 1}, 0, {}}};
  plane.walls[0].motion.prescribed = slide_and_turn();
  Model mesh = one_material(p, 1e-6);
  mesh.meshes = {make_mesh_wall("floor", floor_mesh(0.01), slide_and_turn(), 0)};
  std::vector<ParticleInit> ps(1);
  ps[0].x = {2e-3, -1e-3, 1.01 * kR};
  ps[0].v = {0.05, 0.02, -0.05};
  ps[0].w = {10, -20, 5};
  ps[0].radius = kR;
  State a = make_state(plane, ps), b = make_state(mesh, ps);
  long touching = 0;
  for (int k = 0; k < 60; ++k) {
    ASSERT_TRUE(advance(plane, a, 100));
    ASSERT_TRUE(advance(mesh, b, 100));
    // The same law and motion; the contact point comes from two computations: agree to rounding.
    EXPECT_NEAR(norm(a.x[0] - b.x[0]), 0.0, 1e-12) << k;
    EXPECT_NEAR(norm(a.v[0] - b.v[0]), 0.0, 1e-9) << k;
    EXPECT_NEAR(norm(a.w[0] - b.w[0]), 0.0, 1e-6) << k;
    const double f = norm(b.mesh_walls.force[0]);
    EXPECT_NEAR(norm(a.wall_force[0] - b.mesh_walls.force[0]), 0.0, 1e-9 * std::max(f, 1e-6)) << k;
    EXPECT_NEAR(norm(a.wall_torque[0] - b.mesh_walls.torque[0]), 0.0, 1e-9 * std::max(f, 1e-6) * 1e-2) << k;
    touching += b.mesh_walls.contacts;
  }
  EXPECT_GT(touching, 30);  // of 60 samples: it lands, bounces a little, then rides
  // The floor turned 30 degrees about z and then some about y: the sphere rides on it.
  const PlaneNow now = plane_at(plane.walls[0], static_cast<double>(a.step) * plane.dt);
  EXPECT_NEAR(dot(a.x[0] - now.point, now.normal), kR, 1e-5);
}

TEST(TurningPlane, TorqueOnAWallIsAboutItsPivot) {
  // A sphere resting on a still floor whose pivot is 5 mm from the contact: the floor carries the
  // weight, and its torque about the pivot is (x_c - pivot) x F = (0, (x0 - px) m g, 0).
  PairParams p;
  p.restitution = 0.1;
  p.friction = 0.5;
  Model m = one_material(p, 2e-6);
  const Eigen::Vector3d pivot(-2e-3, 1e-3, 0);
  m.walls = {PlaneWall{"floor", {0, 0, 0}, {0, 0, 1}, 0, {}}};
  m.walls[0].motion.prescribed =
      PrescribedMotion::table({{0.0, Eigen::Vector3d::Zero(), 0.0}}, Eigen::Vector3d::UnitZ(), pivot);
  const double e_star = m.pairs[0].e_star;
  const double delta0 = std::pow(mass() * 9.81 / (4.0 / 3.0 * e_star * std::sqrt(kR)), 2.0 / 3.0);
  std::vector<ParticleInit> ps(1);
  ps[0].x = {3e-3, 1e-3, kR - delta0};
  ps[0].radius = kR;
  State s = make_state(m, ps);
  ASSERT_TRUE(advance(m, s, 10000));  // 20 ms: the small oscillation is damped (e = 0.1)
  const double w = mass() * 9.81;
  // 1e-3: what is left of the contact oscillation after 20 ms.
  EXPECT_NEAR(s.wall_force[0].z / -w, 1.0, 1e-3);
  EXPECT_NEAR(s.wall_torque[0].y / ((3e-3 - pivot.x()) * w), 1.0, 1e-3);
  EXPECT_NEAR(s.wall_torque[0].x, 0.0, 1e-3 * w * 5e-3);
  // A mesh floor with the same pivot reports the same torque.
  Model mm = one_material(p, 2e-6);
  mm.meshes = {make_mesh_wall(
      "floor", floor_mesh(0.01),
      PrescribedMotion::table({{0.0, Eigen::Vector3d::Zero(), 0.0}}, Eigen::Vector3d::UnitZ(), pivot), 0)};
  State t = make_state(mm, ps);
  ASSERT_TRUE(advance(mm, t, 10000));
  EXPECT_NEAR(t.mesh_walls.torque[0].y / ((3e-3 - pivot.x()) * w), 1.0, 1e-3);
  EXPECT_NEAR(t.mesh_walls.torque[0].y / s.wall_torque[0].y, 1.0, 1e-9);
}

TEST(TurningPlane, TheNeighbourListCatchesAWallThatSweepsThroughTheBed) {
  // A wall turning fast about a pivot far from the bed moves far more than the skin between list
  // builds while the spheres are still: its reach must trigger the rebuilds that let it touch.
  PairParams p;
  p.restitution = 0.5;
  p.friction = 0.0;
  Model m = one_material(p, 5e-6);
  m.gravity = {0, 0, 0};
  // The plane x = -5 mm turns about the z axis through (-5, -15, 0) mm at 2 rad/s: at y = 0 it
  // advances 30 mm/s, a skin in 1300 steps; it reaches the spheres at x = 0 after 0.12-0.16 s.
  m.walls = {PlaneWall{"paddle", {-5e-3, 0, 0}, {1, 0, 0}, 0, {}}};
  m.walls[0].motion.prescribed = PrescribedMotion::programme(
      {{1.0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -2.0)}}, Eigen::Vector3d(-5e-3, -15e-3, 0));
  std::vector<ParticleInit> ps(3);
  for (int k = 0; k < 3; ++k) {
    ps[k].x = {0.0, (k - 1) * 3e-3, 0.0};
    ps[k].radius = kR;
  }
  State s = make_state(m, ps);
  ASSERT_TRUE(advance(m, s, 40000));  // 0.2 s
  // Every sphere was hit and pushed along +x (the wall turned 23 degrees, its normal near +x).
  for (std::size_t k = 0; k < 3; ++k) EXPECT_GT(s.v[k].x, 0.01) << k;
  EXPECT_GT(s.nl.builds, 10);  // the wall's sweep alone triggers them: the spheres are still
}

}  // namespace tdk::dem

// Whole-engine properties: energy conservation without damping or friction, identical results at
// 1 and 2 threads, checkpoint-restart bit-identity, contact history surviving rebuilds, memory.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <set>

#include "helpers.hpp"
#include "tdk/core/error.hpp"

namespace tdk::dem {
namespace {

// n spheres on a jittered lattice above the floor of a walled box.
std::vector<ParticleInit> lattice(int nx, int ny, int nz, double r, double a, double z0, std::uint64_t seed,
                                  double speed = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.05 * r, 0.05 * r), uv(-speed, speed);
  std::vector<ParticleInit> ps;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        ps.push_back({{(i - 0.5 * (nx - 1)) * a + u(rng), (j - 0.5 * (ny - 1)) * a + u(rng), z0 + k * a + u(rng)},
                      r * (1.0 + 0.1 * ((i + j + k) % 3)),
                      0,
                      {uv(rng), uv(rng), uv(rng)},
                      {}});
  return ps;
}

Model box(test::Scene sc, double half) {
  sc.lo = {-half, -half, 0};
  sc.hi = {half, half, 6 * half};
  Model m = sc.model(true);
  m.walls.push_back({"x0", {-half, 0, 0}, {1, 0, 0}, 0, {}});
  m.walls.push_back({"x1", {half, 0, 0}, {-1, 0, 0}, 0, {}});
  m.walls.push_back({"y0", {0, -half, 0}, {0, 1, 0}, 0, {}});
  m.walls.push_back({"y1", {0, half, 0}, {0, -1, 0}, 0, {}});
  return m;
}

TEST(Engine, ConservesEnergyWithoutDampingOrFriction) {
  test::Scene sc;
  sc.restitution = 1.0;
  sc.friction = 0.0;
  sc.gravity = {0, 0, -9.81};
  sc.dt = 2e-6;
  const Model m = box(sc, 6e-3);
  State s = make_state(m, lattice(5, 5, 4, 1e-3, 2.4e-3, 2e-3, 7, 0.3));
  const double e0 = measure(m, s).total();
  const double pe0 = measure(m, s).potential;
  long collisions = 0;
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    advance(m, s, 1000);
    const Measures me = measure(m, s);
    collisions += me.particle_contacts + me.wall_contacts;
    worst = std::max(worst, std::fabs(me.total() - e0));
  }
  EXPECT_GT(collisions, 100);  // many collisions happened
  // Velocity Verlet is symplectic: the energy error stays bounded, O(dt^2); 0.5 % of the potential
  // energy released is a bound with margin at dt = 2e-6 s (about 1/50 of the collision time).
  EXPECT_LT(worst, 5e-3 * std::fabs(pe0)) << "worst energy error " << worst << " J";
}

// Spheres thrown about at up to 1 m/s, so the list is rebuilt (and re-sorted) within 100 steps.
State settle_scene(const Model& m, int threads) {
  return make_state(m, lattice(16, 16, 9, 1e-3, 2.5e-3, 2e-3, 3, 1.0), threads);
}

TEST(Engine, GivesBitIdenticalResultsAtOneAndTwoThreads) {
  test::Scene sc;
  sc.gravity = {0, 0, -9.81};
  sc.cdt = true;
  sc.rolling_friction = 0.1;
  sc.dt = 5e-6;
  const Model m = box(sc, 20e-3);
  std::uint64_t h[2] = {};
  long builds = 0;
  for (int t = 1; t <= 2; ++t) {
    State s = settle_scene(m, t);
    ASSERT_GT(s.size(), kBlock);  // several force blocks, so overflow slots are exercised
    advance(m, s, 100, t);
    h[t - 1] = state_hash(s);
    builds = s.nl.builds;
  }
  EXPECT_GT(builds, 1);  // the list was rebuilt (and particles re-sorted) during the run
  EXPECT_EQ(h[0], h[1]);
}

// The batched Hertz-Mindlin kernel (forces.cpp, hm_lanes_compute) must do exactly what the
// per-contact kernel does: the same scene run through the mixed-model path (one contact_forces()
// call per contact) gives the same bits, with and without CDT rolling friction. The scene has
// several force blocks, polydisperse spheres, sliding, walls and list rebuilds.
TEST(Engine, BatchedHertzKernelMatchesThePerContactKernelBitForBit) {
  // With tdk's conventions and with the peer's (Conventions::kLiggghts, its own kernel instance).
  for (const bool peer : {false, true})
    for (const bool cdt : {true, false}) {
      test::Scene sc;
      sc.gravity = {0, 0, -9.81};
      sc.cdt = cdt;
      sc.rolling_friction = cdt ? 0.1 : 0.0;
      sc.dt = 5e-6;
      Model batched = box(sc, 20e-3);
      if (peer) {
        batched.pairs[0].conventions = Conventions::kLiggghts;
        finalize_model(batched);
      }
      ASSERT_EQ(batched.combo, cdt ? (peer ? ModelCombo::kHertzCdtPeer : ModelCombo::kHertzCdt)
                                   : (peer ? ModelCombo::kHertzNonePeer : ModelCombo::kHertzNone));
      Model scalar = batched;
      scalar.combo = ModelCombo::kMixed;
      State a = settle_scene(batched, 1), b = settle_scene(scalar, 1);
      advance(batched, a, 100, 1);
      advance(scalar, b, 100, 1);
      EXPECT_GT(a.nl.builds, 1);
      EXPECT_GT(measure(batched, a).particle_contacts, 500);  // about 870: many contacts compared
      EXPECT_EQ(state_hash(a), state_hash(b))
          << (cdt ? "Hertz + CDT" : "Hertz") << (peer ? ", peer's conventions" : "");
      // Two materials, every third sphere of the second: the pair constants come per contact.
      Model two = batched;
      two.materials.push_back(Material{"b", 2000.0, 2e7, 0.25});
      const PairParams base = batched.pairs[0];
      two.pairs.assign(4, base);
      for (int p = 0; p < 2; ++p)
        for (int q = 0; q < 2; ++q) {
          PairParams& pp = two.pair(p, q);
          pp.friction = p == q ? 0.5 : 0.3;
          pp.e_star =
              effective_modulus(two.materials[static_cast<std::size_t>(p)], two.materials[static_cast<std::size_t>(q)]);
          pp.g_star = effective_shear_modulus(two.materials[static_cast<std::size_t>(p)],
                                              two.materials[static_cast<std::size_t>(q)]);
        }
      finalize_model(two);
      ASSERT_EQ(two.combo, batched.combo);
      Model two_scalar = two;
      two_scalar.combo = ModelCombo::kMixed;
      std::vector<ParticleInit> ps = lattice(16, 16, 9, 1e-3, 2.5e-3, 2e-3, 3, 1.0);
      for (std::size_t k = 0; k < ps.size(); k += 3) ps[k].material = 1;
      State c = make_state(two, ps, 1), d = make_state(two_scalar, ps, 1);
      advance(two, c, 100, 1);
      advance(two_scalar, d, 100, 1);
      EXPECT_EQ(state_hash(c), state_hash(d)) << "two materials" << (peer ? ", peer's conventions" : "");
    }
}

// On a grid wider than one cell column brick (neighbor.cpp orders cells brick by brick), the
// half list holds every pair within r_i + r_j + skin exactly once: checked against all pairs.
TEST(Engine, NeighbourListHoldsEveryPairInReachOnAWideGrid) {
  test::Scene sc;
  sc.lo = {-0.1, -0.07, 0.0};
  sc.hi = {0.1, 0.07, 0.01};
  const Model m = sc.model(false);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-0.1, 0.1), uy(-0.07, 0.07), uz(0.0, 0.01), ur(0.8e-3, 1.2e-3);
  std::vector<ParticleInit> ps(4000);
  for (auto& p : ps) p = {{ux(rng), uy(rng), uz(rng)}, ur(rng), 0, {}, {}};
  const State s = make_state(m, ps);
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  for (std::uint32_t i = 0; i < s.size(); ++i)
    for (std::uint32_t k = s.nl.row[i]; k < s.nl.row[i + 1]; ++k) {
      ASSERT_GT(s.nl.j[k], i);
      EXPECT_TRUE(listed.insert({s.id[i], s.id[s.nl.j[k]]}).second);  // each pair once
    }
  long in_reach = 0;
  for (std::uint32_t i = 0; i < s.size(); ++i)
    for (std::uint32_t j = i + 1; j < s.size(); ++j) {
      const double rc = s.r[i] + s.r[j] + m.skin;
      if (norm2(s.x[i] - s.x[j]) >= rc * rc) continue;
      ++in_reach;
      const auto a = std::min(s.id[i], s.id[j]), b = std::max(s.id[i], s.id[j]);
      EXPECT_TRUE(listed.count({a, b}) + listed.count({b, a}) == 1) << "pair " << a << " " << b << " missing";
    }
  EXPECT_GT(in_reach, 500);
  EXPECT_EQ(static_cast<long>(listed.size()), in_reach);
}

TEST(Engine, ContinuesBitIdenticallyFromACheckpoint) {
  test::Scene sc;
  sc.gravity = {0, 0, -9.81};
  sc.cdt = true;
  sc.rolling_friction = 0.1;
  sc.dt = 5e-6;
  const Model m = box(sc, 10e-3);
  State s = make_state(m, lattice(8, 8, 6, 1e-3, 2.3e-3, 2e-3, 5));
  advance(m, s, 200);
  const auto file = std::filesystem::temp_directory_path() / "tdk_dem_ckpt_test.bin";
  save_checkpoint(file, s, 42);
  advance(m, s, 300);
  const std::uint64_t straight = state_hash(s);
  State r = load_checkpoint(file, 42, m);
  advance(m, r, 300);
  EXPECT_EQ(state_hash(r), straight);
  EXPECT_THROW(load_checkpoint(file, 43, m), RuntimeError);  // another study's checkpoint
  // A truncated file is refused with a message, not read as garbage.
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
  EXPECT_THROW(load_checkpoint(file, 42, m), RuntimeError);
  std::filesystem::remove(file);
}

TEST(Engine, KeepsContactHistoryThroughRebuildsAndResorting) {
  // The same sheared pile, once with the list rebuilt (and re-sorted) every step, once only when
  // needed: the tangential histories must carry over, so the trajectories agree to round-off.
  test::Scene sc;
  sc.gravity = {0, 0, -9.81};
  sc.dt = 5e-6;
  const Model m = box(sc, 6e-3);
  State a = make_state(m, lattice(5, 5, 3, 1e-3, 2.1e-3, 1.2e-3, 9));
  advance(m, a, 2000);  // let contacts form and load tangentially
  State b = a;
  for (int k = 0; k < 200; ++k) {
    advance(m, a, 1);
    rebuild(m, b);
    advance(m, b, 1);
  }
  EXPECT_GT(b.nl.builds, a.nl.builds + 150);
  std::vector<Vec3> xa(a.size()), xb(b.size());
  for (std::size_t k = 0; k < a.size(); ++k) xa[a.id[k]] = a.x[k];
  for (std::size_t k = 0; k < b.size(); ++k) xb[b.id[k]] = b.x[k];
  double worst = 0;
  for (std::size_t k = 0; k < xa.size(); ++k) worst = std::max(worst, norm(xa[k] - xb[k]));
  // Only the order of additions differs: 1e-12 m is 1e-9 of a radius, far below any history loss
  // (dropping the history moves contacts by ~1e-7 m over these steps).
  EXPECT_LT(worst, 1e-12);
}

TEST(Engine, HoldsUnderOneKilobytePerParticle) {
  test::Scene sc;
  sc.gravity = {0, 0, -9.81};
  const Model m = box(sc, 10e-3);
  State s = make_state(m, lattice(8, 8, 8, 1e-3, 2.05e-3, 1.1e-3, 1));
  EXPECT_LT(bytes_per_particle(s), 1024.0);
}

TEST(Engine, StopsCleanlyWhenTheStateBecomesNonFinite) {
  test::Scene sc;
  const Model m = sc.model(false);
  State s = make_state(m, {ParticleInit{{0, 0, 0}, 1e-3, 0, {0, 0, 0}, {}}});
  s.v[0].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(advance(m, s, 10));
  EXPECT_EQ(s.step, 1);  // stopped at the first bad step
}

TEST(TimeStep, RayleighTimeOfThePeerCaseMatchesTheNote) {
  // ../shared/notes/dem-models.md: E = 5 MPa, nu = 0.3, rho = 1500, R = 0.6 mm -> T_R = 5.69e-5 s.
  EXPECT_NEAR(rayleigh_time(Material{"bed", 1500, 5e6, 0.3}, 0.6e-3), 5.69e-5, 0.01e-5);
}

}  // namespace
}  // namespace tdk::dem

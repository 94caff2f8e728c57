// Insertion: random fills of a box, a cylinder and a closed mesh without overlaps, deterministic by
// seed; targets by count and solid fraction; lattices; size distributions against their moments.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tdk/core/error.hpp"
#include "tdk/dem/insertion.hpp"
#include "tdk/dem/mesh.hpp"

using namespace tdk::dem;
constexpr double kPi = std::numbers::pi;

namespace {
void expect_valid(const FillResult& r, const Region& g, const MeshTopology* topo = nullptr,
                  const MeshIndex* idx = nullptr) {
  for (std::size_t a = 0; a < r.particles.size(); ++a) {
    const auto& p = r.particles[a];
    // Lattices place touching spheres: allow rounding (1e-9 relative, the lattice's own slack).
    ASSERT_TRUE(sphere_inside(g, p.x, p.radius * (1 - 2e-9), topo, idx)) << a;
    for (std::size_t b = a + 1; b < r.particles.size(); ++b) {
      const auto& q = r.particles[b];
      ASSERT_GE(norm(p.x - q.x), (p.radius + q.radius) * (1 - 1e-12)) << a << " " << b;
    }
  }
}
TriangleMesh unit_cube(double s) {
  TriangleMesh m;
  m.name = "cube";
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back(s * (k & 1), s * ((k >> 1) & 1), s * ((k >> 2) & 1));
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : faces) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}
}  // namespace

TEST(RandomFill, BoxToACountIsNonOverlappingAndDeterministic) {
  FillSpec s;
  s.region = Region::box({0, 0, 0}, {0.01, 0.01, 0.02});
  s.sizes = SizeDistribution::uniform(0.4e-3, 0.6e-3);
  s.mix.materials = {0, 1};
  s.mix.fractions = {0.7, 0.3};
  s.count = 500;
  s.seed = 42;
  const FillResult a = random_fill(s);
  ASSERT_TRUE(a.reached) << a.message;
  ASSERT_EQ(a.particles.size(), 500u);
  expect_valid(a, s.region);
  int ones = 0;
  for (const auto& p : a.particles) ones += p.material == 1;
  EXPECT_NEAR(ones / 500.0, 0.3, 5 * std::sqrt(0.21 / 500));  // binomial, 5 sigma
  const FillResult b = random_fill(s);
  for (std::size_t k = 0; k < a.particles.size(); ++k) {
    EXPECT_EQ(a.particles[k].x, b.particles[k].x);  // bit-identical for the same seed
    EXPECT_EQ(a.particles[k].radius, b.particles[k].radius);
  }
  s.seed = 43;
  EXPECT_NE(random_fill(s).particles[0].x, a.particles[0].x);
}

TEST(RandomFill, SolidFractionTargetIsMetAndJammingIsReported) {
  FillSpec s;
  s.region = Region::cylinder({0, 0, 0}, {0, 0, 1}, 6e-3, 10e-3);
  s.sizes = SizeDistribution::constant(0.5e-3);
  s.solid_fraction = 0.25;
  const FillResult r = random_fill(s);
  ASSERT_TRUE(r.reached) << r.message;
  expect_valid(r, s.region);
  // The radii are drawn until their volume reaches the target: at most one sphere beyond it.
  const double vp = 4.0 / 3.0 * kPi * std::pow(0.5e-3, 3) / s.region.volume();
  EXPECT_GE(r.solid_fraction, 0.25);
  EXPECT_LT(r.solid_fraction, 0.25 + vp + 1e-12);
  // Random sequential addition cannot reach 0.55 (it jams near 0.38): reported, not faked.
  s.solid_fraction = 0.55;
  s.attempts_per_particle = 300;
  const FillResult j = random_fill(s);
  EXPECT_FALSE(j.reached);
  EXPECT_LT(j.solid_fraction, 0.45);
  EXPECT_NE(j.message.find("jams"), std::string::npos);
}

TEST(RandomFill, ClosedMeshRegionKeepsSpheresInsideAndRefusesAnOpenMesh) {
  const TriangleMesh cube = unit_cube(8e-3);
  FillSpec s;
  s.region = Region::closed_mesh(&cube);
  s.sizes = SizeDistribution::constant(0.6e-3);
  s.count = 150;
  const FillResult r = random_fill(s);
  ASSERT_TRUE(r.reached) << r.message;
  const MeshTopology topo = build_topology(cube);
  const MeshIndex idx(cube, 1.2e-3);
  expect_valid(r, s.region, &topo, &idx);
  // Same as a box of the cube's size: the mesh test agrees with the box test on every sphere.
  const Region box = Region::box({0, 0, 0}, {8e-3, 8e-3, 8e-3});
  for (const auto& p : r.particles) EXPECT_TRUE(sphere_inside(box, p.x, p.radius));
  TriangleMesh open = cube;
  open.triangles.pop_back();
  s.region.mesh = &open;
  EXPECT_THROW(random_fill(s), tdk::InputError);
}

TEST(LatticeFill, CubicAndFccCountsInABox) {
  const Region box = Region::box({0, 0, 0}, {10e-3, 10e-3, 10e-3});
  const SizeDistribution d = SizeDistribution::constant(0.5e-3);
  const FillResult c = lattice_fill(box, Lattice::kCubic, 0.0, d, {}, 1);
  EXPECT_EQ(c.particles.size(), 1000u);  // 10 x 10 x 10 touching spheres
  EXPECT_NEAR(c.solid_fraction, kPi / 6.0, 1e-12);
  expect_valid(c, box);
  const FillResult f = lattice_fill(box, Lattice::kFcc, 0.0, d, {}, 1);
  expect_valid(f, box);
  // FCC packs denser than cubic in the same box (pi/(3 sqrt 2) = 0.74 in the bulk; the walls cut it).
  EXPECT_GT(f.particles.size(), c.particles.size());
  const FillResult capped = lattice_fill(box, Lattice::kCubic, 0.0, d, {}, 1, 5000);
  EXPECT_FALSE(capped.reached);
}

TEST(SizeDistribution, SamplesHaveTheRightMoments) {
  InsertionRng rng(7);
  const int n = 40000;
  auto moments = [&](const SizeDistribution& d, double& mean, double& sd, double& lo, double& hi) {
    double s = 0, s2 = 0;
    lo = INFINITY;
    hi = -INFINITY;
    for (int k = 0; k < n; ++k) {
      const double r = rng.radius(d);
      s += r;
      s2 += r * r;
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    mean = s / n;
    sd = std::sqrt(s2 / n - mean * mean);
  };
  double mean, sd, lo, hi;
  // Uniform [a, b]: mean (a+b)/2, sd (b-a)/sqrt(12); 5 standard errors.
  moments(SizeDistribution::uniform(1.0, 2.0), mean, sd, lo, hi);
  EXPECT_NEAR(mean, 1.5, 5 * (1 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_NEAR(sd, 1 / std::sqrt(12.0), 0.01);
  // Normal truncated symmetrically at +-1 sd: mean unchanged, sd = sqrt(1 - 2 phi(1)/(2 Phi(1) - 1)).
  moments(SizeDistribution::normal(1.0, 0.1, 0.9, 1.1), mean, sd, lo, hi);
  const double phi1 = std::exp(-0.5) / std::sqrt(2 * kPi), cdf = std::erf(1 / std::sqrt(2.0));
  const double sd_t = 0.1 * std::sqrt(1 - 2 * phi1 / cdf);
  EXPECT_NEAR(mean, 1.0, 5 * sd_t / std::sqrt(n));
  EXPECT_NEAR(sd / sd_t, 1.0, 0.02);
  EXPECT_GE(lo, 0.9);
  EXPECT_LE(hi, 1.1);
  // Lognormal untruncated (wide bounds): mean = median exp(s^2/2).
  moments(SizeDistribution::lognormal(1.0, 0.2, 1e-3, 1e3), mean, sd, lo, hi);
  const double m_ln = std::exp(0.02), sd_ln = m_ln * std::sqrt(std::exp(0.04) - 1);
  EXPECT_NEAR(mean, m_ln, 5 * sd_ln / std::sqrt(n));
  // Discrete: frequencies by weight (binomial, 5 sigma).
  const SizeDistribution disc = SizeDistribution::discrete({1.0, 2.0, 3.0}, {1, 2, 1});
  int c2 = 0;
  for (int k = 0; k < n; ++k) c2 += rng.radius(disc) == 2.0;
  EXPECT_NEAR(c2 / double(n), 0.5, 5 * std::sqrt(0.25 / n));
  // Bad definitions are named.
  const SizeDistribution bad = SizeDistribution::uniform(2.0, 1.0);
  ASSERT_EQ(bad.validate().size(), 1u);
  EXPECT_NE(bad.validate()[0].find("max"), std::string::npos);
}

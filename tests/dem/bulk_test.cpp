// Bulk measures against closed forms: sphere–box volumes (cap, octant, partition of unity), lattice
// solid fractions (simple cubic pi/6, FCC pi/(3 sqrt 2)) and coordination numbers (6, 12), and the
// heap fit on hand-made cones and ridges of known slope.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tdk/dem/bulk.hpp"

namespace tdk::dem {
namespace {

constexpr double kPi = std::numbers::pi;
double ball(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

TEST(DiskRectangleArea, MatchesHalfQuarterAndSegmentClosedForms) {
  const double rho = 2.0;
  EXPECT_NEAR(disk_rectangle_area(rho, -5, 5, -5, 5), kPi * rho * rho, 1e-13);
  EXPECT_NEAR(disk_rectangle_area(rho, 0, 5, -5, 5), 0.5 * kPi * rho * rho, 1e-13);
  EXPECT_NEAR(disk_rectangle_area(rho, 0, 5, 0, 5), 0.25 * kPi * rho * rho, 1e-13);
  for (double d : {-1.5, -0.3, 0.0, 0.7, 1.9}) {
    // Circular segment beyond the chord X = d: rho^2 acos(d/rho) - d sqrt(rho^2 - d^2).
    const double seg = rho * rho * std::acos(d / rho) - d * std::sqrt(rho * rho - d * d);
    EXPECT_NEAR(disk_rectangle_area(rho, d, 9, -9, 9), seg, 1e-12) << d;
    EXPECT_NEAR(disk_rectangle_area(rho, -9, 9, -9, d), kPi * rho * rho - seg, 1e-12) << d;
  }
}

TEST(SphereBoxVolume, MatchesTheCapFormulaForOnePlaneCut) {
  const double r = 1.3;
  for (double h : {0.01, 0.2, 0.9, 1.3, 2.0, 2.55}) {
    // Cap of height h: pi h^2 (3r - h) / 3.
    const double cap = kPi * h * h * (3.0 * r - h) / 3.0;
    const double v = sphere_box_volume({0.1, -0.2, 0.4}, r, {-5, -5, 0.4 + r - h}, {5, 5, 5});
    EXPECT_NEAR(v, cap, 1e-12 * ball(r)) << "h = " << h;
  }
}

TEST(SphereBoxVolume, GivesAnOctantWhenTheBoxCornerIsTheCentre) {
  const double r = 0.7;
  EXPECT_NEAR(sphere_box_volume({1, 2, 3}, r, {1, 2, 3}, {9, 9, 9}), ball(r) / 8.0, 1e-13);
  EXPECT_NEAR(sphere_box_volume({1, 2, 3}, r, {-9, 2, 3}, {9, 9, 9}), ball(r) / 4.0, 1e-13);
  EXPECT_NEAR(sphere_box_volume({1, 2, 3}, r, {-9, -9, -9}, {9, 9, 9}), ball(r), 1e-15);
}

TEST(SphereBoxVolume, SumsToTheSphereOverAnyGridOfBoxes) {
  // Partition of unity: the volumes in the cells of a random 4x4x4 grid through the sphere add
  // up to the whole sphere. Every cut type (faces, edges, corners, cells inside) occurs.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 c{0.01 * trial, -0.02 * trial, 0.03};
    const double r = 1.0;
    std::array<std::array<double, 5>, 3> g{};
    for (auto& axis : g) {
      axis = {-3.0, u(rng), u(rng), u(rng), 3.0};
      std::sort(axis.begin(), axis.end());
    }
    double sum = 0.0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k)
          sum += sphere_box_volume(c, r, {g[0][i], g[1][j], g[2][k]}, {g[0][i + 1], g[1][j + 1], g[2][k + 1]});
    // 1e-12 relative: the quadrature error of 64 pieces, well above rounding.
    EXPECT_NEAR(sum, ball(r), 1e-12 * ball(r)) << "trial " << trial;
  }
}

// Lattice points with spacing a: simple cubic (one per cell) or FCC (four per cubic cell).
std::vector<Vec3> lattice(bool fcc, double a, int n) {
  std::vector<Vec3> x;
  const std::vector<Vec3> basis =
      fcc ? std::vector<Vec3>{{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}} : std::vector<Vec3>{{0, 0, 0}};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& b : basis) x.push_back(a * Vec3{i + b.x, j + b.y, k + b.z});
  return x;
}

TEST(SolidFraction, IsPiOverSixForSimpleCubicAndPiOverThreeRootTwoForFcc) {
  const double r = 1e-3;
  // Any box spanning a whole number of lattice cells, at any offset, holds exactly one cell's
  // worth of sphere volume per cell: the fraction is exact up to the 1e-12 quadrature error.
  const auto sc = lattice(false, 2 * r, 10);
  const std::vector<double> rs(sc.size(), r);
  const Vec3 off{0.37 * r, 1.21 * r, 0.05 * r};
  const SolidFraction f = solid_fraction(sc, rs, Vec3{4 * r, 4 * r, 4 * r} + off, Vec3{14 * r, 12 * r, 16 * r} + off);
  EXPECT_NEAR(f.fraction, kPi / 6.0, 1e-11);
  EXPECT_NEAR(f.region_volume, 10 * r * 8 * r * 12 * r, 1e-20);

  const double a = 2.0 * std::sqrt(2.0) * r;  // FCC: spheres touch along the face diagonals
  const auto fcc = lattice(true, a, 8);
  const std::vector<double> rf(fcc.size(), r);
  const Vec3 o2{0.3 * a, 0.71 * a, 0.5 * a};
  const SolidFraction g = solid_fraction(fcc, rf, Vec3{2 * a, 2 * a, 2 * a} + o2, Vec3{5 * a, 4 * a, 6 * a} + o2);
  EXPECT_NEAR(g.fraction, kPi / (3.0 * std::sqrt(2.0)), 1e-11);
}

TEST(Coordination, IsSixForSimpleCubicAndTwelveForFcc) {
  const double r = 1e-3;
  // Spacing a hair under touching (overlap 1e-9 r), the way settled soft spheres touch.
  const auto sc = lattice(false, 2 * r * (1 - 1e-9), 8);
  const Coordination c =
      coordination(sc, std::vector<double>(sc.size(), r), {2.5 * r, 2.5 * r, 2.5 * r}, {11 * r, 11 * r, 11 * r});
  EXPECT_EQ(c.particles, 4 * 4 * 4);
  EXPECT_DOUBLE_EQ(c.mean, 6.0);
  EXPECT_EQ(c.rattlers, 0);
  const double a = 2.0 * std::sqrt(2.0) * r * (1 - 1e-9);
  const auto fcc = lattice(true, a, 6);
  const Coordination f =
      coordination(fcc, std::vector<double>(fcc.size(), r), {1.9 * a, 1.9 * a, 1.9 * a}, {4.1 * a, 4.1 * a, 4.1 * a});
  EXPECT_GT(f.particles, 30);
  EXPECT_DOUBLE_EQ(f.mean, 12.0);
  // A gap that does not reach the second shell (distance a) changes nothing; a gap that does adds its 6.
  EXPECT_DOUBLE_EQ(coordination(fcc, std::vector<double>(fcc.size(), r), {1.9 * a, 1.9 * a, 1.9 * a},
                                {4.1 * a, 4.1 * a, 4.1 * a}, 0.1 * r)
                       .mean,
                   12.0);
  EXPECT_DOUBLE_EQ(coordination(fcc, std::vector<double>(fcc.size(), r), {1.9 * a, 1.9 * a, 1.9 * a},
                                {4.1 * a, 4.1 * a, 4.1 * a}, 1.0 * r)
                       .mean,
                   18.0);
}

TEST(Coordination, CountsIsolatedSpheresAsRattlers) {
  const std::vector<Vec3> x = {{0, 0, 0}, {1.9e-3, 0, 0}, {10e-3, 0, 0}, {0, 1.9e-3, 0}};
  const Coordination c = coordination(x, std::vector<double>(4, 1e-3), {-1, -1, -1}, {1, 1, 1});
  EXPECT_EQ(c.particles, 4);
  EXPECT_EQ(c.rattlers, 3);  // one isolated, two with a single contact
  EXPECT_DOUBLE_EQ(c.mean, 4.0 / 4.0);
  EXPECT_DOUBLE_EQ(c.mean_without_rattlers, 2.0);
}

// A heap made by hand: spheres on a hexagonal-ish grid filling z + r <= H - tan(theta) s, where s
// is the distance from the axis (cone) or |x| (ridge), so the free surface has slope tan(theta).
std::vector<Vec3> heap(bool cone, double theta, double r, double height, std::vector<double>& radii) {
  std::vector<Vec3> x;
  const double a = 2.0 * r;
  const double run = height / std::tan(theta);
  const int n = static_cast<int>(run / a) + 2;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.2 * r, 0.2 * r);
  for (int i = -n; i <= n; ++i)
    for (int j = cone ? -n : 0; j <= (cone ? n : 3); ++j)
      for (int k = 0; k * a < height; ++k) {
        const Vec3 p{i * a + u(rng), j * a + u(rng), r + k * a};
        const double s = cone ? std::hypot(p.x, p.y) : std::fabs(p.x);
        const double top = height - std::tan(theta) * s;
        if (p.z + r > top) continue;
        x.push_back(p);
      }
  // A surface layer exactly on the slope, so the profile's top is the slope itself.
  for (double s = 0.0; s < run; s += 0.5 * r)
    for (int q = 0; q < (cone ? 24 : 4); ++q) {
      const double phi = 2.0 * kPi * q / 24.0;
      const double z = height - std::tan(theta) * s - r;
      if (z < r) continue;
      x.push_back(cone ? Vec3{s * std::cos(phi), s * std::sin(phi), z} : Vec3{(q % 2 ? s : -s), q * a, z});
    }
  radii.assign(x.size(), r);
  return x;
}

TEST(HeapFit, RecoversTheSlopeOfAHandMadeCone) {
  for (double deg : {22.0, 30.0, 38.0}) {
    std::vector<double> radii;
    const double r = 1e-3;
    const auto x = heap(true, deg * kPi / 180.0, r, 40 * r, radii);
    HeapSpec hs;
    hs.profile = HeapSpec::Profile::kRadial;
    hs.bin_width = 2 * r;
    const HeapProfile p = fit_heap(x, radii, hs);
    ASSERT_TRUE(std::isfinite(p.angle)) << p.message;
    EXPECT_NEAR(p.height, 40 * r, 1.5 * r);
    EXPECT_GE(p.right.bins.size(), 8u);
    // 0.5 deg: the surface points sit on the slope exactly; the top of a bin is its inner edge,
    // which shifts every bin alike and leaves the slope.
    EXPECT_NEAR(p.angle * 180.0 / kPi, deg, 0.5) << deg;
  }
}

TEST(HeapFit, FitsBothFlanksOfARidgeAndIgnoresToeAndCrest) {
  std::vector<double> radii;
  const double r = 1e-3, deg = 27.0;
  auto x = heap(false, deg * kPi / 180.0, r, 30 * r, radii);
  // A rolled-away toe particle and a bump on the crest: outside the fitted band, so no effect.
  x.push_back({-150 * r, 0, r});
  x.push_back({0, 0, 33 * r});
  radii.resize(x.size(), r);
  HeapSpec hs;
  hs.profile = HeapSpec::Profile::kX;
  hs.bin_width = 2 * r;
  hs.fit_from = 0.25;
  hs.fit_to = 0.75;
  const HeapProfile p = fit_heap(x, radii, hs);
  ASSERT_TRUE(std::isfinite(p.left.angle) && std::isfinite(p.right.angle)) << p.message;
  EXPECT_NEAR(p.left.angle * 180.0 / kPi, deg, 0.5);
  EXPECT_NEAR(p.right.angle * 180.0 / kPi, deg, 0.5);
  EXPECT_GT(p.left.slope, 0.0);
  EXPECT_LT(p.right.slope, 0.0);
  for (int b : p.left.bins) EXPECT_LE(p.h[static_cast<std::size_t>(b)], 0.75 * p.height);
}

TEST(HeapFit, ReportsWhyWhenTheHeapIsTooFlat) {
  const std::vector<Vec3> x = {{0, 0, 1e-3}, {2e-3, 0, 1e-3}};
  HeapSpec hs;
  hs.bin_width = 2e-3;
  const HeapProfile p = fit_heap(x, std::vector<double>(2, 1e-3), hs);
  EXPECT_TRUE(std::isnan(p.angle));
  EXPECT_FALSE(p.message.empty());
}

TEST(TheilSen, IgnoresAnOutlierThatPullsLeastSquares) {
  std::vector<double> s = {0, 1, 2, 3, 4, 5, 6}, h;
  for (double v : s) h.push_back(1.0 - 0.5 * v);
  h[6] = 40.0;  // one wild point
  double m = 0, c = 0;
  theil_sen(s, h, m, c);
  EXPECT_NEAR(m, -0.5, 1e-12);
  EXPECT_NEAR(c, 1.0, 1e-12);
}

}  // namespace
}  // namespace tdk::dem

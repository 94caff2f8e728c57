// Noncircular pitch curves against the closed form of an elliptical pair.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tdk/gears/noncircular.hpp"

using namespace tdk::gears;

TEST(NoncircularGears, EllipticalPairMatchesItsClosedForm) {
  const double a_e = 0.03, e = 0.3;
  const int m = 2000;
  std::vector<double> ratio(m);
  for (int j = 0; j < m; ++j) ratio[static_cast<std::size_t>(j)] = ellipse_ratio(e, 2 * std::numbers::pi * j / m);
  const PitchPair p = pitch_pair(ratio, 2 * a_e);
  for (int j = 0; j < m; j += 37) {
    const double d1 = 2 * std::numbers::pi * j / m;
    const auto uj = static_cast<std::size_t>(j);
    // Radii are algebraic: rounding only (1e-15 m).
    EXPECT_NEAR(p.driver.r[uj], ellipse_driver_radius(a_e, e, d1), 1e-15);
    // Cumulative trapezoid on 2000 steps: error O(h²·max|f″|) ≈ 1e-6 rad.
    EXPECT_NEAR(p.driven.theta[uj], ellipse_driven_angle(e, d1), 2e-6);
  }
  // Closure: the trapezoid rule is spectrally accurate for periodic integrands (1e-12 rad).
  EXPECT_NEAR(p.driven.turn, 2 * std::numbers::pi, 1e-12);
  // Identical ellipses: equal perimeters, equal rolled arcs. The driven curve is integrated on its own
  // non-uniform angles (trapezoid, O(h²) with h = π/1000): 1e-6 relative.
  EXPECT_NEAR(p.driver.perimeter(), p.driven.perimeter(), 1e-6 * p.driver.perimeter());
  for (std::size_t j = 0; j <= static_cast<std::size_t>(m); j += 100)
    EXPECT_NEAR(p.driver_arc[j], p.driven_arc[j], 1e-6 * p.driver.perimeter());
  // An ellipse is convex everywhere; the curvature at the perihelion is 1/p·(1+e)²/... check sign only.
  for (double k : p.driver.curvature()) EXPECT_GT(k, 0.0);
  // Curvature of an ellipse at the end of the major axis: a/b² (b² = a²(1 − e²)); 1e-6 relative (FD 4th order).
  const double kap_vertex = a_e / (a_e * a_e * (1 - e * e));
  EXPECT_NEAR(p.driver.curvature()[0], kap_vertex, 1e-6 * kap_vertex);
}

TEST(NoncircularGears, ConstantRatioGivesCircles) {
  std::vector<double> ratio(64, 2.0);
  const PitchPair p = pitch_pair(ratio, 0.09);
  for (std::size_t j = 0; j < 64; ++j) {
    EXPECT_NEAR(p.driver.r[j], 0.03, 1e-15);
    EXPECT_NEAR(p.driven.r[j], 0.06, 1e-15);
  }
  EXPECT_NEAR(p.driven.turn, std::numbers::pi, 1e-14);  // the driven gear turns half as far
  const auto cut = cutting_check(p.driver, 0.002, 20.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(cut.teeth, 30);  // 2π·30 mm / (π·2 mm)
  EXPECT_NEAR(cut.perimeter_error, 0.0, 1e-12);
  EXPECT_FALSE(cut.undercut);  // ρ = 30 mm > 2·17.1/2 = 17.1 mm
  EXPECT_TRUE(cut.concave_ranges.empty());
}

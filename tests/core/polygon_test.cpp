// Polygon simplicity and ear-clipping triangulation, checked by what a watertight extrusion needs:
// the triangle count (n + 2h − 2), every triangle counter-clockwise, the areas summing to the
// polygon's, every ring edge used once in its own direction and every inner edge once each way.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "tdk/core/error.hpp"
#include "tdk/core/polygon.hpp"

using tdk::Point2;
using tdk::Ring;

namespace {

Ring circle(double cx, double cy, double r, int n, bool ccw = true) {
  Ring o;
  for (int k = 0; k < n; ++k) {
    const double a = (ccw ? 1 : -1) * 2 * std::numbers::pi * k / n;
    o.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return o;
}

// Checks the triangulation of outer minus holes; returns the summed triangle area.
void expect_watertight_caps(const Ring& outer, const std::vector<Ring>& holes) {
  const auto tri = tdk::triangulate(outer, holes);
  std::vector<Point2> v(outer);
  std::size_t h = 0;
  for (const Ring& r : holes) v.insert(v.end(), r.begin(), r.end()), ++h;
  ASSERT_EQ(tri.size(), v.size() + 2 * h - 2);
  double area = 0.0, scale = 0.0;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : tri) {
    const Point2 &a = v[t[0]], &b = v[t[1]], &c = v[t[2]];
    const double a2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    EXPECT_GE(a2, -1e-12 * std::abs(tdk::ring_area2(outer)));  // counter-clockwise (zero: a straight vertex)
    area += a2;
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  }
  double expected = std::abs(tdk::ring_area2(outer));
  for (const Ring& r : holes) expected -= std::abs(tdk::ring_area2(r));
  scale = std::abs(tdk::ring_area2(outer));
  EXPECT_NEAR(area, expected, 1e-12 * scale);  // a partition: the areas add up to rounding
  // Ring edges: once, in the ring's direction with the material on the left (outer CCW, holes CW).
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> ring_edges;
  std::uint32_t o = 0;
  auto ring = [&](const Ring& r, bool ccw) {
    const auto n = static_cast<std::uint32_t>(r.size());
    const bool fwd = (tdk::ring_area2(r) > 0) == ccw;
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t a = o + k, b = o + (k + 1) % n;
      ring_edges[fwd ? std::pair{a, b} : std::pair{b, a}] = 1;
    }
    o += n;
  };
  ring(outer, true);
  for (const Ring& r : holes) ring(r, false);
  std::size_t bad = 0;
  for (const auto& [e, n] : edges) {
    const auto back = edges.find({e.second, e.first});
    const int nb = back == edges.end() ? 0 : back->second;
    if (ring_edges.count(e))
      bad += !(n == 1 && nb == 0);
    else
      bad += !(n == 1 && nb == 1);
  }
  for (const auto& [e, n] : ring_edges) bad += !edges.count(e);
  EXPECT_EQ(bad, 0u);
}

}  // namespace

TEST(Triangulate, SquareWithASquareHoleGivesEightTriangles) {
  const Ring outer{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  const Ring hole{{1, 1}, {3, 1}, {3, 3}, {1, 3}};  // counter-clockwise: turned round inside
  expect_watertight_caps(outer, {hole});
  EXPECT_EQ(tdk::triangulate(outer, {hole}).size(), 8u);
}

TEST(Triangulate, ClockwiseCombWithStraightRunsKeepsEveryVertex) {
  // A comb of 20 teeth (half its vertices reflex) with 5 points on each straight edge of the base,
  // given clockwise: the straight points must stay (zero-area ears), or the sides would meet T-junctions.
  Ring r;
  for (int k = 0; k <= 5; ++k) r.push_back({20.0 * k / 5, 0.0});
  for (int t = 19; t >= 0; --t) {
    r.push_back({t + 1.0, 3.0});
    r.push_back({t + 0.5, 3.0});
    r.push_back({t + 0.5, 1.0});
    r.push_back({t + 0.0, 1.0});
  }
  r.pop_back();  // (0, 1) continues straight down to (0, 0)
  std::reverse(r.begin(), r.end());
  ASSERT_LT(tdk::ring_area2(r), 0);
  ASSERT_TRUE(tdk::rings_are_simple({r}));
  expect_watertight_caps(r, {});
}

TEST(Triangulate, GearLikeRingWithTwoHolesMatchesItsArea) {
  // 3000 points on r = 30 + 2 sin(40θ) (teeth and roots, reflex at every root) with two bores.
  Ring outer;
  for (int k = 0; k < 3000; ++k) {
    const double a = 2 * std::numbers::pi * k / 3000, rr = 30 + 2 * std::sin(40 * a);
    outer.push_back({rr * std::cos(a), rr * std::sin(a)});
  }
  const std::vector<Ring> holes{circle(-10, 0, 4, 96), circle(12, 3, 5, 60, false)};
  ASSERT_TRUE(tdk::rings_are_simple({outer, holes[0], holes[1]}));
  expect_watertight_caps(outer, holes);
}

TEST(Triangulate, AHoleOutsideTheRingIsRefused) {
  const Ring outer{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_THROW(tdk::triangulate(outer, {circle(5, 0.5, 0.2, 8)}), tdk::RuntimeError);
}

TEST(RingsAreSimple, FindsCrossingsTouchesAndFoldsButNotNeighbours) {
  const Ring square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_TRUE(tdk::rings_are_simple({square}));
  EXPECT_TRUE(tdk::rings_are_simple({square, circle(1, 1, 0.5, 12)}));
  EXPECT_FALSE(tdk::rings_are_simple({{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}));      // bow tie
  EXPECT_FALSE(tdk::rings_are_simple({square, circle(2, 1, 0.5, 12)}));         // a hole across the edge
  EXPECT_FALSE(tdk::rings_are_simple({square, {{1, 1}, {2, 1.5}, {1, 1.5}}}));  // a hole touching it
  EXPECT_FALSE(tdk::rings_are_simple({{{0, 0}, {2, 0}, {1, 0}, {1, 1}}}));      // folds back on itself
  EXPECT_FALSE(tdk::rings_are_simple({{{0, 0}, {1, 0}}}));                      // no polygon
}

// The trip order: the heuristic within 5 % of the exact optimum (Held–Karp) on small instances,
// Held–Karp against every permutation, the assignment bound below the optimum, and the assignment
// solver against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>

#include "tdk/thin/route.hpp"

using namespace tdk::thin;

namespace {

// A job-like instance: trips pick in one rectangle and place in another, the cost of going from a
// trip's place to the next trip's pick is a gantry-like max(|dx|, |dy|) time plus a fixed lift.
CostMatrix random_instance(int trips, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(0.0, 0.54), uy(0.0, 0.28);
  std::vector<std::array<double, 2>> pick(static_cast<std::size_t>(trips + 1)), place(pick.size());
  pick[0] = place[0] = {0.0, 0.0};  // home
  for (int k = 1; k <= trips; ++k) {
    pick[static_cast<std::size_t>(k)] = {ux(rng), uy(rng)};
    place[static_cast<std::size_t>(k)] = {ux(rng), 0.33 + uy(rng)};
  }
  CostMatrix c(trips + 1);
  for (int a = 0; a <= trips; ++a)
    for (int b = 0; b <= trips; ++b) {
      if (a == b) continue;
      const auto& p = place[static_cast<std::size_t>(a)];
      const auto& q = pick[static_cast<std::size_t>(b)];
      c(a, b) = 0.2 + std::max(std::abs(p[0] - q[0]), std::abs(p[1] - q[1])) / 0.25;
    }
  return c;
}

double brute_force(const CostMatrix& c) {
  std::vector<int> order(static_cast<std::size_t>(c.size() - 1));
  std::iota(order.begin(), order.end(), 1);
  double best = 1e300;
  do best = std::min(best, tour_cost(c, order));
  while (std::next_permutation(order.begin(), order.end()));
  return best;
}

}  // namespace

TEST(Route, HeldKarpFindsTheBruteForceOptimum) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const CostMatrix c = random_instance(3 + trial % 5, rng);  // 3–7 trips
    const RouteResult e = exact_route(c);
    EXPECT_NEAR(e.cost, brute_force(c), 1e-12);
    EXPECT_NEAR(tour_cost(c, e.order), e.cost, 1e-12);
    EXPECT_LE(e.lower_bound, e.cost + 1e-12);
  }
}

TEST(Route, HeuristicIsWithinFivePercentOfTheOptimum) {
  std::mt19937_64 rng(2026);
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const CostMatrix c = random_instance(6 + trial % 6, rng);  // 6–11 trips
    const RouteResult h = solve_route(c);
    const RouteResult e = exact_route(c);
    ASSERT_TRUE(h.converged);
    EXPECT_LE(h.cost, 1.05 * e.cost) << "trial " << trial;
    EXPECT_LE(h.lower_bound, e.cost + 1e-12);  // the bound is a bound
    EXPECT_LE(h.cost, h.nn_cost + 1e-12);      // local search never worsens the start
    // A valid tour: every trip once.
    std::vector<int> o = h.order;
    std::sort(o.begin(), o.end());
    for (std::size_t i = 0; i < o.size(); ++i) EXPECT_EQ(o[i], static_cast<int>(i + 1));
    worst = std::max(worst, h.cost / e.cost - 1.0);
  }
  RecordProperty("worst_gap_to_optimum", std::to_string(worst));
}

TEST(Route, AssignmentIsOptimalAgainstEveryPermutation) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (int n = 1; n <= 6; ++n) {
    std::vector<double> m(static_cast<std::size_t>(n * n));
    for (double& x : m) x = u(rng);
    const auto col = min_cost_assignment(m, n);
    double got = 0.0;
    for (int i = 0; i < n; ++i) got += m[static_cast<std::size_t>(i * n + col[static_cast<std::size_t>(i)])];
    std::vector<int> p(static_cast<std::size_t>(n));
    std::iota(p.begin(), p.end(), 0);
    double best = 1e300;
    do {
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += m[static_cast<std::size_t>(i * n + p[static_cast<std::size_t>(i)])];
      best = std::min(best, s);
    } while (std::next_permutation(p.begin(), p.end()));
    EXPECT_NEAR(got, best, 1e-12) << n;
  }
}

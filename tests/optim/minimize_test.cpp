// The generic minimisers on standard test functions with known minima.
#include <algorithm>
#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include "tdk/optim/minimize.hpp"
#include "tdk/optim/random.hpp"

using namespace tdk::optim;

namespace {
double rastrigin(const std::vector<double>& x) {
  double s = 10.0 * static_cast<double>(x.size());
  for (double v : x) s += v * v - 10.0 * std::cos(2 * M_PI * v);
  return s;
}
}  // namespace

TEST(DifferentialEvolution, FindsTheGlobalMinimumOfRastrigin) {
  Box b{{-5.12, -5.12, -5.12}, {5.12, 5.12, 5.12}};
  DeOptions o;
  o.generations = 400;
  o.seed = 7;
  const Result r = differential_evolution(rastrigin, b, o);
  // Global minimum 0 at the origin; the nearest local minima (at integers) have f ≈ 1, so f < 1e-3
  // and |x| < 0.01 mean the global basin was found.
  EXPECT_LT(r.f, 1e-3);
  for (double v : r.x) EXPECT_LT(std::abs(v), 0.01);
}

TEST(DifferentialEvolution, IsIdenticalAtAnyThreadCount) {
  Box b{{-5.12, -5.12}, {5.12, 5.12}};
  DeOptions o;
  o.generations = 50;
  const Result r1 = differential_evolution(rastrigin, b, o);
  o.threads = 2;
  const Result r2 = differential_evolution(rastrigin, b, o);
  EXPECT_EQ(r1.x, r2.x);  // bit for bit
  EXPECT_EQ(r1.f, r2.f);
}

// CEC 2006 problem g08 (Liang et al. 2006, the benchmark's definition): a multimodal objective on a
// feasible region bounded by two parabolas. Known optimum f* = −0.0958250414180359 at
// (1.22797135260752599, 4.24537336612274885).
TEST(EpsilonConstrainedDe, FindsTheKnownOptimumOfG08) {
  Box b{{0.0, 0.0}, {10.0, 10.0}};
  auto g08 = [](const std::vector<double>& x) {
    const double pi = 3.14159265358979323846;
    const double f =
        -std::pow(std::sin(2 * pi * x[0]), 3) * std::sin(2 * pi * x[1]) / (std::pow(x[0], 3) * (x[0] + x[1]));
    const double g1 = x[0] * x[0] - x[1] + 1.0;
    const double g2 = 1.0 - x[0] + (x[1] - 4.0) * (x[1] - 4.0);
    return std::pair<double, double>{x[0] > 0.0 ? f : 0.0, std::max(0.0, g1) + std::max(0.0, g2)};
  };
  DeOptions o;
  o.population = 40;
  o.generations = 400;
  o.seed = 3;
  o.strategy = DeStrategy::kRand1;
  const ConstrainedResult r = differential_evolution_eps(g08, b, o);
  EXPECT_EQ(r.violation, 0.0);
  EXPECT_NEAR(r.f, -0.0958250414180359, 1e-9);
  EXPECT_NEAR(r.x[0], 1.22797135260752599, 1e-5);
  EXPECT_NEAR(r.x[1], 4.24537336612274885, 1e-5);
}

// Two feasible pockets, |x − 4| ≤ 0.05 (f ≈ 15.6) and |x + 3| ≤ 0.05 (f ≈ 8.7), in a box where the
// objective alone pulls to 0 between them: the method must end feasible, in the better pocket, at
// its edge nearest 0 (x = −2.95), and give the same bits at one and two threads.
TEST(EpsilonConstrainedDe, CrossesToTheBetterPocketAndIsDeterministic) {
  Box b{{-10.0}, {10.0}};
  auto f = [](const std::vector<double>& x) {
    const double v = std::min(std::max(0.0, std::abs(x[0] - 4.0) - 0.05), std::max(0.0, std::abs(x[0] + 3.0) - 0.05));
    return std::pair<double, double>{x[0] * x[0], v};
  };
  DeOptions o;
  o.population = 20;
  o.generations = 300;
  const ConstrainedResult r1 = differential_evolution_eps(f, b, o);
  EXPECT_EQ(r1.violation, 0.0);
  EXPECT_NEAR(r1.x[0], -2.95, 1e-6);
  o.threads = 2;
  const ConstrainedResult r2 = differential_evolution_eps(f, b, o);
  EXPECT_EQ(r1.x, r2.x);
  EXPECT_EQ(r1.f, r2.f);
}

TEST(DifferentialEvolution, ATinyPopulationIsRaisedToFourAndTerminates) {
  // The mutation needs three individuals besides the target: a population of 1 or 2 used to spin
  // forever looking for them.
  Box b{{-1.0}, {1.0}};
  DeOptions o;
  o.population = 2;
  o.generations = 20;
  const Result r = differential_evolution([](const std::vector<double>& x) { return x[0] * x[0]; }, b, o);
  EXPECT_EQ(r.evaluations % 4, 0);
  EXPECT_LT(r.f, 0.5);
  o.strategy = DeStrategy::kRand1;
  o.population = 1;
  EXPECT_LT(differential_evolution([](const std::vector<double>& x) { return x[0] * x[0]; }, b, o).f, 0.5);
}

TEST(NelderMead, MinimisesRosenbrock) {
  auto rosen = [](const std::vector<double>& x) {
    return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
  };
  NelderMeadOptions o;
  o.max_evaluations = 5000;
  const Result r = nelder_mead(rosen, {-1.2, 1.0}, Box{{-5, -5}, {5, 5}}, o);
  EXPECT_NEAR(r.x[0], 1.0, 1e-5);
  EXPECT_NEAR(r.x[1], 1.0, 1e-5);
}

TEST(LevenbergMarquardt, FitsAnExponentialExactly) {
  // Residuals of y = 2 exp(−0.5 t) at 6 points: zero at (2, 0.5).
  Residuals res = [](const std::vector<double>& x, std::vector<double>& r) {
    for (int k = 0; k < 6; ++k) r[static_cast<std::size_t>(k)] = x[0] * std::exp(-x[1] * k) - 2.0 * std::exp(-0.5 * k);
  };
  const Result r = levenberg_marquardt(res, {1.0, 1.0}, 6);
  EXPECT_NEAR(r.x[0], 2.0, 1e-9);
  EXPECT_NEAR(r.x[1], 0.5, 1e-9);
}

TEST(CounterGenerator, IsUniformInTheMean) {
  double s = 0;
  for (int k = 0; k < 100000; ++k) s += counter_uniform(3, 1, static_cast<std::uint64_t>(k));
  EXPECT_NEAR(s / 100000, 0.5, 0.005);  // 5σ of the mean of 1e5 uniforms is 0.0046
}

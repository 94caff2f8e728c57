#pragma once
// Generic minimisers over a box: differential evolution (global, seeded, deterministic at any
// thread count), Nelder–Mead (local, derivative-free, for non-smooth objectives) and
// Levenberg–Marquardt (local least squares with a finite-difference Jacobian). Each returns a
// Result with a Summary. Objectives must be pure functions of x (they may be called concurrently).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "tdk/core/run.hpp"

namespace tdk::optim {

using Objective = std::function<double(const std::vector<double>& x)>;
/// Fills r (size m, preallocated by the caller) from x.
using Residuals = std::function<void(const std::vector<double>& x, std::vector<double>& r)>;

struct Box {
  std::vector<double> lo, hi;  ///< bounds per variable, lo[i] < hi[i]
  std::size_t size() const { return lo.size(); }
  /// Problems with the box, empty when valid ("hi[2] = 1 is not above lo[2] = 3").
  std::string validate() const;
  void clamp(std::vector<double>& x) const;
};

struct Result {
  std::vector<double> x;
  double f = 0.0;
  long evaluations = 0;
  Summary summary;
};

enum class DeStrategy {
  kCurrentToBest1,  ///< v = x_k + F(x_best − x_k) + F(x_r1 − x_r2): fast, greedy
  kRand1,           ///< v = x_r3 + F(x_r1 − x_r2): slower, keeps the population spread (needs 4+)
};

struct DeOptions {
  DeStrategy strategy = DeStrategy::kCurrentToBest1;
  int population = 0;                         ///< individuals; 0: 10 × dimension (at least 20); never fewer than 4
  int generations = 300;                      ///< maximum generations
  double f_weight = 0.7;                      ///< differential weight F, typical 0.5–0.9
  double crossover = 0.9;                     ///< crossover rate CR in [0, 1]
  double tol = 1e-10;                         ///< stop when max − min of the population's f ≤ tol·(1 + |f_best|)
  std::uint64_t seed = 1;                     ///< seed of the counter-based generator
  int threads = 1;                            ///< evaluations per generation in parallel (results unchanged)
  std::vector<std::vector<double>> initial;   ///< optional individuals placed first in the population
  const std::atomic<bool>* cancel = nullptr;  ///< polled every generation: set, the run ends with kCancelled
  // ε-constrained DE only (differential_evolution_eps): the ε level starts at the violation of the
  // θ-th best of the first population and shrinks as (1 − t/Tc)^cp to 0 at Tc = eps_generations × generations.
  double eps_theta = 0.2;        ///< θ as a fraction of the population
  double eps_cp = 5.0;           ///< cp, the exponent of the ε schedule
  double eps_generations = 0.5;  ///< Tc as a fraction of `generations`
};

/// DE/current-to-best/1/bin (Storn & Price 1997; Zhang & Sanderson 2009 for the mutation) over a box.
Result differential_evolution(const Objective& f, const Box& box, const DeOptions& o = {});

/// An objective with its constraint violation (≥ 0; 0 where every constraint holds).
using ConstrainedObjective = std::function<std::pair<double, double>(const std::vector<double>& x)>;
struct ConstrainedResult : Result {
  double violation = 0.0;  ///< of the returned point
};

/// The same DE with the ε-constrained method (Takahama & Sakai 2006, "Constrained optimization by the
/// ε constrained differential evolution with gradient-based mutation and feasible elites", IEEE CEC):
/// trials are compared by objective while both violations are within ε (or equal), otherwise by
/// violation; ε shrinks to 0 over the first part of the run. Finds feasible optima where a fixed
/// penalty traps the population in the first feasible pocket it reaches. Deterministic like the DE.
ConstrainedResult differential_evolution_eps(const ConstrainedObjective& f, const Box& box, const DeOptions& o = {});

struct NelderMeadOptions {
  int max_evaluations = 2000;
  double initial_step = 0.05;                 ///< simplex edge as a fraction of the box width per variable
  double tol_f = 1e-12;                       ///< stop when the simplex's f spread ≤ tol_f·(1 + |f|)
  double tol_x = 1e-10;                       ///< … or its size ≤ tol_x·(box width)
  const std::atomic<bool>* cancel = nullptr;  ///< polled every iteration: set, the run ends with kCancelled
};

/// Nelder–Mead simplex (Nelder & Mead 1965, standard coefficients), points clamped to the box.
Result nelder_mead(const Objective& f, std::vector<double> x0, const Box& box, const NelderMeadOptions& o = {});

struct LmOptions {
  int max_iterations = 100;
  double tol_step = 1e-12;  ///< stop when the relative step falls below this
  double tol_grad = 1e-14;  ///< … or the scaled gradient does
  double fd_step = 1e-7;    ///< relative central-difference step of the Jacobian
};

/// Levenberg–Marquardt (Moré 1978 damping) on Σ r_i², m residuals, unconstrained.
Result levenberg_marquardt(const Residuals& r, std::vector<double> x0, std::size_t m, const LmOptions& o = {});

}  // namespace tdk::optim

#pragma once
// Ordering the trips of a job: an asymmetric travelling-salesman tour from a depot (node 0, the
// machine's home) through every trip and back. Heuristic: nearest neighbour, then 2-opt and Or-opt
// local search until no move improves (Lin 1965; Or 1976; Johnson & McGeoch 1997, "The TSP: a case
// study in local optimization"). Lower bound: the assignment relaxation (every node left once and
// entered once, subtours allowed), solved exactly by the Hungarian method (Kuhn 1955, with the
// potentials of Jonker & Volgenant 1987). Exact optimum for small instances: Held–Karp dynamic
// programming (Held & Karp 1962).
#include <cstddef>
#include <vector>

namespace tdk::thin {

/// A square matrix of travel costs c(i, j) ≥ 0 from node i to node j (s); node 0 is the depot.
class CostMatrix {
 public:
  explicit CostMatrix(int n) : n_(n), c_(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0) {}
  int size() const { return n_; }
  double operator()(int i, int j) const { return c_[idx(i, j)]; }
  double& operator()(int i, int j) { return c_[idx(i, j)]; }

 private:
  std::size_t idx(int i, int j) const {
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(j);
  }
  int n_;
  std::vector<double> c_;
};

/// Cost of the tour 0 → order[0] → … → order.back() → 0. `order` holds the nodes 1 … n−1 once each.
double tour_cost(const CostMatrix& c, const std::vector<int>& order);

/// Nearest neighbour from the depot (ties: the lower node).
std::vector<int> nearest_neighbour(const CostMatrix& c);
/// One pass of 2-opt (segment reversal, costs recomputed for the reversed direction); true if it
/// improved the tour. First improvement, scanning in a fixed order (deterministic).
bool two_opt_pass(const CostMatrix& c, std::vector<int>& order);
/// One pass of Or-opt: move a run of 1–3 nodes elsewhere, forwards or reversed; true if improved.
bool or_opt_pass(const CostMatrix& c, std::vector<int>& order);

struct RouteResult {
  std::vector<int> order;    ///< visiting order of nodes 1 … n−1
  double cost = 0.0;         ///< of the tour, s
  double nn_cost = 0.0;      ///< of the nearest-neighbour start, s
  double lower_bound = 0.0;  ///< assignment bound, s (≤ the optimum)
  int passes = 0;            ///< local-search passes run
  bool converged = true;     ///< stopped because no move improved (not at max_passes)
  /// (cost − lower_bound)/lower_bound, or 0 when the bound is 0.
  double gap() const { return lower_bound > 0.0 ? (cost - lower_bound) / lower_bound : 0.0; }
};

/// Nearest neighbour, then alternating 2-opt and Or-opt passes until neither improves.
RouteResult solve_route(const CostMatrix& c, int max_passes = 200);
/// The local search alone, from a given order (`nn_cost` is then the cost of that order).
RouteResult improve_route(const CostMatrix& c, std::vector<int> order, int max_passes = 200);

/// Minimum-cost assignment of rows to columns of an n × n matrix (row-major), exact. Returns the
/// column of each row. Entries may be +infinity (forbidden) as long as a finite assignment exists.
std::vector<int> min_cost_assignment(const std::vector<double>& cost, int n);

/// The assignment lower bound of the tour (diagonal forbidden). Exact for n ≤ 2.
double assignment_lower_bound(const CostMatrix& c);

/// The optimal tour by Held–Karp, O(n² 2ⁿ). Precondition: size() ≤ 16.
RouteResult exact_route(const CostMatrix& c);

}  // namespace tdk::thin

#include "tdk/doe/run_sheet.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <utility>

namespace tdk::doe {

std::uint64_t bounded(std::uint64_t n, std::uint64_t (*next)(void*), void* state) {
  // Reject draws below 2^64 mod n so that every residue is equally likely.
  const std::uint64_t threshold = (0 - n) % n;
  for (;;) {
    const std::uint64_t x = next(state);
    if (x >= threshold) return x % n;
  }
}

std::vector<int> run_order(int n, std::uint64_t seed, bool randomize) {
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  if (!randomize) return order;
  std::mt19937_64 g(seed);
  auto next = [](void* s) -> std::uint64_t { return (*static_cast<std::mt19937_64*>(s))(); };
  // Fisher–Yates (Durstenfeld): swap each position from the end with a uniform earlier one.
  for (int i = n - 1; i > 0; --i) {
    const auto j = static_cast<std::size_t>(bounded(static_cast<std::uint64_t>(i) + 1, next, &g));
    std::swap(order[static_cast<std::size_t>(i)], order[j]);
  }
  return order;
}

double actual_value(const Design& d, const FactorSpec& f, int r, int c) {
  const double x = d.coded(r, c);
  if (d.kind == DesignKind::kOrthogonalArray) {
    const int s = d.levels[static_cast<std::size_t>(c)];
    const int lv = static_cast<int>(std::lround(x));
    if (!f.levels.empty()) return f.levels[static_cast<std::size_t>(lv - 1)];
    return s > 1 ? f.low + (f.high - f.low) * (lv - 1) / (s - 1) : f.low;
  }
  return 0.5 * (f.low + f.high) + 0.5 * (f.high - f.low) * x;
}

Table run_sheet(const Design& d, const std::vector<FactorSpec>& factors, const std::vector<std::string>& responses,
                std::uint64_t seed, bool randomize) {
  std::vector<std::string> cols = {"run", "std_order"};
  for (const auto& f : factors) cols.push_back(f.name + "_coded");
  for (const auto& f : factors) cols.push_back(f.actual_column());
  for (const auto& r : responses) cols.push_back(r);
  Table t(cols);
  const auto order = run_order(d.rows(), seed, randomize);
  for (int i = 0; i < d.rows(); ++i) {
    const int r = order[static_cast<std::size_t>(i)];
    std::vector<Cell> row = {static_cast<long long>(i + 1), static_cast<long long>(r + 1)};
    for (std::size_t c = 0; c < factors.size(); ++c) {
      const double x = d.coded(r, static_cast<Eigen::Index>(c));
      if (d.kind == DesignKind::kOrthogonalArray)
        row.emplace_back(static_cast<long long>(std::lround(x)));
      else
        row.emplace_back(x);
    }
    for (std::size_t c = 0; c < factors.size(); ++c)
      row.emplace_back(actual_value(d, factors[c], r, static_cast<int>(c)));
    for (std::size_t q = 0; q < responses.size(); ++q) row.emplace_back(std::numeric_limits<double>::quiet_NaN());
    t.add_row(std::move(row));
  }
  return t;
}

}  // namespace tdk::doe

// doe engine timings: the full response-surface analysis of seed 003's Box–Behnken design, the
// desirability optimisation, a large orthogonal array and a 7-factor Box–Behnken run sheet.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "tdk/doe/design.hpp"
#include "tdk/doe/desirability.hpp"
#include "tdk/doe/run_sheet.hpp"
#include "tdk/io/csv.hpp"

namespace {

using namespace tdk::doe;

struct Seed003 {
  Eigen::MatrixXd x;
  Eigen::VectorXd y1, y2;
  Seed003() {
    const auto c = tdk::io::read_csv(std::filesystem::path(TDK_SOURCE_DIR) / "examples/data/seed003_bbd.csv");
    x.resize(17, 3);
    y1.resize(17);
    y2.resize(17);
    const auto a = c.numbers("X1"), b = c.numbers("X2"), d = c.numbers("X3"), p = c.numbers("Y1_percent"),
               q = c.numbers("Y2_percent");
    for (int i = 0; i < 17; ++i) {
      x(i, 0) = a[static_cast<std::size_t>(i)];
      x(i, 1) = b[static_cast<std::size_t>(i)];
      x(i, 2) = d[static_cast<std::size_t>(i)];
      y1(i) = p[static_cast<std::size_t>(i)];
      y2(i) = q[static_cast<std::size_t>(i)];
    }
  }
};

const RegressionSpec kSpec{{"X1", "X2", "X3"}, ModelOrder::kQuadratic, SsType::kPartial, 0.05, {15, 50, 110},
                           {10, 5, 30}};

void BM_QuadraticAnalysis(benchmark::State& st) {
  const Seed003 s;
  for (auto _ : st) benchmark::DoNotOptimize(analyze_regression(s.x, s.y1, kSpec, "Y1"));
}
BENCHMARK(BM_QuadraticAnalysis);

void BM_SequentialAnalysis(benchmark::State& st) {
  const Seed003 s;
  RegressionSpec q = kSpec;
  q.ss = SsType::kSequential;
  for (auto _ : st) benchmark::DoNotOptimize(analyze_regression(s.x, s.y1, q, "Y1"));
}
BENCHMARK(BM_SequentialAnalysis);

void BM_DesirabilityOptimum(benchmark::State& st) {
  const Seed003 s;
  const auto r1 = analyze_regression(s.x, s.y1, kSpec, "Y1"), r2 = analyze_regression(s.x, s.y2, kSpec, "Y2");
  const std::vector<ResponseGoal> g = {{"Y1", Goal::kMaximize, s.y1.minCoeff(), 100.0, 0, 1, 1, 3},
                                       {"Y2", Goal::kMaximize, s.y2.minCoeff(), s.y2.maxCoeff(), 0, 1, 1, 3}};
  for (auto _ : st) benchmark::DoNotOptimize(optimize_desirability({&r1, &r2}, g));
}
BENCHMARK(BM_DesirabilityOptimum);

void BM_L27(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(orthogonal_array("L27"));
}
BENCHMARK(BM_L27);

void BM_BoxBehnken7RunSheet(benchmark::State& st) {
  const Design d = box_behnken(7, 6);
  std::vector<FactorSpec> f;
  for (int i = 0; i < 7; ++i) f.push_back({std::string(1, static_cast<char>('A' + i)), "mm", 0, 10, {}});
  for (auto _ : st) benchmark::DoNotOptimize(run_sheet(d, f, {"y"}, 1));
}
BENCHMARK(BM_BoxBehnken7RunSheet);

}  // namespace

BENCHMARK_MAIN();

// Motion laws and programmes: evaluation cost of the hot calls (a cam profile sampled for CSV, a
// schedule evaluated by a planting or feeding simulation at every step).
#include <benchmark/benchmark.h>

#include <numbers>

#include "tdk/cam/cylindrical_cam.hpp"
#include "tdk/cam/schedule.hpp"
#include "tdk/kinematics/motion_law.hpp"
#include "tdk/kinematics/motion_program.hpp"

namespace {

using namespace tdk::kinematics;

void BM_Evaluate(benchmark::State& st) {
  const MotionLaw law = all_motion_laws()[static_cast<std::size_t>(st.range(0))];
  double u = 0.0, acc = 0.0;
  for (auto _ : st) {
    u += 0.0001;
    if (u > 1.0) u = 0.0;
    acc += evaluate(law, u).a;
  }
  benchmark::DoNotOptimize(acc);
  st.SetLabel(to_string(law));
}
BENCHMARK(BM_Evaluate)->DenseRange(0, 7);

void BM_ProgramAt(benchmark::State& st) {
  MotionProgram p;
  for (int k = 0; k < st.range(0); ++k)
    p.rise(0.01, 0.3, MotionLaw::kCycloidal).dwell(0.1).fall(0.01, 0.3, MotionLaw::kPoly345);
  double x = 0.0, acc = 0.0;
  const double L = p.length();
  for (auto _ : st) {
    x += 0.00037;
    if (x > L) x = 0.0;
    acc += p.at(x).v;
  }
  benchmark::DoNotOptimize(acc);
}
BENCHMARK(BM_ProgramAt)->Arg(1)->Arg(10)->Arg(100);

void BM_GrooveCurves721(benchmark::State& st) {
  const tdk::cam::CamGeometry g;
  for (auto _ : st) benchmark::DoNotOptimize(tdk::cam::groove_curves(g, 721));
}
BENCHMARK(BM_GrooveCurves721);

void BM_PlanSchedule(benchmark::State& st) {
  const tdk::cam::CamGeometry g;
  tdk::cam::ScheduleSpec s;
  for (auto _ : st) benchmark::DoNotOptimize(tdk::cam::plan_schedule(g, s));
}
BENCHMARK(BM_PlanSchedule);

}  // namespace

BENCHMARK_MAIN();

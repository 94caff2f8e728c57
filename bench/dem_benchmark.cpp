// Google Benchmark of the DEM engine on the peer case (examples/dem_peer_bed.toml, 20,000 settled
// spheres, the peer's definitions): the force pass alone (pair kernel + walls + overflow reduction), a whole velocity
// Verlet step, and a neighbour-list rebuild. items_per_second = particle-steps per second.
//   cmake --preset bench && cmake --build --preset bench -j2 && ./build/bench/bench/dem_benchmark
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "tdk/dem/bench_case.hpp"
#include "tdk/dem/engine.hpp"

namespace {

using namespace tdk::dem;

const BenchCase& peer() {
  // The study: $TDK_STUDY, else examples/dem_peer_bed.toml of the source tree (the peer bed).
  const char* study = std::getenv("TDK_STUDY");
  static const BenchCase c = load_bench_case(study ? study : TDK_SOURCE_DIR "/examples/dem_peer_bed.toml");
  return c;
}

void BM_ForcePass(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  State s = make_state(peer().model, peer().particles, threads);
  for (auto _ : st) {
    compute_forces(peer().model, s, threads);
    benchmark::DoNotOptimize(s.f.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(s.size()));
  st.counters["contacts_per_particle"] =
      2.0 * static_cast<double>(measure(peer().model, s).particle_contacts) / static_cast<double>(s.size());
}
BENCHMARK(BM_ForcePass)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Step(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  State s = make_state(peer().model, peer().particles, threads);
  for (auto _ : st) advance(peer().model, s, 1, threads);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(s.size()));
}
BENCHMARK(BM_Step)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Rebuild(benchmark::State& st) {
  State s = make_state(peer().model, peer().particles, 1);
  for (auto _ : st) rebuild(peer().model, s);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(s.size()));
}
BENCHMARK(BM_Rebuild)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

// Speed of tooth generation and checks on the four gears of the planting-mechanism paper's train
// (the requirements design in tests/gears/testdata) and of its STEP export.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "tdk/io/step.hpp"
#include "tdk/planetary/study.hpp"
#include "tdk/planetary/teeth.hpp"

namespace {

using namespace tdk;

struct Train {
  planetary::TrainDesign design;
  planetary::TrainGears gears;
  planetary::TeethSpec teeth;
};

const Train& train() {
  static const Train t = [] {
    io::Study st = io::Study::load(std::filesystem::path(TDK_SOURCE_DIR) /
                                   "tests/gears/testdata/seed002_requirements_design.toml");
    const auto spec = planetary::parse_study(st);
    Train r;
    r.design = planetary::evaluate_design(spec.poses, spec.given->design, spec.given->fourier, spec.build).design;
    r.gears = planetary::build_gears(r.design);
    r.teeth = spec.teeth;  // the study's [teeth]: bores, keyways and plates as `tdk gear cad` makes them
    return r;
  }();
  return t;
}

// All four gears: generation, closure, phasing and every tooth check (both collision sweeps included).
void BM_Seed002TeethAndChecks(benchmark::State& s) {
  const Train& t = train();
  for (auto _ : s) benchmark::DoNotOptimize(planetary::train_teeth(t.gears, t.teeth));
}
BENCHMARK(BM_Seed002TeethAndChecks)->Unit(benchmark::kMillisecond);

// The parts `tdk gear cad` writes (the gears that are solids, carrier, arm) and a folder for them.
struct Assembly {
  std::vector<io::Prism> parts;
  std::filesystem::path dir;
};
const Assembly& assembly() {
  static const Assembly a = [] {
    const Train& t = train();
    const auto tt = planetary::train_teeth(t.gears, t.teeth);
    std::vector<std::string> notes;  // gear 3 crosses itself and is left out, as `tdk gear cad` does
    Assembly r{planetary::solid_parts(tt, t.design, t.teeth, notes),
               std::filesystem::temp_directory_path() / "tdk_bench_gears"};
    std::filesystem::create_directories(r.dir);
    return r;
  }();
  return a;
}

// The STEP export of the assembly.
void BM_Seed002StepExport(benchmark::State& s) {
  const Assembly& a = assembly();
  for (auto _ : s) io::write_step(a.dir / "train.step", a.parts);
}
BENCHMARK(BM_Seed002StepExport)->Unit(benchmark::kMillisecond);

// The STL of the same assembly (the outlines' polygons extruded, caps by ear clipping).
void BM_Seed002StlExport(benchmark::State& s) {
  const Assembly& a = assembly();
  for (auto _ : s) io::write_stl(a.dir / "train.stl", a.parts);
}
BENCHMARK(BM_Seed002StlExport)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

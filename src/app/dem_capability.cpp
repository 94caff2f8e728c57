// `tdk dem`: run a DEM study and the peer benchmark. Parse (src/dem/spec.cpp) -> dem::run (the
// library's time loop, src/dem/run.cpp) with the observer of tdk/dem/files.hpp writing VTP/PVD frames,
// the time series and checkpoints -> summary.json, figures, report section.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "tdk/core/error.hpp"
#include "tdk/dem/bench_case.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/files.hpp"
#include "tdk/dem/measures.hpp"
#include "tdk/dem/present.hpp"
#include "tdk/dem/run.hpp"
#include "tdk/dem/spec.hpp"
#include "tdk/io/output.hpp"

namespace tdk::app {
namespace {

using dem::State;
using dem::Vec3;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// --NAME N: a whole number from 1 to `most` (`what` names it in the message), `fallback` when not given.
long count_option(const Invocation& inv, const std::string& name, long fallback, long most, const std::string& hint,
                  const std::string& what) {
  const auto o = inv.option(name);
  if (!o) return fallback;
  long v = 0;
  try {
    v = std::stol(*o);
  } catch (const std::exception&) {
    v = 0;
  }
  if (v < 1 || v > most) throw InputError(Problem{"", 0, 0, name, fmt::format("'{}' is not a {}", *o, what), hint});
  return v;
}

// The study `tdk dem bench` times when none is given: examples/dem_peer_bed.toml, the peer bed (the
// CLI resolves it; the engine is handed the file).
std::filesystem::path default_bench_study() { return examples_dir() / "dem_peer_bed.toml"; }

// parse -> state (fresh or from --restart) -> dem::run with the file-writing observer -> summary.
VerbResult run_dem(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  dem::DemSpec spec = dem::parse_dem_spec(st.root(), st.base_dir(), inv.run.seed);
  std::vector<std::string> warnings = dem::validate_dem_spec(spec, st.root());
  const dem::BulkMeasureSpec bulk_spec = dem::parse_bulk_measures(st.root());
  st.finish();
  const dem::Model& model = spec.model;
  const int threads = std::max(1, inv.run.threads);
  const std::uint64_t tag = dem::checkpoint_tag(spec);

  // --- State: fresh, or continued from a checkpoint ---
  dem::State s = inv.option("restart") ? dem::load_checkpoint(*inv.option("restart"), tag, model)
                                       : dem::make_state(model, spec.particles, threads, spec.bonds);

  // --- The run, its files written by the observer as it goes ---
  io::OutputDir out(inv.out_dir);
  dem::DemFiles files(spec, out, inv.write_files, tag, s);
  if (!files.note().empty()) warnings.push_back(files.note());
  const dem::Summary sum = dem::run(model, s, dem::run_options(spec, inv.run), files);
  warnings.insert(warnings.end(), sum.warnings.begin(), sum.warnings.end());
  files.finish();

  // --- Result: summary.json, run.json (also after a cancel or a failure), figures, report ---
  report::StudyResult pr;
  pr.json = dem::run_json(spec, s, sum, threads, warnings);
  const bool bonded = files.bonded();
  if (bonded) dem::add_bond_json(pr.json, model, s, files.series());
  if (!sum.ok() && sum.status != dem::RunStatus::kCancelled) {
    // A failed state is not measured further (its numbers are not finite); what there is is kept.
    VerbResult r = verb_result(std::move(pr));
    r.files = out.files();
    write_standard_files(inv, "dem run", st, r, seconds_since(t0));
    throw RuntimeError("dem run: " + sum.message);
  }
  const dem::BulkMeasures bulk = bulk_spec.any() ? dem::take_bulk_measures(bulk_spec, s) : dem::BulkMeasures{};
  if (bulk_spec.any()) pr.json["measures"] = bulk.json;
  dem::describe_run(pr, spec, s, sum, files.series(), bulk, bonded);
  VerbResult r = verb_result(std::move(pr));
  if (inv.write_files) {
    dem::write_run_files(out, inv.png, model, s, files.series(), bulk, bonded);
    r.files = out.files();
  }
  write_standard_files(inv, "dem run", st, r, seconds_since(t0));
  if (sum.status == dem::RunStatus::kCancelled) throw Cancelled();
  return r;
}

VerbResult bench_dem(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  // The case: a study file (default examples/dem_peer_bed.toml, the case bench/peer.py compares with
  // LIGGGHTS-PUBLIC), optionally with another bed of spheres (--bed) and tiled (--tile).
  const std::filesystem::path study = inv.study ? *inv.study : default_bench_study();
  io::Study st = io::Study::load(study, inv.overrides);
  st.check_only(inv.check_only);
  dem::DemSpec spec = dem::parse_dem_spec(st.root(), st.base_dir(), inv.run.seed);
  dem::validate_dem_spec(spec, st.root());
  st.finish();
  const std::optional<std::filesystem::path> bed =
      inv.option("bed") ? std::optional<std::filesystem::path>(*inv.option("bed")) : std::nullopt;
  const long steps =
      count_option(inv, "steps", 20000, std::numeric_limits<long>::max(), "--steps 20000", "positive step count");
  const long tiles = count_option(inv, "tile", 1, 64, "--tile 7", "tile count from 1 to 64");
  const int threads = std::max(1, inv.run.threads);
  dem::BenchCase bc{std::move(spec.model), bed ? dem::read_particle_csv(*bed) : std::move(spec.particles)};
  bc = dem::tile_bench_case(std::move(bc), static_cast<int>(tiles));
  dem::BenchTiming bt = dem::time_bench_case(bc, steps, threads);
  VerbResult r;
  r.json = std::move(bt.json);
  r.json["tiles"] = tiles;
  r.json["study"] = study.string();
  r.json["bed"] = bed ? bed->string() : std::string("(the study's)");
  r.text = std::move(bt.text);
  r.section = report::Section("dem_bench", "DEM peer benchmark");
  r.section.paragraph(r.text);
  write_standard_files(inv, "dem bench", st, r, seconds_since(t0));
  return r;
}

}  // namespace

Capability make_dem_capability() {
  Capability c;
  c.name = "dem";
  c.help = "Discrete element simulation of spheres (Hertz-Mindlin, rolling friction, plane walls)";
  c.report_title = "Discrete element engine";
  c.verbs.push_back(Verb{"run",
                         "Run a DEM study: VTP/PVD frames, time series, checkpoints",
                         {option_flag("restart", "Continue from a checkpoint file written by an earlier run", "FILE"),
                          key_flag("dem.duration_s", "Simulated time (s)")},
                         run_dem});
  c.verbs.push_back(Verb{
      "bench",
      "Time a DEM study's stepping loop (default examples/dem_peer_bed.toml, the peer bed) and print particle-steps/s",
      {option_flag("steps", "Time steps to time (default 20000)", "N"),
       option_flag("bed", "Another bed of spheres: CSV with x_m, y_m, z_m, radius_m (default: the study's particles)",
                   "FILE"),
       option_flag("tile", "Lay N x N copies of the bed side by side (N = 7: 980,000 spheres)", "N")},
      bench_dem});
  c.verbs.push_back(calibrate_verb());
  // --quick: the first 0.1 s of the 0.6 s settling run.
  c.demo = {DemoStudy{"run", "dem_settle.toml", "dem_settle", {{"dem.duration_s", "0.1"}}},
            DemoStudy{"run", "dem_root_pull.toml", "dem_root_pull"}};
  return c;
}

}  // namespace tdk::app

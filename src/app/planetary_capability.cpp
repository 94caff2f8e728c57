// `tdk planetary`: the noncircular-gear planetary planting mechanism (seed 002).
//   synth --method paper      the paper's 2R multi-pose synthesis (eq. (1)–(9)), its defects, the audit
//   synth [--method buildable] a buildable gear train from the key poses, simulated and checked
//   simulate                  a given design ([design] section) through its gears, metrics, tolerances
#include <chrono>

#include "capabilities.hpp"
#include "planetary_outputs.hpp"
#include "tdk/planetary/study.hpp"

namespace tdk::app {

using namespace tdk::planetary;
using namespace planetary_detail;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A run that stopped early: interrupted (exit 130) or failed (exit 1); nothing is written.
void stop_unless_done(const Summary& s) {
  if (s.status == Status::kCancelled) throw Cancelled();
  if (s.status == Status::kFailed) throw RuntimeError(s.message);
}

// Parse (the library checks every key and the whole spec), run, then print and write. `synth` runs
// the study's method and refuses a [design]; `simulate` simulates the [design] (or synthesises one).
VerbResult run_study(const Invocation& inv, bool synth) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  StudyInputs in;
  if (auto f = inv.option("poses")) in.poses_csv = *f;
  in.design_allowed = !synth;
  const StudySpec spec = parse_study(st, in);
  VerbResult r;
  if (synth && spec.method == Method::kPaper) {
    const PaperRun p = run_paper(spec, inv.run);
    stop_unless_done(p.summary);
    r = paper_result(spec, p, inv);
  } else {
    const SynthesisRun s = synthesize(spec, inv.run);
    stop_unless_done(s.summary);
    r = synthesis_result(spec, s, inv);
  }
  write_standard_files(inv, synth ? "planetary synth" : "planetary simulate", st, r, seconds_since(t0));
  return r;
}

VerbResult run_synth(const Invocation& inv) { return run_study(inv, true); }
VerbResult run_simulate(const Invocation& inv) { return run_study(inv, false); }

FlagSpec flag(std::string name, std::string help, std::string key = {}, bool study_key = true) {
  FlagSpec f;
  f.name = std::move(name);
  f.help = std::move(help);
  f.key = std::move(key);
  f.study_key = study_key;
  return f;
}

FlagSpec switch_flag(std::string name, std::string help, std::string key) {
  FlagSpec f = flag(std::move(name), std::move(help), std::move(key));
  f.is_switch = true;
  return f;
}

}  // namespace

Capability make_planetary_capability() {
  Capability c;
  c.name = "planetary";
  c.help =
      "Noncircular-gear planetary planting mechanism of the planting-mechanism paper (Chen et al. 2026): key poses -> "
      "2R synthesis, buildable gear train, "
      "simulation, Table 4 metrics";
  c.report_title = "The planting-mechanism paper (Chen et al. 2026): the noncircular-gear planetary planting mechanism";
  std::vector<FlagSpec> common = {
      flag("poses", "key poses as CSV with columns x_mm,y_mm,angle_deg (instead of the study's [poses])", "", false),
      flag("harmonics", "harmonics K of the ratio's log-Fourier series", "buildable.harmonics"),
      flag("ratio_min", "lower bound of the total ratio I", "buildable.ratio_min"),
      flag("ratio_max", "upper bound of the total ratio I", "buildable.ratio_max"),
      flag("position_cap_mm", "largest position error allowed (trade against angle)", "buildable.position_cap_mm"),
      flag("angle_cap_deg", "largest clamp-angle error allowed (trade against position)", "buildable.angle_cap_deg"),
      flag("angle_weight_mm_per_deg", "weight of angle error in the minimax objective",
           "buildable.angle_weight_mm_per_deg"),
      flag("starts", "independent DE starts of the buildable search", "buildable.starts"),
      flag("generations", "DE generations per start", "buildable.generations"),
      switch_flag(
          "enforce",
          "make every requirement of the planting-mechanism paper (§1.2.1) a constraint of the buildable search",
          "requirements.enforce"),
      flag("split",
           "ratio split of eq. (10): closing (k_s = mean(I^-1/2), default) | legacy_ks1 (the paper's k_s = 1, "
           "does not close)",
           "gears.split")};
  std::vector<FlagSpec> synth = common;
  synth.insert(synth.begin(), flag("method", "paper | buildable (default)", "synthesis.method"));
  c.verbs.push_back(Verb{"synth",
                         "Synthesise the mechanism from key poses: --method paper (eq. (1)-(9), defects, audit) or "
                         "buildable (default: a closed, smooth, checked gear train)",
                         synth, run_synth});
  c.verbs.push_back(Verb{"simulate",
                         "Simulate a design ([design] section, e.g. the design.toml synth writes) through its gears: "
                         "trajectories, Table 4 metrics, requirements, tolerance Monte Carlo, CSV/DXF/XYZ",
                         common, run_simulate});
  // --quick: one DE start of 60 generations instead of 3 of 600 (the same search, about 1/30 of it).
  const io::Overrides quick = {{"buildable.starts", "1"}, {"buildable.generations", "60"}};
  c.demo = {{"synth", "seed002_paper.toml", "seed002_paper"},
            {"synth", "seed002_buildable.toml", "seed002_buildable", quick},
            {"synth", "seed002_requirements.toml", "seed002_requirements", quick}};
  return c;
}

}  // namespace tdk::app

// `tdk planetary`: the noncircular-gear planetary planting mechanism (seed 002).
//   synth --method paper      the paper's 2R multi-pose synthesis (eq. (1)–(9)), its defects, the audit
//   synth [--method buildable] a buildable gear train from the key poses, simulated and checked
//   simulate                  a given design ([design] section) through its gears, metrics, tolerances
#include "capabilities.hpp"
#include "tdk/planetary/present.hpp"
#include "tdk/planetary/study.hpp"

namespace tdk::app {

using namespace tdk::planetary;

namespace {

// A run that stopped early: interrupted (exit 130) or failed (exit 1); nothing is written.
void stop_unless_done(const Summary& s) {
  if (s.status == Status::kCancelled) throw Cancelled();
  if (s.status == Status::kFailed) throw RuntimeError(s.message);
}

// Parse (the library checks every key and the whole spec, and finishes the study), run, then
// print and write. `synth` runs the study's method and refuses a [design]; `simulate` simulates
// the [design] (or synthesises one).
VerbResult planetary_body(VerbContext& ctx, bool synth) {
  StudyInputs in;
  if (auto f = ctx.inv.option("poses")) in.poses_csv = *f;
  in.design_allowed = !synth;
  const StudySpec spec = parse_study(ctx.study, in);
  if (synth && spec.method == Method::kPaper) {
    const PaperRun p = run_paper(spec, ctx.run());
    stop_unless_done(p.summary);
    return verb_result(present_paper(spec, p, ctx.out));
  }
  const SynthesisRun s = synthesize(spec, ctx.run());
  stop_unless_done(s.summary);
  return verb_result(present_synthesis(spec, s, ctx.out));
}

std::vector<Flag> common_flags() {
  return {
      option_flag("poses", "key poses as CSV with columns x_mm,y_mm,angle_deg (instead of the study's [poses])", "CSV"),
      key_flag("buildable.harmonics", "harmonics K of the ratio's log-Fourier series"),
      key_flag("buildable.ratio_min", "lower bound of the total ratio I"),
      key_flag("buildable.ratio_max", "upper bound of the total ratio I"),
      key_flag("buildable.position_cap_mm", "largest position error allowed (trade against angle)"),
      key_flag("buildable.angle_cap_deg", "largest clamp-angle error allowed (trade against position)"),
      key_flag("buildable.angle_weight_mm_per_deg", "weight of angle error in the minimax objective"),
      key_flag("buildable.starts", "independent DE starts of the buildable search"),
      key_flag("buildable.generations", "DE generations per start"),
      switch_flag("requirements.enforce",
                  "make every requirement of the planting-mechanism paper (§1.2.1) a constraint of the buildable "
                  "search"),
      switch_flag("buildable.rack_cuttable",
                  "constrain the search to gears a rack can cut: convex pitch curves, radius of curvature at "
                  "least m*h_a/sin^2(pressure angle)"),
      key_flag("gears.split",
               "ratio split of eq. (10): closing (k_s = mean(I^-1/2), default) | legacy_ks1 (the "
               "paper's k_s = 1, does not close)")};
}

}  // namespace

Capability make_planetary_capability() {
  Capability c;
  c.name = "planetary";
  c.help =
      "Noncircular-gear planetary planting mechanism of the planting-mechanism paper (Chen et al. 2026): key "
      "poses -> 2R synthesis, buildable gear train, simulation, Table 4 metrics";
  c.report_title = "The planting-mechanism paper (Chen et al. 2026): the noncircular-gear planetary planting mechanism";
  std::vector<Flag> synth = common_flags();
  synth.insert(synth.begin(), key_flag("synthesis.method", "paper | buildable (default)"));
  c.verbs.push_back({.name = "synth",
                     .help = "Synthesise the mechanism from key poses: --method paper (eq. (1)-(9), defects, audit) "
                             "or buildable (default: a closed, smooth, checked gear train)",
                     .flags = synth,
                     .body = [](VerbContext& x) { return planetary_body(x, true); }});
  c.verbs.push_back({.name = "simulate",
                     .help = "Simulate a design ([design] section, e.g. the design.toml synth writes) through its "
                             "gears: trajectories, Table 4 metrics, requirements, tolerance Monte Carlo, CSV/DXF/XYZ",
                     .flags = common_flags(),
                     .body = [](VerbContext& x) { return planetary_body(x, false); }});
  // --quick: one DE start of 60 generations instead of 3 of 600 (the same search, about 1/30 of it).
  const io::Overrides quick = {{"buildable.starts", "1"}, {"buildable.generations", "60"}};
  c.demo = {{"synth", "seed002_paper.toml", "seed002_paper"},
            {"synth", "seed002_buildable.toml", "seed002_buildable", quick},
            {"synth", "seed002_requirements.toml", "seed002_requirements", quick}};
  return c;
}

}  // namespace tdk::app

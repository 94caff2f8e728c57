// The runs of a planetary study: the paper's method with its defects and audit, and the buildable
// synthesis (or a given design) simulated through its gears with the typed verdict.
#include "tdk/planetary/study_run.hpp"

#include <algorithm>
#include <limits>

#include "tdk/planetary/paper_audit.hpp"
#include "tdk/planetary/teeth.hpp"

namespace tdk::planetary {

PaperRun run_paper(const StudySpec& s, const RunOptions& run) {
  PaperRun r;
  const auto& q = s.poses;
  r.synthesis = synthesize_paper(q, s.paper, run);
  r.summary = r.synthesis.summary;
  if (!r.summary.ok()) return r;  // singular everywhere, or cancelled
  const ChainSummary& c = r.synthesis.chain;
  r.angles = relative_angles(q, c.A, c.B1);
  r.spline = spline_ratio(r.angles);
  r.defects = detect_defects(q, c, r.angles, r.spline);
  r.audit.source = "the planting-mechanism paper (Chen et al. 2026)";
  if (s.paper_A && s.paper_B1) {
    r.printed = summarize_chain(q, *s.paper_A, *s.paper_B1);
    const RelativeAngles pra = relative_angles(q, r.printed->A, r.printed->B1);
    r.printed_defects = detect_defects(q, *r.printed, pra, spline_ratio(pra));
    r.audit = seed002_paper_audit(c, *r.printed);
  }
  return r;
}

const std::array<const char*, 4>& gear_names() {
  static const std::array<const char*, 4> kNames = {"sun 1", "gear 2", "gear 3", "planet 4"};
  return kNames;
}

std::array<const gears::PitchCurve*, 4> pitch_curves(const TrainGears& g) {
  return {&g.stage1.driver, &g.stage1.driven, &g.stage2.driver, &g.stage2.driven};
}

DesignRun simulate_design(const StudySpec& s, const TrainDesign& d, const std::vector<double>& fourier,
                          double search_penalty, const RunOptions& run) {
  DesignRun r;
  r.evaluation = evaluate_design(s.poses, d, fourier, s.build);
  r.design = d;
  r.design.pose_alpha = r.evaluation.design.pose_alpha;
  // A design given by its geometry and Fourier coefficients alone gets its ratio samples from them.
  if (r.design.inv_ratio.size() < 8) r.design.inv_ratio = r.evaluation.design.inv_ratio;
  // Gears (eq. (10)–(14)) and the motion through them; the paper's k_s = 1 only as the named split.
  const bool ks1 = s.gears.split == Split::kLegacyKs1;
  r.gears = build_gears(r.design, ks1 ? 1.0 : 0.0);
  r.trajectory = trajectory_from_gears(r.design, r.gears, s.build.planting.omega);
  r.fourier = fourier;
  r.metrics = compute_metrics(r.design, r.gears, r.trajectory, s.build.planting);
  const auto curves = pitch_curves(r.gears);
  for (std::size_t k = 0; k < curves.size(); ++k)
    r.cutting[k] = gears::cutting_check(*curves[k], s.gears.module, s.gears.pressure_angle);
  r.tolerance = tolerance_study(r.design, r.gears, r.trajectory, s.build.planting, s.tolerance, run);
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& p : s.poses) lowest = std::min(lowest, p.y);
  // Teeth by simulated generation (Litvin et al. 2009) on gears that close: their checks are
  // gear-train constraints of the verdict (a train whose gears cannot get valid teeth cannot be built).
  const bool cut = s.teeth.check && gears_close(r.gears);
  if (cut) r.teeth = verdict_tooth_checks(r.gears, s.teeth);
  r.verdict =
      check_design({r.metrics, r.gears, r.evaluation, s.build, lowest, search_penalty, ks1, cut ? &r.teeth : nullptr});
  return r;
}

SynthesisRun synthesize(const StudySpec& spec, const RunOptions& run) {
  StudySpec s = spec;  // seed and threads of this run
  s.build.seed = run.seed;
  s.build.threads = run.threads;
  s.tolerance.seed = run.seed;
  SynthesisRun r;
  r.seed = run.seed;
  if (s.given) {
    r.given = true;
    r.search = evaluate_design(s.poses, s.given->design, s.given->fourier, s.build);
    r.search.summary.message = "design given in the study";
  } else {
    r.search = synthesize_buildable(s.poses, s.build, run);
    // The price of the enforced requirements: the same search without them (same seed).
    if (s.price && r.search.summary.status != Status::kCancelled) {
      BuildableOptions o = s.build;
      o.requirements.enforce = 0;
      r.unconstrained = synthesize_buildable(s.poses, o, run);
    }
  }
  r.summary = r.search.summary;
  if (run.cancelled()) {
    r.summary.status = Status::kCancelled;
    r.summary.message = "interrupted";
    return r;
  }
  r.design = simulate_design(s, r.search.design, r.search.fourier, r.search.penalty, run);
  if (r.design.tolerance.cancelled) {
    r.summary.status = Status::kCancelled;
    r.summary.message = "interrupted";
  }
  return r;
}

}  // namespace tdk::planetary

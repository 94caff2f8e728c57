// `tdk feed sweep`: the simulated feeding line over a design of factor settings
// (tdk/feeding/sweep.hpp), its quadratic model term by term beside the paper's, and the figures.
#include <fmt/format.h>

#include "feed_common.hpp"
#include "tdk/feeding/figures.hpp"
#include "tdk/feeding/study.hpp"
#include "tdk/feeding/sweep.hpp"
#include "tdk/feeding/tables.hpp"

namespace tdk::app::feed {

using namespace tdk::feeding;

namespace {

using Figures = std::vector<std::pair<std::string, std::string>>;  // file name, SVG

// Surfaces over each pair of the first three factors, simulated and the paper's: every pair to
// the files (filled); the report shows the rod height–speed plane as contour lines (small HTML).
void surfaces(const SweepSpec& w, const ResponseModel& m, report::Section& sec, Figures& figures) {
  const auto k = static_cast<int>(w.keys.size());
  for (auto [a, b] : std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {0, 2}}) {
    if (b >= k) continue;
    const std::string stem = fmt::format("surface_{}_X{}X{}", m.name, a + 1, b + 1);
    const bool in_report = a == 1 && b == 2;
    figures.emplace_back(stem + "_simulated.svg", sweep_surface(w, *m.sim, m, a, b, "simulated", true).svg());
    if (in_report)
      sec.figure(sweep_surface(w, *m.sim, m, a, b, "simulated", false).svg(),
                 fmt::format("simulated {} over X{}, X{} (others at 0)", m.name, a + 1, b + 1));
    if (!m.paper) continue;
    figures.emplace_back(stem + "_paper.svg", sweep_surface(w, *m.paper, m, a, b, "paper (Table 3)", true).svg());
    if (in_report)
      sec.figure(sweep_surface(w, *m.paper, m, a, b, "paper (Table 3)", false).svg(),
                 fmt::format("the paper's measured {} fitted by the same model, over X{}, X{}", m.name, a + 1, b + 1));
  }
}

// The quadratic models: the comparison term by term (text, report, JSON, model_*.csv) and surfaces.
void models(const SweepSpec& w, const SweepResult& res, VerbResult& out, Figures& figures,
            std::vector<std::pair<std::string, Table>>& tables) {
  const std::size_t reps = res.runs.empty() ? 0 : res.runs.front().replicates.size();
  nlohmann::json js = nlohmann::json::object();
  for (const ResponseModel& m : analyze_sweep(w, res)) {
    out.text += comparison_text(m, res.runs.size(), reps);
    if (!m.sim) {
      out.section.note("no quadratic model of " + m.name + ": " + m.error);
      continue;
    }
    const Table coef = comparison_table(m);
    tables.emplace_back("model_" + m.name + ".csv", coef);
    js[m.name] = {{"simulated_equation_coded", m.sim->equation_coded},
                  {"simulated_r2", m.sim->fit.r2},
                  {"paper_equation_coded", m.paper ? m.paper->equation_coded : ""},
                  {"terms", coef.to_json()}};
    out.section.paragraph("Simulated " + m.name + ": " + m.sim->equation_coded +
                          fmt::format(" (R² = {:.3f}; {} runs × {} loads)", m.sim->fit.r2, res.runs.size(), reps));
    if (m.paper) out.section.paragraph("Paper's Table 3, same model: " + m.paper->equation_coded);
    out.section.table(coef, std::string("quadratic model of ") + m.label +
                                " in coded units, term by term: simulated against the paper's measurements (** p < "
                                "0.01, * p ≤ 0.05, as the paper's Table 4)");
    surfaces(w, m, out.section, figures);
  }
  out.json["models"] = js;
}

VerbResult sweep(VerbContext& ctx) {
  // The base study once, with every problem (sweep section included) reported at once.
  parse(ctx.inv, ctx.study.root(), true);
  const SweepSpec w = parse_sweep(ctx.study.root());
  ctx.study.finish();

  // Each run: the study again with its factors set; its own input problems name the run.
  const auto make_spec = [&](std::size_t r) {
    Invocation sub = ctx.inv;
    for (std::size_t f = 0; f < w.keys.size(); ++f)
      sub.overrides.emplace_back(w.keys[f], fmt::format("{:.17g}", w.actual(r, f)));
    io::Study rs = load_study(sub);
    const FeedSpec spec = parse(sub, rs.root(), true);
    parse_sweep(rs.root());
    rs.finish();
    return spec;
  };
  const SweepResult res = feeding::run_sweep(w, make_spec, ctx.run());
  if (res.summary.status == Status::kCancelled) throw Cancelled();

  const Table table = sweep_runs_table(w, res);
  VerbResult out;
  out.json = {{"simulated", true}, {"design", w.design}, {"runs", table.to_json()}};
  out.text = sweep_runs_text(w, res);
  out.section.heading(fmt::format("Simulated sweep ({} runs)", res.runs.size()));
  out.section.note(
      "Simulated responses: each run is the discrete-event model of the device over replicate loads; "
      "compare their trends with the paper's measurements, not their values.");
  if (!w.compare.empty()) out.section.paragraph("The paper: " + w.compare);
  out.section.table(table, "runs: factors, simulated Y1 and Y2 (mean and sd over loads), the paper's measurement");
  Figures figures;
  std::vector<std::pair<std::string, Table>> tables;
  if (w.keys.size() == 1) {
    figures.emplace_back("sweep_curve.svg", sweep_curve(w, res).svg());
    out.section.figure(figures.back().second, "simulated Y1 and Y2 against " + w.labels[0]);
  } else {
    models(w, res, out, figures, tables);
  }
  ctx.out.csv("sweep_runs.csv", table);
  for (const auto& [name, t] : tables) ctx.out.csv(name, t);
  if (w.keys.size() >= 2) {
    ctx.out.csv("sweep_doe.csv", sweep_doe_table(w, res));
    ctx.out.text("sweep_doe.toml", sweep_doe_study(w, "sweep_doe.csv"));
  }
  for (const auto& [name, svg] : figures) ctx.out.svg(name, svg);
  return out;
}

}  // namespace

Verb sweep_verb() {
  return {.name = "sweep",
          .help =
              "Simulate the line over a grid, a Box-Behnken design or listed coded runs ([sweep]); prints the "
              "quadratic model term by term beside the paper's; responses are simulated",
          .flags = common_flags(),
          .body = sweep};
}

}  // namespace tdk::app::feed

// What `tdk sweep` and `tdk dem calibrate` report: the sweep's summary, the analysis its design
// calls for (screening effects for Plackett-Burman, a `tdk doe analyze` study for the others) and
// the calibration laid out as a calibration paper.
#include "tdk/sweep/present.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "tdk/doe/regression.hpp"
#include "tdk/doe/screening.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/io/csv.hpp"
#include "tdk/plot/figure.hpp"

namespace tdk::sweep {

using nlohmann::json;

namespace {

// Columns of a collected table: run, std_order, id, state, exit_code, message, the coded factors,
// the actual factors, then the responses.
constexpr std::size_t kFirstCoded = 6;
std::size_t first_response(const Plan& plan) { return kFirstCoded + 2 * plan.factors.size(); }
double num(const Collected& c, int row, std::size_t col) {
  return std::get<double>(c.table.rows()[static_cast<std::size_t>(row)][col]);
}

}  // namespace

json summary_json(const SweepSummary& s) {
  json runs = json::array();
  for (const auto& r : s.runs)
    runs.push_back({{"index", r.index + 1},
                    {"id", r.id},
                    {"state", to_string(r.state)},
                    {"exit_code", r.exit_code},
                    {"message", r.message},
                    {"wall_s", r.wall_s},
                    {"attempts", r.attempts}});
  return {{"status", to_string(s.summary.status)},
          {"message", s.summary.message},
          {"total", s.total},
          {"done", s.done},
          {"failed", s.failed},
          {"pending", s.pending},
          {"started", s.started},
          {"runs_wall_s", s.runs_wall_s},
          {"runs", runs}};
}

std::string failures_text(const SweepSummary& s) {
  std::string t;
  for (const auto& r : s.runs)
    if (r.state == RunState::kFailed) t += fmt::format("  run {} ({}): {}\n", r.index + 1, r.id, r.message);
  return t;
}

bool screening_analysis(const Plan& plan, const Collected& c, report::StudyResult& r, io::Sink& files) {
  const auto& cols = c.table.columns();
  const std::size_t first_resp = first_response(plan);
  const doe::Design d = doe::make_design(plan.design);
  if (static_cast<int>(c.done_rows.size()) != d.rows() * plan.replicates) {
    r.section.note("some runs are missing: no screening analysis");
    return false;
  }
  std::vector<std::string> names;
  for (const auto& f : plan.factors) names.push_back(f.name);
  for (std::size_t q = 0; q < plan.responses.size(); ++q) {
    // Each replicate row carries its design row's coded values; dummies come from the design.
    Eigen::MatrixXd x(static_cast<Eigen::Index>(c.done_rows.size()), d.cols());
    Eigen::VectorXd y(x.rows());
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const int row = c.done_rows[static_cast<std::size_t>(i)];
      const int std_order = static_cast<int>(std::get<long long>(c.table.rows()[static_cast<std::size_t>(row)][1]));
      x.row(i) = d.coded.row(std_order - 1);
      y(i) = num(c, row, first_resp + q);
    }
    const doe::ScreeningAnalysis a = doe::screening_effects(x, y, names);
    Table t({"term", "effect", "coefficient", "t", "p", "rank", "dummy"});
    std::vector<std::string> cat;
    std::vector<double> tv;
    for (const auto& e : a.effects) {
      t.add_row({e.name, e.effect, e.coefficient, e.t, e.p, static_cast<long long>(e.rank),
                 std::string(e.dummy ? "yes" : "no")});
      if (!e.dummy) {
        cat.push_back(e.name);
        tv.push_back(std::abs(e.t));
      }
    }
    const std::string resp = cols[first_resp + q];
    files.csv("effects_" + resp + ".csv", t);
    // Pareto chart: |t| of each factor, largest first, against the two-sided 5 % critical t.
    std::vector<std::size_t> ord(cat.size());
    for (std::size_t i = 0; i < ord.size(); ++i) ord[i] = i;
    std::stable_sort(ord.begin(), ord.end(), [&](std::size_t i, std::size_t j) { return tv[i] > tv[j]; });
    std::vector<std::string> cs;
    std::vector<double> vs;
    for (auto i : ord) {
      cs.push_back(cat[i]);
      vs.push_back(std::isfinite(tv[i]) ? tv[i] : 0.0);
    }
    plot::Figure f;
    f.title = fmt::format("Pareto chart of effects on {} ({} error, df {:g})", resp, a.error_method, a.df);
    f.ylabel = "|t| of the effect";
    f.bar(cs, vs, "|t|");
    if (a.df > 0) f.hline(doe::t_quantile(0.975, a.df), "t(0.975) critical");
    files.svg("pareto_" + resp + ".svg", f.svg());
    r.section.table(t, "screening effects on " + resp + " (Plackett-Burman)");
    r.section.figure(f.svg(), "Pareto chart of the screening effects on " + resp);
    r.json["screening"][resp] = t.to_json();
  }
  return true;
}

std::filesystem::path write_analysis_study(const Plan& plan, const Collected& c, const std::filesystem::path& dir) {
  const std::size_t k = plan.factors.size();
  const auto& cols = c.table.columns();
  const std::size_t first_coded = kFirstCoded, first_resp = first_response(plan);
  std::vector<std::string> dcols;
  for (std::size_t i = 0; i < k; ++i) dcols.push_back(plan.factors[i].name);
  for (std::size_t q = 0; q < plan.responses.size(); ++q) dcols.push_back(cols[first_resp + q]);
  Table data(dcols);
  const bool oa = plan.design_kind.size() > 1 && plan.design_kind[0] == 'L';
  for (int row : c.done_rows) {
    std::vector<Cell> cells;
    for (std::size_t i = 0; i < k; ++i) {
      if (oa) {  // range analysis takes levels 1..s
        const double coded = num(c, row, first_coded + i);
        const doe::Design d = doe::make_design(plan.design);
        const int s = d.levels[i];
        cells.emplace_back(static_cast<long long>(std::lround((coded + 1) * (s - 1) / 2.0)) + 1);
      } else {
        cells.emplace_back(num(c, row, first_coded + i));
      }
    }
    for (std::size_t q = 0; q < plan.responses.size(); ++q) cells.emplace_back(num(c, row, first_resp + q));
    data.add_row(std::move(cells));
  }
  io::write_csv(dir / "data.csv", data);
  auto list = [](const std::vector<std::string>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json(v[i]).dump();
    return s + "]";
  };
  std::vector<std::string> fnames, units, resps;
  std::string low = "[", high = "[";
  for (std::size_t i = 0; i < k; ++i) {
    fnames.push_back(plan.factors[i].name);
    units.push_back(plan.factors[i].unit);
    low += fmt::format("{}{}", i ? ", " : "", value_text(plan.factors[i].low, false));
    high += fmt::format("{}{}", i ? ", " : "", value_text(plan.factors[i].high, false));
  }
  for (std::size_t q = 0; q < plan.responses.size(); ++q) resps.push_back(cols[first_resp + q]);
  const bool quadratic = plan.design_kind == "box_behnken" || plan.design_kind == "ccd";
  std::string study = fmt::format(
      "# Written by `tdk sweep collect`: the done runs of {} analysed by `tdk doe analyze`.\n"
      "title = {}\nmethod = \"{}\"\ndata = \"data.csv\"\nfactors = {}\nunits = {}\nresponses = {}\n",
      plan.file, json("Sweep of " + plan.noun + " " + plan.verb).dump(), oa ? "range" : "regression", list(fnames),
      list(units), list(resps));
  if (!oa)
    study += fmt::format("coded = true\nlow = {}]\nhigh = {}]\nmodel = \"{}\"\n", low, high,
                         quadratic ? "quadratic" : "linear");
  io::write_file_atomic(dir / "analyze.toml", study);
  return dir / "analyze.toml";
}

namespace {

bool selected(const CalibrationResult& res, std::size_t i) {
  return std::find(res.selected.begin(), res.selected.end(), static_cast<int>(i)) != res.selected.end();
}

// Screening: effects of every parameter on every target, and which went on.
Table calibration_screening(const CalibrationPlan& plan, const CalibrationResult& res, report::Section& sec,
                            io::Sink& out) {
  const std::size_t np = plan.parameters.size(), nt = plan.targets.size();
  Table eff({"target", "parameter", "effect", "effect_per_uncertainty", "t", "p", "selected"});
  for (std::size_t k = 0; k < nt; ++k) {
    const auto& a = res.screening[k];
    std::vector<std::string> cat;
    std::vector<double> val;
    for (std::size_t i = 0; i < np; ++i) {
      const auto& e = a.effects[i];
      const bool sel = selected(res, i);
      eff.add_row({plan.targets[k].name, e.name, e.effect, e.effect / plan.targets[k].uncertainty, e.t, e.p,
                   std::string(sel ? "yes" : "no")});
      cat.push_back(e.name);
      val.push_back(std::isfinite(e.t) ? std::abs(e.t) : 0.0);
    }
    plot::Figure f;
    f.title = fmt::format("Screening: |t| of each parameter's effect on {} (Plackett-Burman)", plan.targets[k].name);
    f.ylabel = "|t|";
    f.bar(cat, val, "|t|");
    if (a.df > 0)
      f.hline(doe::t_quantile(1 - plan.screen_alpha / 2, a.df), fmt::format("critical t, α = {:g}", plan.screen_alpha));
    out.svg("screening_" + plan.targets[k].name + ".svg", f.svg());
    sec.figure(f.svg(), "Pareto chart of the screening effects on " + plan.targets[k].name);
  }
  out.csv("screening_effects.csv", eff);
  sec.table(eff, "screening effects (a parameter goes on when p < screen_alpha for some target)");

  return eff;
}

// Descent path: the misfit at each step.
void calibration_descent(const CalibrationResult& res, report::Section& sec, io::Sink& out) {
  Table path({"step", "misfit_J"});
  std::vector<double> sx, sj;
  for (std::size_t i = 0; i < res.misfit_path.size(); ++i) {
    path.add_row({static_cast<long long>(i), res.misfit_path[i]});
    sx.push_back(static_cast<double>(i));
    sj.push_back(res.misfit_path[i]);
  }
  out.csv("descent.csv", path);
  plot::Figure fp;
  fp.title = "Steepest descent of the misfit J = Σ((y − target)/u)²";
  fp.xlabel = "step (half a parameter range each)";
  fp.ylabel = "J";
  fp.line(sx, sj, "J");
  out.svg("descent.svg", fp.svg());
  sec.figure(fp.svg(), fmt::format("Descent path: best at step {}", res.best_step));
}

}  // namespace

report::StudyResult present_calibration(const CalibrationPlan& plan, const CalibrationResult& res, double wall,
                                        io::Sink& out) {
  report::StudyResult r;
  r.section = report::Section("dem-calibrate", "Calibration: " + plan.file);
  const std::size_t np = plan.parameters.size(), nt = plan.targets.size();
  const Table eff = calibration_screening(plan, res, r.section, out);
  calibration_descent(res, r.section, out);

  // The optimum and its verification.
  Table par({"parameter", "unit", "low", "high", "selected", "calibrated"});
  for (std::size_t i = 0; i < np; ++i) {
    const bool sel = selected(res, i);
    par.add_row({plan.parameters[i].name, plan.parameters[i].unit, plan.parameters[i].low, plan.parameters[i].high,
                 std::string(sel ? "yes" : "no (held at its centre: the test does not resolve it)"), res.optimum[i]});
  }
  Table tg({"target", "unit", "value", "uncertainty", "predicted", "verified_mean", "verified_sd", "error_percent",
            "within"});
  for (std::size_t k = 0; k < nt; ++k) {
    const auto& t = plan.targets[k];
    tg.add_row({t.name, t.unit, t.value, t.uncertainty, res.predicted[k], res.verified_mean[k], res.verified_sd[k],
                100 * (res.verified_mean[k] - t.value) / t.value, std::string(res.within[k] ? "yes" : "no")});
  }
  out.csv("parameters.csv", par);
  out.csv("targets.csv", tg);
  r.section.table(par, "calibrated parameters");
  r.section.table(tg, "targets: the model's prediction at the optimum and the verification runs");
  for (std::size_t k = 0; k < nt; ++k) {
    const auto& m = res.models[k];
    r.section.paragraph(
        fmt::format("{}: {} (R² {:.4f}, adjusted {:.4f})", m.response, m.equation_actual, m.fit.r2, m.fit.adj_r2));
  }
  r.json = {{"status", tdk::to_string(res.summary.status)},
            {"message", res.summary.message},
            {"runs", res.summary.iterations},
            {"wall_s", wall},
            {"desirability", res.desirability},
            {"best_descent_step", res.best_step},
            {"misfit_path", res.misfit_path},
            {"parameters", par.to_json()},
            {"targets", tg.to_json()},
            {"screening", eff.to_json()},
            {"warnings", res.summary.warnings}};
  out.json("summary.json", r.json);
  std::string tl;
  for (std::size_t k = 0; k < nt; ++k)
    tl += fmt::format("  {} {:.4g} ± {:.2g} {} (target {:.4g} ± {:.2g}): {}\n", plan.targets[k].name,
                      res.verified_mean[k], res.verified_sd[k], plan.targets[k].unit, plan.targets[k].value,
                      plan.targets[k].uncertainty, res.within[k] ? "within" : "OUTSIDE");
  std::string pl;
  for (std::size_t i = 0; i < np; ++i)
    pl += fmt::format("{}{} = {:.4g}", i ? ", " : "", plan.parameters[i].name, res.optimum[i]);
  r.text = fmt::format("calibration {}: {} ({} runs, {:.0f} s)\n  parameters: {}\n{}", plan.file, res.summary.message,
                       res.summary.iterations, wall, pl, tl);
  r.section.paragraph(r.text);
  r.ok = res.summary.ok();
  return r;
}

}  // namespace tdk::sweep

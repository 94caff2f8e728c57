// What `tdk thin` prints, reports and writes: the plan and the timed cycle beside the paper's
// figures, and the sensitivity sweep (one-at-a-time curves and a designed experiment fitted by the
// doe engine).
#include "tdk/thin/present.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"
#include "tdk/doe/design.hpp"
#include "tdk/doe/regression.hpp"
#include "tdk/plot/figure.hpp"
#include "tdk/thin/outputs.hpp"

namespace tdk::thin {
namespace {

using nlohmann::json;
using units::to_mm;

struct Job {
  const ThinStudy& study;
  const JobResult& result;
};

std::string critical_path_text(const TripTiming& t) {
  std::string s;
  for (const auto& a : t.activities)
    if (a.critical) s += fmt::format("{}{} {:.2f} s", s.empty() ? "" : " → ", a.name, a.end - a.start);
  return s;
}

Table elasticity_table(const JobResult& r) {
  Table t({"limit", "resource", "elasticity"});
  for (const auto& e : r.elasticities)
    t.add_row({std::string(to_string(e.limit)), std::string(resource(e.limit)), e.value});
  return t;
}

Table inputs_table(const ThinStudy& s) {
  Table t({"key", "input", "value", "source"});
  for (const auto& i : s.inputs)
    t.add_row({i.key, i.what, i.value, std::string(i.from_paper ? "the paper" : "assumed (the paper gives none)")});
  return t;
}

// The paper's throughput and success rate beside tdk's figures for the study's setting.
Audit paper_audit(const Job& j) {
  Audit a;
  a.source = "Cui et al. 2022 (cam end-effector paper), §4.4";
  const auto& p = j.study.paper;
  const auto& r = j.result;
  std::string assumed;
  for (const auto& i : j.study.inputs)
    if (!i.from_paper) assumed += fmt::format("{}{} {}", assumed.empty() ? "" : "; ", i.what, i.value);
  if (p.plants_per_min) {
    a.add(audit_compare("thin.plants_per_min", "machine throughput", "plants/min", *p.plants_per_min,
                        r.timing.plants_per_min, 0.5,
                        "tdk's figure rests on inputs the paper does not give: " + assumed));
    const auto& g = j.study.spec.machine.gantry;
    const double k = xy_scale_for(j.study.spec, r, *p.plants_per_min);
    AuditRow row;
    row.id = "thin.xy_scale_for_paper_throughput";
    row.quantity =
        fmt::format("XY gantry speed-up (speed and acceleration × k) for {:.0f} plants/min", *p.plants_per_min);
    row.computed = k;
    row.verdict = Verdict::kDerived;
    row.reason = std::isnan(k) ? "not reachable by any XY gantry: the Z moves, the cylinders and the spacing changes "
                                 "alone take longer"
                 : g.x.recorded() ? "the recorded XY times divided by k"
                                  : fmt::format("X at {:.0f} mm/s and {:.0f} mm/s², the other inputs as in the study",
                                                to_mm(k * g.x.limits.speed), to_mm(k * g.x.limits.acceleration));
    a.add(row);
    AuditRow top;
    top.id = "thin.plants_per_min_instant_xy";
    top.quantity = "throughput with XY moves 1000 × faster (the other limits alone)";
    top.unit = "plants/min";
    top.computed = plants_per_min_at_xy_scale(j.study.spec, r, 1e3);
    top.verdict = Verdict::kDerived;
    top.reason = "the ceiling the Z axis, the cylinders and the spacing drive set";
    a.add(top);
    const double mean_trip = r.timing.total / std::max<std::size_t>(1, r.plan.trips.size());
    a.add(audit_compare("thin.time_per_trip", fmt::format("time per trip of {} plants", j.study.spec.machine.fingers),
                        "s", 60.0 * j.study.spec.machine.fingers / *p.plants_per_min, mean_trip, 0.05,
                        "the paper's figure is implied by its throughput at full trips"));
  }
  if (p.success_percent && p.plants_tested > 0)
    a.add(audit_compare("thin.success_rate", "transplanting success rate", "%", *p.success_percent,
                        100.0 * p.plants_transplanted / p.plants_tested, 0.005,
                        fmt::format("{} of {} plants transplanted (§4.4)", p.plants_transplanted, p.plants_tested)));
  return a;
}

json summary_json(const Job& j) {
  const auto& r = j.result;
  const auto& tt = r.timing.trips.empty() ? TripTiming{} : r.timing.trips[r.timing.typical_trip];
  json el = json::object();
  for (const auto& e : r.elasticities) el[to_string(e.limit)] = e.value;
  return {{"title", j.study.title},
          {"plants", r.plan.plants},
          {"trips", r.plan.trips.size()},
          {"full_trips", r.plan.full_trips},
          {"source_cells_selected", r.plan.source_selected},
          {"target_cells_selected", r.plan.target_selected},
          {"source_cells_left", r.plan.source_left},
          {"target_cells_left_empty", r.plan.target_left},
          {"time_per_tray_s", r.timing.total},
          {"plants_per_min", r.timing.plants_per_min},
          {"return_home_s", r.timing.return_home},
          {"wait_for_spacing_s", r.timing.wait_for_spacing},
          {"critical_path_shares_s",
           {{"gantry_xy", r.timing.gantry_xy},
            {"gantry_z", r.timing.gantry_z},
            {"cylinders", r.timing.cylinders},
            {"wait_for_spacing", r.timing.wait_for_spacing}}},
          {"binding", r.binding},
          {"binding_limit", to_string(r.binding_limit)},
          {"elasticities", el},
          {"typical_cycle",
           {{"trip", r.timing.typical_trip + 1},
            {"duration_s", tt.duration},
            {"critical_path", critical_path_text(tt)},
            {"waits_for_spacing_s", tt.wait_source + tt.wait_target}}},
          {"route",
           {{"cost_s", r.route.cost},
            {"nearest_neighbour_s", r.route.nn_cost},
            {"lower_bound_s", r.route.lower_bound},
            {"gap_percent", 100.0 * r.route.gap()},
            {"passes", r.route.passes},
            {"pairing_rounds", r.pairing_rounds},
            {"converged", r.route.converged}}},
          {"cam_drive", j.study.drive_origin},
          {"warnings", r.summary.warnings}};
}

std::string brief(const Job& j) {
  const auto& r = j.result;
  const auto& tt = r.timing.trips[r.timing.typical_trip];
  return fmt::format(
      "{} → {}: {} plants in {} trips ({} full), {:.1f} s per tray, {:.2f} plants/min\n"
      "typical cycle {:.2f} s: {}\n"
      "binds: {} ({} elasticity {:.2f}); the arm waits {:.1f} s for the spacing drive per tray\n"
      "route: {:.2f} s of repositioning, {:.2f} % above the assignment bound (nearest neighbour {:.2f} s)\n",
      j.study.spec.source.tray.name, j.study.spec.target.tray.name, r.plan.plants, r.plan.trips.size(),
      r.plan.full_trips, r.timing.total, r.timing.plants_per_min, tt.duration, critical_path_text(tt), r.binding,
      to_string(r.binding_limit),
      [&] {
        for (const auto& e : r.elasticities)
          if (e.limit == r.binding_limit) return e.value;
        return 0.0;
      }(),
      r.timing.wait_for_spacing, r.route.cost, 100.0 * r.route.gap(), r.route.nn_cost);
}

}  // namespace

report::StudyResult present_job(const ThinStudy& study, const JobResult& result, bool full, bool animation,
                                io::Sink& o) {
  const Job j{study, result};
  const auto& r = j.result;
  const auto& s = j.study.spec;
  report::StudyResult out;
  out.json = summary_json(j);
  out.json["capability"] = full ? "thin cycle" : "thin plan";
  out.text = brief(j);
  const Table plan = plan_table(r);
  const plot::Figure path = path_figure(s, r);
  out.section = report::Section(full ? "thin_cycle" : "thin_plan", j.study.title);
  out.section.headline({{"plants", fmt::format("{} in {} trips ({} with every finger)", r.plan.plants,
                                               r.plan.trips.size(), r.plan.full_trips)},
                        {"time per tray", fmt::format("{:.1f} s", r.timing.total)},
                        {"plants per minute", fmt::format("{:.2f}", r.timing.plants_per_min)},
                        {"binding limit", fmt::format("{} ({})", r.binding, to_string(r.binding_limit))},
                        {"route gap to the assignment bound", fmt::format("{:.2f} %", 100.0 * r.route.gap())}});
  for (const auto& w : r.summary.warnings) out.section.note(w);
  out.section.figure(path.svg(), "The tool's path over both trays in trip order");

  Audit audit;
  std::string gantt;
  Table activities, inputs, elast;
  if (full) {
    const auto& tt = r.timing.trips[r.timing.typical_trip];
    gantt = gantt_svg(tt, fmt::format("One cycle (trip {} of {}): {:.2f} s", r.timing.typical_trip + 1,
                                      r.timing.trips.size(), tt.duration));
    activities = activity_table(tt);
    inputs = inputs_table(j.study);
    elast = elasticity_table(r);
    audit = paper_audit(j);
    out.json["audit"] = audit.to_json();
    out.json["inputs"] = inputs.to_json();
    if (!audit.rows.empty()) out.text += audit.to_text();
    out.section.figure(gantt, "Timing of one cycle: the six steps of the paper's §1.2 on four resources");
    out.section.paragraph("Critical path: " + critical_path_text(tt) + ".");
    out.section.table(elast, "Elasticity of the time per tray to each limit (1: the limit sets the pace)", 3);
    out.section.table(inputs, "Inputs: from the paper, or assumed where it gives none");
    if (!audit.rows.empty()) out.section.audit(audit);
  }
  Table head(plan.columns());
  for (std::size_t i = 0; i < std::min<std::size_t>(plan.size(), 8); ++i) head.add_row(plan.rows()[i]);
  out.section.table(
      head, fmt::format("The first {} of {} trips in route order (all in plan.csv)", head.size(), plan.size()), 4);

  o.csv("plan.csv", plan);
  o.svg("path.svg", path.svg());
  if (full) {
    o.svg("gantt.svg", gantt);
    o.csv("cycle_activities.csv", activities);
    o.csv("elasticities.csv", elast);
    o.csv("inputs.csv", inputs);
    if (!audit.rows.empty()) o.csv("audit.csv", audit.to_table());
    // The whole job in at most a minute of animation (SMIL: text, not an image to rasterise).
    if (animation) o.text("animation.svg", animation_svg(s, r, std::max(1.0, r.timing.total / 60.0)));
  }
  return out;
}

// ---- sweep ----

namespace {

// The one-at-a-time curves: throughput against each curve's values, a table, one figure a curve.
struct CurvesPart {
  Table curves{{"curve", "value", "plants_per_min", "time_per_tray_s", "wait_for_spacing_s", "binding"}};
  std::vector<std::pair<std::string, std::string>> figures;  // file name, SVG
};

plot::Figure curve_figure(const SweepCurve& c, const std::vector<double>& x, const std::vector<double>& y,
                          const ThinStudy& study) {
  plot::Figure f;
  f.title = "Throughput against " + c.name;
  f.xlabel = c.label;
  f.ylabel = "plants per minute";
  plot::Style st_m;
  st_m.marker = "o";
  f.line(x, y, "tdk", st_m);
  if (study.paper.plants_per_min) {
    plot::Style ref;
    ref.dash = "6 3";
    ref.color = "#cc0000";
    f.hline(*study.paper.plants_per_min, fmt::format("the paper's {:.0f} plants/min", *study.paper.plants_per_min),
            ref);
  }
  f.ymin = 0.0;
  f.legend = plot::LegendPos::kLowerRight;
  return f;
}

CurvesPart sweep_curves(const ThinStudy& study, const SweepSpec& w, const Rerun& rerun, const RunOptions& opts,
                        report::StudyResult& out) {
  CurvesPart part;
  json curves_j = json::array();
  std::size_t done = 0, total = 0;
  for (const auto& c : w.curves) total += c.values.size();
  for (std::size_t ci = 0; ci < w.curves.size(); ++ci) {
    const SweepCurve& c = w.curves[ci];
    std::vector<double> x, y;
    for (double v : c.values) {
      if (opts.cancelled()) throw Cancelled();
      opts.report(static_cast<double>(done++) / static_cast<double>(std::max<std::size_t>(1, total)), c.name);
      const JobResult r = rerun({{c.keys, v}});
      part.curves.add_row({c.name, v, r.timing.plants_per_min, r.timing.total, r.timing.wait_for_spacing, r.binding});
      x.push_back(v);
      y.push_back(r.timing.plants_per_min);
    }
    const std::string svg = curve_figure(c, x, y, study).svg();
    part.figures.emplace_back(fmt::format("sweep_{}.svg", ci + 1), svg);
    out.section.figure(svg, "Throughput against " + c.name + " (the other inputs as in the study)");
    curves_j.push_back({{"name", c.name}, {"keys", c.keys}, {"values", x}, {"plants_per_min", y}});
    out.text +=
        fmt::format("{}: {:.2f} … {:.2f} plants/min over {} … {}\n", c.name, y.front(), y.back(), x.front(), x.back());
  }
  out.json = {{"capability", "thin sweep"}, {"curves", curves_j}};
  out.section.table(part.curves, "One-at-a-time sweeps", 4);
  return part;
}

// The design: runs from the doe engine, throughput of each, a quadratic model by the doe engine.
struct DesignPart {
  Table data;
  std::string toml;  // the study file for `tdk doe analyze sweep_doe.toml`
  Table coef;
};

doe::Design sweep_plan(const SweepSpec& w) {
  const int k = static_cast<int>(w.factors.size());
  if (w.design == "box_behnken") return doe::box_behnken(k, w.centre_points);
  if (w.design == "factorial") return doe::full_factorial(k);
  return doe::central_composite(k, doe::CcdType::kFaceCentred, 1.0, w.centre_points);
}

std::string sweep_doe_toml(const SweepSpec& w, const doe::Design& d) {
  std::string names, lows, highs, units;
  for (const auto& f : w.factors) {
    const std::string sep = names.empty() ? "" : ", ";
    names += sep + "\"" + f.name + "\"";
    lows += sep + fmt::format("{:.17g}", f.low);
    highs += sep + fmt::format("{:.17g}", f.high);
    units += sep + "\"" + f.unit + "\"";
  }
  return fmt::format(
      "# Written by tdk thin sweep: the modelled throughput, for `tdk doe analyze sweep_doe.toml`.\n"
      "title = \"Thinning throughput ({} design)\"\nmethod = \"regression\"\n"
      "data = \"sweep_doe.csv\"\nfactors = [{}]\nunits = [{}]\ncoded = true\n"
      "low = [{}]\nhigh = [{}]\nresponses = [\"plants_per_min\"]\nmodel = \"quadratic\"\n",
      d.name, names, units, lows, highs);
}

DesignPart sweep_design(const SweepSpec& w, const Rerun& rerun, const RunOptions& opts, report::StudyResult& out) {
  DesignPart part;
  const int k = static_cast<int>(w.factors.size());
  const doe::Design d = sweep_plan(w);
  std::vector<std::string> cols = {"run"};
  for (const auto& f : w.factors) cols.push_back(f.name);
  for (const auto& f : w.factors) cols.push_back(f.name + (f.unit.empty() ? "" : "_" + f.unit));
  cols.emplace_back("plants_per_min");
  cols.emplace_back("time_per_tray_s");
  part.data = Table(cols);
  Eigen::MatrixXd X(d.rows(), k);
  Eigen::VectorXd Y(d.rows());
  for (int run = 0; run < d.rows(); ++run) {
    if (opts.cancelled()) throw Cancelled();
    std::vector<std::pair<std::vector<std::string>, double>> set;
    std::vector<Cell> row = {static_cast<long long>(run + 1)};
    std::vector<Cell> actual;
    for (int f = 0; f < k; ++f) {
      const auto& F = w.factors[static_cast<std::size_t>(f)];
      const double c = d.coded(run, f);
      const double v = 0.5 * (F.low + F.high) + 0.5 * (F.high - F.low) * c;
      set.emplace_back(F.keys, v);
      X(run, f) = c;
      row.emplace_back(c);
      actual.emplace_back(v);
    }
    const JobResult r = rerun(set);
    Y(run) = r.timing.plants_per_min;
    row.insert(row.end(), actual.begin(), actual.end());
    row.emplace_back(r.timing.plants_per_min);
    row.emplace_back(r.timing.total);
    part.data.add_row(std::move(row));
  }
  doe::RegressionSpec rs;
  for (const auto& f : w.factors) {
    rs.factors.push_back(f.name);
    rs.centre.push_back(0.5 * (f.low + f.high));
    rs.half.push_back(0.5 * (f.high - f.low));
  }
  part.toml = sweep_doe_toml(w, d);
  out.section.table(part.data, fmt::format("{}: {} runs", d.name, d.rows()), 4);
  try {
    const doe::RegressionResult m = doe::analyze_regression(X, Y, rs, "plants_per_min");
    part.coef = Table({"term", "estimate_coded", "p"});
    for (const auto& c : m.coefficients) part.coef.add_row({c.term, c.estimate, c.p});
    out.section.paragraph(fmt::format("Quadratic model in coded units: {} (R² = {:.4f})", m.equation_coded, m.fit.r2));
    out.section.table(part.coef, "Coefficients of the throughput model (coded units)", 4);
    out.json["model"] = {
        {"equation_coded", m.equation_coded}, {"equation_actual", m.equation_actual}, {"r2", m.fit.r2}};
    out.text += fmt::format("{} over {} runs: {} (R² = {:.4f})\n", d.name, d.rows(), m.equation_coded, m.fit.r2);
  } catch (const std::exception& e) {
    out.section.note(std::string("no quadratic model: ") + e.what());
  }
  out.json["design"] = {{"name", d.name}, {"runs", part.data.to_json()}};
  return part;
}

}  // namespace

report::StudyResult run_sweep(const ThinStudy& study, const JobResult& result, const SweepSpec& w, const Rerun& rerun,
                              const RunOptions& opts, io::Sink& o) {
  report::StudyResult out;
  out.section = report::Section("thin_sweep", study.title + ": sensitivities");
  out.text =
      fmt::format("base: {:.2f} plants/min, {:.1f} s per tray\n", result.timing.plants_per_min, result.timing.total);
  const CurvesPart curves = sweep_curves(study, w, rerun, opts, out);
  DesignPart design;
  if (w.design != "none" && !w.factors.empty()) design = sweep_design(w, rerun, opts, out);

  o.csv("sweep_curves.csv", curves.curves);
  for (const auto& [name, svg] : curves.figures) o.svg(name, svg);
  if (!design.data.empty()) {
    o.csv("sweep_doe.csv", design.data);
    o.text("sweep_doe.toml", design.toml);
    if (!design.coef.empty()) o.csv("model_plants_per_min.csv", design.coef);
  }
  return out;
}

}  // namespace tdk::thin

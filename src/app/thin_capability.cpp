// `tdk thin`: the thinning job of the cam end-effector paper (Cui et al. 2022) — plan, cycle, sweep.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "tdk/core/units.hpp"
#include "tdk/doe/design.hpp"
#include "tdk/doe/regression.hpp"
#include "tdk/io/output.hpp"
#include "tdk/plot/figure.hpp"
#include "thin_outputs.hpp"
#include "thin_study.hpp"

namespace tdk::app {
namespace {

using nlohmann::json;
using thin_app::ThinStudy;
using units::to_mm;

struct Curve {
  std::string name, label;
  std::vector<std::string> keys;
  std::vector<double> values;
};
struct Factor {
  std::string name, unit;
  std::vector<std::string> keys;
  double low = 0.0, high = 0.0;
};
struct SweepSpec {
  std::vector<Curve> curves;
  std::vector<Factor> factors;
  std::string design = "box_behnken";
  int centre_points = 1;
};

// [sweep]; checked by every verb (a study is read whole), required by `sweep`.
SweepSpec parse_sweep(io::Section root, bool required) {
  SweepSpec w;
  io::Section s = root.section("sweep", required);
  for (io::Section c : s.sections("curve")) {
    Curve k;
    k.name = c.string("name");
    k.keys = c.strings("keys");
    k.values = c.numbers("values", std::nullopt, {}, 2);
    k.label = c.string("label", k.name);
    if (k.keys.empty()) c.problem("keys", "no study key to vary", "keys = [\"gantry.x.speed_mm_per_s\"]");
    w.curves.push_back(std::move(k));
  }
  io::Section d = s.section("design");
  w.design = d.choice("design", {"box_behnken", "factorial", "face_centred", "none"}, "box_behnken");
  w.centre_points = static_cast<int>(d.integer("centre_points", 1, 1, 20));
  for (io::Section f : s.sections("factor")) {
    Factor k;
    k.name = f.string("name");
    k.keys = f.strings("keys");
    k.unit = f.string("unit", "");
    k.low = f.number("low");
    k.high = f.number("high");
    if (!(k.high > k.low)) f.problem("high", fmt::format("high {} must exceed low {}", k.high, k.low));
    w.factors.push_back(std::move(k));
  }
  const auto nf = static_cast<int>(w.factors.size());
  if (w.design == "box_behnken" && nf > 0 && (nf < 3 || nf > 7))
    d.problem("design", fmt::format("a Box-Behnken design needs 3 to 7 factors, {} given", nf),
              "design = \"face_centred\"");
  if (w.design != "none" && nf == 0 && !w.curves.empty()) w.design = "none";
  return w;
}

// Reads the study, [sweep] included, and runs the job.
struct Job {
  ThinStudy study;
  thin::JobResult result;
  SweepSpec sweep;
};

Job load_and_run(const RunOptions& run, io::Study& st, bool sweep_required = false) {
  Job j{thin_app::parse_thin(st), {}, {}};
  j.sweep = parse_sweep(st.root(), sweep_required);
  st.finish();
  j.result = thin::run(j.study.spec, run);
  return j;
}

std::string critical_path_text(const thin::TripTiming& t) {
  std::string s;
  for (const auto& a : t.activities)
    if (a.critical) s += fmt::format("{}{} {:.2f} s", s.empty() ? "" : " → ", a.name, a.end - a.start);
  return s;
}

Table elasticity_table(const thin::JobResult& r) {
  Table t({"limit", "resource", "elasticity"});
  for (const auto& e : r.elasticities)
    t.add_row({std::string(thin::to_string(e.limit)), std::string(thin::resource(e.limit)), e.value});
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
    const double k = thin::xy_scale_for(j.study.spec, r, *p.plants_per_min);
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
    top.computed = thin::plants_per_min_at_xy_scale(j.study.spec, r, 1e3);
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
  const auto& tt = r.timing.trips.empty() ? thin::TripTiming{} : r.timing.trips[r.timing.typical_trip];
  json el = json::object();
  for (const auto& e : r.elasticities) el[thin::to_string(e.limit)] = e.value;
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
          {"binding_limit", thin::to_string(r.binding_limit)},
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
      thin::to_string(r.binding_limit),
      [&] {
        for (const auto& e : r.elasticities)
          if (e.limit == r.binding_limit) return e.value;
        return 0.0;
      }(),
      r.timing.wait_for_spacing, r.route.cost, 100.0 * r.route.gap(), r.route.nn_cost);
}

VerbResult thin_verb(VerbContext& ctx, bool full) {
  Job j = load_and_run(ctx.run(), ctx.study);
  const auto& r = j.result;
  const auto& s = j.study.spec;
  VerbResult out;
  out.json = summary_json(j);
  out.json["capability"] = full ? "thin cycle" : "thin plan";
  out.text = brief(j);
  const Table plan = thin_app::plan_table(r);
  const plot::Figure path = thin_app::path_figure(s, r);
  out.section = report::Section(full ? "thin_cycle" : "thin_plan", j.study.title);
  out.section.headline({{"plants", fmt::format("{} in {} trips ({} with every finger)", r.plan.plants,
                                               r.plan.trips.size(), r.plan.full_trips)},
                        {"time per tray", fmt::format("{:.1f} s", r.timing.total)},
                        {"plants per minute", fmt::format("{:.2f}", r.timing.plants_per_min)},
                        {"binding limit", fmt::format("{} ({})", r.binding, thin::to_string(r.binding_limit))},
                        {"route gap to the assignment bound", fmt::format("{:.2f} %", 100.0 * r.route.gap())}});
  for (const auto& w : r.summary.warnings) out.section.note(w);
  out.section.figure(path.svg(), "The tool's path over both trays in trip order");

  Audit audit;
  std::string gantt;
  Table activities, inputs, elast;
  if (full) {
    const auto& tt = r.timing.trips[r.timing.typical_trip];
    gantt = thin_app::gantt_svg(tt, fmt::format("One cycle (trip {} of {}): {:.2f} s", r.timing.typical_trip + 1,
                                                r.timing.trips.size(), tt.duration));
    activities = thin_app::activity_table(tt);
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

  auto& o = ctx.out;
  o.csv("plan.csv", plan);
  o.svg("path.svg", path.svg());
  if (full) {
    o.svg("gantt.svg", gantt);
    o.csv("cycle_activities.csv", activities);
    o.csv("elasticities.csv", elast);
    o.csv("inputs.csv", inputs);
    if (!audit.rows.empty()) o.csv("audit.csv", audit.to_table());
    // The whole job in at most a minute of animation (SMIL: text, not an image to rasterise).
    if (ctx.inv.write_files)
      o.text("animation.svg", thin_app::animation_svg(s, r, std::max(1.0, r.timing.total / 60.0)));
  }
  return out;
}

// ---- sweep ----

// One run of the sweep: the study with `keys` set to `value` (each), planned and timed.
thin::JobResult sweep_run(const Invocation& inv, const std::vector<std::pair<std::vector<std::string>, double>>& set) {
  Invocation sub = inv;
  for (const auto& [keys, v] : set)
    for (const auto& k : keys) sub.overrides.emplace_back(k, fmt::format("{:.17g}", v));
  io::Study rs = load_study(sub);
  return load_and_run(sub.run, rs).result;
}

VerbResult thin_sweep(VerbContext& ctx) {
  const Invocation& inv = ctx.inv;
  Job base = load_and_run(inv.run, ctx.study, true);
  const SweepSpec& w = base.sweep;

  VerbResult out;
  out.section = report::Section("thin_sweep", base.study.title + ": sensitivities");
  out.text = fmt::format("base: {:.2f} plants/min, {:.1f} s per tray\n", base.result.timing.plants_per_min,
                         base.result.timing.total);
  Table curves({"curve", "value", "plants_per_min", "time_per_tray_s", "wait_for_spacing_s", "binding"});
  std::vector<std::pair<std::string, std::string>> figures;
  json curves_j = json::array();
  std::size_t done = 0, total = 0;
  for (const auto& c : w.curves) total += c.values.size();
  for (std::size_t ci = 0; ci < w.curves.size(); ++ci) {
    const Curve& c = w.curves[ci];
    std::vector<double> x, y;
    for (double v : c.values) {
      if (inv.run.cancelled()) throw Cancelled();
      inv.run.report(static_cast<double>(done++) / static_cast<double>(std::max<std::size_t>(1, total)), c.name);
      const thin::JobResult r = sweep_run(inv, {{c.keys, v}});
      curves.add_row({c.name, v, r.timing.plants_per_min, r.timing.total, r.timing.wait_for_spacing, r.binding});
      x.push_back(v);
      y.push_back(r.timing.plants_per_min);
    }
    plot::Figure f;
    f.title = "Throughput against " + c.name;
    f.xlabel = c.label;
    f.ylabel = "plants per minute";
    plot::Style st_m;
    st_m.marker = "o";
    f.line(x, y, "tdk", st_m);
    if (base.study.paper.plants_per_min) {
      plot::Style ref;
      ref.dash = "6 3";
      ref.color = "#cc0000";
      f.hline(*base.study.paper.plants_per_min,
              fmt::format("the paper's {:.0f} plants/min", *base.study.paper.plants_per_min), ref);
    }
    f.ymin = 0.0;
    f.legend = plot::LegendPos::kLowerRight;
    figures.emplace_back(fmt::format("sweep_{}.svg", ci + 1), f.svg());
    out.section.figure(f.svg(), "Throughput against " + c.name + " (the other inputs as in the study)");
    curves_j.push_back({{"name", c.name}, {"keys", c.keys}, {"values", x}, {"plants_per_min", y}});
    out.text +=
        fmt::format("{}: {:.2f} … {:.2f} plants/min over {} … {}\n", c.name, y.front(), y.back(), x.front(), x.back());
  }
  out.json = {{"capability", "thin sweep"}, {"curves", curves_j}};
  out.section.table(curves, "One-at-a-time sweeps", 4);

  // The design: runs from the doe engine, throughput of each, a quadratic model by the doe engine.
  Table doe_data;
  std::string doe_toml;
  Table coef;
  if (w.design != "none" && !w.factors.empty()) {
    const int k = static_cast<int>(w.factors.size());
    const doe::Design d = w.design == "box_behnken" ? doe::box_behnken(k, w.centre_points)
                          : w.design == "factorial"
                              ? doe::full_factorial(k)
                              : doe::central_composite(k, doe::CcdType::kFaceCentred, 1.0, w.centre_points);
    std::vector<std::string> cols = {"run"};
    for (const auto& f : w.factors) cols.push_back(f.name);
    for (const auto& f : w.factors) cols.push_back(f.name + (f.unit.empty() ? "" : "_" + f.unit));
    cols.emplace_back("plants_per_min");
    cols.emplace_back("time_per_tray_s");
    doe_data = Table(cols);
    Eigen::MatrixXd X(d.rows(), k);
    Eigen::VectorXd Y(d.rows());
    for (int run = 0; run < d.rows(); ++run) {
      if (inv.run.cancelled()) throw Cancelled();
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
      const thin::JobResult r = sweep_run(inv, set);
      Y(run) = r.timing.plants_per_min;
      row.insert(row.end(), actual.begin(), actual.end());
      row.emplace_back(r.timing.plants_per_min);
      row.emplace_back(r.timing.total);
      doe_data.add_row(std::move(row));
    }
    doe::RegressionSpec rs;
    std::string names, lows, highs, units;
    for (const auto& f : w.factors) {
      rs.factors.push_back(f.name);
      rs.centre.push_back(0.5 * (f.low + f.high));
      rs.half.push_back(0.5 * (f.high - f.low));
      const std::string sep = names.empty() ? "" : ", ";
      names += sep + "\"" + f.name + "\"";
      lows += sep + fmt::format("{:.17g}", f.low);
      highs += sep + fmt::format("{:.17g}", f.high);
      units += sep + "\"" + f.unit + "\"";
    }
    doe_toml = fmt::format(
        "# Written by tdk thin sweep: the modelled throughput, for `tdk doe analyze sweep_doe.toml`.\n"
        "title = \"Thinning throughput ({} design)\"\nmethod = \"regression\"\n"
        "data = \"sweep_doe.csv\"\nfactors = [{}]\nunits = [{}]\ncoded = true\n"
        "low = [{}]\nhigh = [{}]\nresponses = [\"plants_per_min\"]\nmodel = \"quadratic\"\n",
        d.name, names, units, lows, highs);
    out.section.table(doe_data, fmt::format("{}: {} runs", d.name, d.rows()), 4);
    try {
      const doe::RegressionResult m = doe::analyze_regression(X, Y, rs, "plants_per_min");
      coef = Table({"term", "estimate_coded", "p"});
      for (const auto& c : m.coefficients) coef.add_row({c.term, c.estimate, c.p});
      out.section.paragraph(
          fmt::format("Quadratic model in coded units: {} (R² = {:.4f})", m.equation_coded, m.fit.r2));
      out.section.table(coef, "Coefficients of the throughput model (coded units)", 4);
      out.json["model"] = {
          {"equation_coded", m.equation_coded}, {"equation_actual", m.equation_actual}, {"r2", m.fit.r2}};
      out.text += fmt::format("{} over {} runs: {} (R² = {:.4f})\n", d.name, d.rows(), m.equation_coded, m.fit.r2);
    } catch (const std::exception& e) {
      out.section.note(std::string("no quadratic model: ") + e.what());
    }
    out.json["design"] = {{"name", d.name}, {"runs", doe_data.to_json()}};
  }

  auto& o = ctx.out;
  o.csv("sweep_curves.csv", curves);
  for (const auto& [name, svg] : figures) o.svg(name, svg);
  if (!doe_data.empty()) {
    o.csv("sweep_doe.csv", doe_data);
    o.text("sweep_doe.toml", doe_toml);
    if (!coef.empty()) o.csv("model_plants_per_min.csv", coef);
  }
  return out;
}

std::vector<Flag> thin_flags() {
  return {
      key_flag("end_effector.fingers", "Fingers on the end-effector (at most the cam's followers)"),
      key_flag("cam_drive.speed_r_per_min", "Cam motor speed (r/min)"),
      key_flag("cam_drive.follower_speed_mm_per_s", "Cam motor speed given as the follower's peak speed (mm/s)"),
      key_flag("gantry.profile", "Gantry moves: trapezoid (default) or s_curve"),
      key_flag("gantry.travel_height_mm", "Height of the XY moves above the pick height (mm)"),
      key_flag("cylinder.extend_speed_mm_per_s", "Pen cylinder extend speed (mm/s)"),
      key_flag("job.plants", "Plants to move (0: as many as the trays allow)"),
  };
}

}  // namespace

Capability make_thin_capability() {
  Capability c;
  c.name = "thin";
  c.help =
      "Thinning job tray to tray (cam end-effector paper): pick-and-place plan, trip order, cycle timing, "
      "throughput, binding limit, sensitivities";
  c.report_title = "Thinning job: tray to tray with the cam end-effector (Cui et al. 2022)";
  c.verbs = {
      {.name = "plan",
       .help = "Groups, trips and their order (nearest neighbour, 2-opt, Or-opt; gap to the assignment bound)",
       .flags = thin_flags(),
       .body = [](VerbContext& x) { return thin_verb(x, false); }},
      {.name = "cycle",
       .help = "The plan timed: Gantt chart of one cycle, critical path, time per tray, plants/min, binding limit, "
               "animation, the paper's 22 plants/min beside tdk's",
       .flags = thin_flags(),
       .body = [](VerbContext& x) { return thin_verb(x, true); }},
      {.name = "sweep",
       .help = "Throughput against study keys ([[sweep.curve]]) and over a designed experiment ([[sweep.factor]])",
       .flags = thin_flags(),
       .body = thin_sweep},
  };
  c.demo = {{"cycle", "seed001_thin_128_72.toml", "seed001_thin_128_72"},
            {"cycle", "seed001_thin_72_50.toml", "seed001_thin_72_50"},
            {"sweep", "seed001_thin_128_72.toml", "seed001_thin_sweep"}};
  return c;
}

}  // namespace tdk::app

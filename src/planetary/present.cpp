// What `tdk planetary` prints, reports and writes from the library's results: the short summary,
// the report section (headline, tables, figures) and the files (CSV with units, XYZ, DXF R12, SVG).
#include "tdk/planetary/present.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "tdk/core/units.hpp"
#include "tdk/io/dxf.hpp"
#include "tdk/planetary/figures.hpp"
#include "tdk/planetary/summary.hpp"

namespace tdk::planetary {

using units::to_deg;
using units::to_mm;

namespace {
constexpr double kDegPerRad = 180 / std::numbers::pi;
std::vector<double> times(const std::vector<double>& v, double f) {
  std::vector<double> o(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) o[i] = v[i] * f;
  return o;
}

// ---------------------------------------------------------------- the paper's method
std::string paper_text(const PaperRun& r) {
  const ChainSummary& c = r.synthesis.chain;
  std::string t = fmt::format(
      "paper method (eq. (1)–(5), variable projection): F* = {:.7e} mm^4 at A = ({:.3f}, {:.3f}), B1 = ({:.3f}, "
      "{:.3f}) mm\n"
      "  L1 = {:.2f} mm (across poses {:.1f} ± {:.1f}), L2 = {:.2f} mm, θ11 = {:.2f}°, θ21 = {:.2f}° ({} projected "
      "evaluations)\n",
      c.F * 1e12, to_mm(c.A.x()), to_mm(c.A.y()), to_mm(c.B1.x()), to_mm(c.B1.y()), to_mm(c.L11), to_mm(c.L1_mean),
      to_mm(c.L1_std), to_mm(c.L2), to_deg(c.theta11), to_deg(c.theta21), r.synthesis.evaluations);
  if (const auto& p = r.printed)
    t += fmt::format(
        "  the paper's point ({:g}, {:g}, {:g}, {:g}): F = {:.4e} mm^4, {:.2f}× the minimum; L1 = {:.2f}, "
        "L2 = {:.2f} mm, θ11 = {:.2f}°, θ21 = {:.2f}°\n",
        to_mm(p->A.x()), to_mm(p->A.y()), to_mm(p->B1.x()), to_mm(p->B1.y()), p->F * 1e12, p->F / c.F, to_mm(p->L11),
        to_mm(p->L2), to_deg(p->theta11), to_deg(p->theta21));
  t += fmt::format("defects ({}): the design cannot be built as a gear train\n", r.defects.size());
  for (const auto& d : r.defects) t += "  - " + d.message + "\n";
  return t;
}

Table defect_table(const std::vector<Defect>& defects) {
  Table dt({"kind", "from", "to", "defect"});
  for (const auto& d : defects)
    dt.add_row({d.kind, d.from >= 0 ? pose_name(static_cast<std::size_t>(d.from)) : std::string("-"),
                d.to >= 0 ? pose_name(static_cast<std::size_t>(d.to)) : std::string("-"), d.message});
  return dt;
}

void paper_files(const StudySpec& s, const PaperRun& r, const std::array<plot::Figure, 3>& figs, io::Sink& dir) {
  const auto& q = s.poses;
  const RelativeAngles& ra = r.angles;
  Table pt({"pose", "x_mm", "y_mm", "angle_deg", "carrier_angle_deg", "arm_angle_deg", "alpha_deg", "psi_deg",
            "node_ratio"});
  for (std::size_t i = 0; i < q.size(); ++i)
    pt.add_row({pose_name(i), to_mm(q[i].x), to_mm(q[i].y), to_deg(q[i].phi), to_deg(ra.theta1[i]),
                to_deg(ra.theta2[i]), to_deg(ra.alpha[i]), to_deg(ra.psi[i]), ra.node_ratio[i]});
  dir.csv("relative_angles.csv", pt);
  std::vector<double> sa, sp;
  for (std::size_t k = 0; k < r.spline.alpha.size(); ++k) {
    sa.push_back(to_deg(r.spline.alpha[k]));
    sp.push_back(to_deg(r.spline.psi[k]));
  }
  dir.csv("spline_ratio.csv", Table::from_columns({"alpha_deg", "psi_deg", "I"}, {sa, sp, r.spline.ratio}));
  dir.csv("defects.csv", defect_table(r.defects));
  if (!r.audit.rows.empty()) dir.csv("audit.csv", r.audit.to_table());
  dir.svg("chain.svg", figs[0].svg());
  dir.svg("relative_angles.svg", figs[1].svg());
  dir.svg("spline_ratio.svg", figs[2].svg());
}

// ---------------------------------------------------------------- a design
std::string design_toml(const StudySpec& s, const TrainDesign& d, const std::vector<double>& f) {
  std::string t =
      "# A buildable design written by `tdk planetary synth`; run `tdk planetary simulate` on this file.\n[poses]\n";
  // Shortest round-trip numbers (a study's 198.79 stays 198.79, not 198.78999999999999).
  const auto num = [](double v) { return cell_text(Cell{v}); };
  auto arr = [&](const std::vector<double>& v) {
    std::string o = "[";
    for (std::size_t i = 0; i < v.size(); ++i) o += fmt::format("{}{}", i ? ", " : "", num(v[i]));
    return o + "]";
  };
  std::vector<double> x, y, a;
  for (const auto& p : s.poses) {
    x.push_back(to_mm(p.x));
    y.push_back(to_mm(p.y));
    a.push_back(to_deg(p.phi));
  }
  t += "x_mm = " + arr(x) + "\ny_mm = " + arr(y) + "\nangle_deg = " + arr(a) + "\n\n[design]\n";
  t += fmt::format(
      "fixed_pivot_mm = [{}, {}]\nL1_mm = {}\nL2_mm = {}\ncarrier_angle_deg = {}\n"
      "arm_angle_deg = {}\nclamp_offset_deg = {}\nfourier = {}\n",
      num(to_mm(d.A.x())), num(to_mm(d.A.y())), num(to_mm(d.L1)), num(to_mm(d.L2)), num(to_deg(d.theta10)),
      num(to_deg(d.theta20)), num(to_deg(d.clamp_offset)), arr(f));
  return t;
}

// The search: pose errors, the hardest poses, what was enforced and its price.
std::string search_text(const StudySpec& s, const SynthesisRun& r) {
  const BuildableResult& b = r.search;
  std::string t = fmt::format(
      "{}: pose error {:.2f} mm (minimax, 1 mm/°): position ≤ {:.2f} mm, angle ≤ {:.2f}°\n"
      "  A = ({:.2f}, {:.2f}) mm, L1 = {:.2f} mm, L2 = {:.2f} mm, I in [{:.3f}, {:.3f}], |ν| ≤ {:.1f}°, gearbox {:.1f} "
      "mm "
      "({} evaluations)\n",
      r.given ? "given design" : "buildable synthesis", to_mm(b.objective), to_mm(b.max_position_error),
      to_deg(b.max_angle_error), to_mm(b.design.A.x()), to_mm(b.design.A.y()), to_mm(b.design.L1), to_mm(b.design.L2),
      b.ratio_min, b.ratio_max, to_deg(b.max_slope), to_mm(b.gearbox_radius), b.evaluations);
  t += "  hardest poses: " + hardest_poses(b, s.build.angle_weight) + "\n";
  if (s.build.min_curvature_radius > 0.0)
    t += fmt::format("  rack-cuttable pitch curves (convex, radius of curvature ≥ {:.2f} mm): {}; smallest radius {}\n",
                     to_mm(s.build.min_curvature_radius),
                     b.curvature_ratio_max <= 1.0 && b.curvature_ratio_min > 0.0 ? "met" : "NOT met",
                     b.curvature_ratio_min <= 0.0
                         ? std::string("— a concave part")
                         : fmt::format("{:.2f} mm", to_mm(s.build.min_curvature_radius / b.curvature_ratio_max)));
  if (const std::string e = enforced_names(s.build.requirements); !e.empty())
    t += "  requirements enforced in the search (margin 0.25° / 0.3 mm): " + e + "\n";
  if (r.unconstrained)
    t += fmt::format(
        "  price of the requirements: pose error {:.2f} mm with them, {:.2f} mm without (same search): "
        "{:+.2f} mm\n",
        to_mm(b.objective), to_mm(r.unconstrained->objective), to_mm(b.objective - r.unconstrained->objective));
  return t;
}

std::string tolerance_summary(const DesignRun& d) {
  const ToleranceResult& tr = d.tolerance;
  std::string changes;
  for (double a : tr.load.change_alpha) changes += fmt::format("{}{:.0f}°", changes.empty() ? "" : ", ", to_deg(a));
  if (tr.load.change_alpha.empty())
    return fmt::format("the planet's load stays on the {} flank all cycle", tr.load.flank[0] > 0 ? "drive" : "coast");
  return fmt::format(
      "the planet's load changes flank {} times per cycle (carrier at {}), and the arm crosses a "
      "{:.3f}° gap each time ({:.2f} mm at the clamp)",
      tr.load.change_alpha.size(), changes, to_deg(tr.nominal_gap), to_mm(tr.nominal_gap * d.design.L2));
}

// The design through its gears: metrics, checks, the split, cutting, tolerances.
std::string design_text(const StudySpec& s, const DesignRun& d) {
  const Metrics& m = d.metrics;
  const TrainGears& g = d.gears;
  const auto fails = d.verdict.failures();
  std::string t = fmt::format(
      "metrics: picking {:.2f}°, pushing {:.2f}°, difference {:.2f}°, picking depth {:.1f} mm, gearbox {:.1f} mm,\n"
      "         planting depth {:.2f} mm, hole width {:.2f} mm, K = {:.2f}, peak downward speed {:.2f} m/s\n"
      "           uprightness {:.1f}°, clamp clear of the seedling box by {:.1f} mm\n"
      "requirements and gear checks: {} of {} pass\n",
      to_deg(m.picking_angle), to_deg(m.pushing_angle), to_deg(m.angle_difference), to_mm(m.picking_depth),
      to_mm(m.gearbox_radius), to_mm(m.planting_depth), to_mm(m.hole_width), m.quick_return, m.peak_down_speed,
      to_deg(m.uprightness), to_mm(m.tray_clearance), d.verdict.checks.size() - fails.size(), d.verdict.checks.size());
  if (!fails.empty()) t += "failing:\n";
  for (const DesignCheck* f : fails) {
    const Check& c = f->check;
    t += fmt::format("  - {}: {:.2f} {} against {} {} (off by {:.2f} {})\n", c.name, c.value, c.unit, c.bound_text(),
                     c.unit, -c.margin, c.unit);
  }
  if (s.gears.split == Split::kLegacyKs1)
    t += fmt::format(
        "k_s = 1 (the paper's split): gear 2 turns {:.3f}°, the planet {:.3f}° per carrier turn: the "
        "gears do NOT close (tdk's default k_s = mean(I^−1/2) = {:.6f} does)\n",
        to_deg(g.stage1.driven.turn), to_deg(g.stage2.driven.turn), g.gear2_turn_ks1 / (2 * std::numbers::pi));
  std::string cut;
  for (std::size_t k = 0; k < d.cutting.size(); ++k) {
    const auto& c = d.cutting[k];
    cut += fmt::format("{}{} z = {}{}{}", k ? ", " : "", gear_names()[k], c.teeth,
                       c.undercut ? fmt::format(" (undercut: ρ_min {:.1f} < {:.1f} mm)", to_mm(c.min_convex_radius),
                                                to_mm(c.undercut_limit))
                                  : "",
                       c.concave_ranges.empty() ? "" : fmt::format(" [{} concave part(s)]", c.concave_ranges.size()));
  }
  t += fmt::format("gear cutting at module {:.2f} mm, pressure angle {:.0f}°: {}\n", to_mm(s.gears.module),
                   to_deg(s.gears.pressure_angle), cut);
  const ToleranceResult& tr = d.tolerance;
  t += fmt::format(
      "tolerances ({} runs, backlash {:.3g} mm, centre distances ±{:.3g} mm): {}; planting depth "
      "{:.2f} ± {:.2f} mm, uprightness {:.2f}° … {:.2f}°\n",
      tr.runs, to_mm(s.tolerance.backlash), to_mm(s.tolerance.center_distance_error), tolerance_summary(d),
      to_mm(tr.planting_depth.mean), to_mm(tr.planting_depth.std), to_deg(tr.uprightness.min),
      to_deg(tr.uprightness.max));
  return t;
}

// The verdict in words (after the section's paragraph: the terminal only).
std::string verdict_text(const SynthesisRun& r) {
  const DesignVerdict& v = r.verdict();
  std::string t = v.buildable ? "buildable: every gear-train constraint holds (closure, ratio, slope, gearbox, path "
                                "depth, tooth checks)\n"
                              : "NOT buildable: a gear-train constraint fails (see the checks)\n";
  std::string teeth;
  for (const auto& c : v.checks)
    if (c.id == CheckId::kTooth && !c.check.pass)
      teeth += fmt::format("  - {}: {}\n", c.check.id, c.check.note.empty() ? c.check.name : c.check.note);
  if (!teeth.empty())
    t += "the train's gears cannot get valid teeth (simulated generation, [teeth] of the study):\n" + teeth;
  if (!v.requirements_pass)
    t += "the design misses some of the paper's requirements (Chen et al. 2026, §1.2.1): see the requirement "
         "table\n";
  if (v.enforced_fails && !r.given)
    t += "no design the search found meets every enforced requirement with these poses and bounds: relax a bound, "
         "enforce fewer (enforce_only), or cap the pose error differently\n";
  return t;
}

Table residual_table(const BuildableResult& b, bool reached) {
  std::vector<std::string> cols = {"pose", "alpha_deg", "position_error_mm", "angle_error_deg"};
  if (reached) cols.insert(cols.end(), {"x_mm", "y_mm", "angle_deg"});
  Table t(cols);
  for (std::size_t i = 0; i < b.residuals.size(); ++i) {
    const auto& p = b.residuals[i];
    std::vector<Cell> row = {pose_name(i), to_deg(p.alpha), to_mm(p.position_error), to_deg(p.angle_error)};
    if (reached) row.insert(row.end(), {to_mm(p.reached.x), to_mm(p.reached.y), to_deg(p.reached.phi)});
    t.add_row(row);
  }
  return t;
}

Table tolerance_table(const ToleranceResult& tr) {
  Table tol({"metric", "unit", "mean", "std", "min", "max"});
  auto row = [&](const char* name, const char* unit, const Spread& s, double f) {
    tol.add_row({std::string(name), std::string(unit), s.mean * f, s.std * f, s.min * f, s.max * f});
  };
  row("planting depth", "mm", tr.planting_depth, 1e3);
  row("hole width", "mm", tr.hole_width, 1e3);
  row("pushing angle", "deg", tr.pushing_angle, kDegPerRad);
  row("picking angle", "deg", tr.picking_angle, kDegPerRad);
  row("uprightness", "deg", tr.uprightness, kDegPerRad);
  return tol;
}

report::Section synthesis_section(const StudySpec& s, const SynthesisRun& r, const DesignFigures& f,
                                  const std::string& text) {
  const BuildableResult& b = r.search;
  const bool enforcing = s.build.requirements.enforce != 0 && !r.given;
  report::Section sec(r.given     ? "planetary-simulate"
                      : enforcing ? "planetary-requirements"
                                  : "planetary-buildable",
                      r.given     ? "Chen et al. 2026: simulation of a given design"
                      : enforcing ? "Chen et al. 2026: buildable synthesis with the design requirements as constraints"
                                  : "Chen et al. 2026: buildable synthesis (tdk)");
  if (r.unconstrained)
    sec.paragraph(fmt::format(
        "The trade-off: meeting the requirements of §1.2.1 costs {:.2f} mm of minimax pose error ({:.2f} mm against "
        "{:.2f} mm for the same search without them). The poses of Table 2 and the requirements cannot both be met by "
        "a "
        "buildable train; the designer chooses which to trust.",
        to_mm(b.objective - r.unconstrained->objective), to_mm(b.objective), to_mm(r.unconstrained->objective)));
  sec.headline({{"pose error (minimax)", fmt::format("{:.2f} mm", to_mm(b.objective))},
                {"max position / angle error",
                 fmt::format("{:.2f} mm / {:.2f}°", to_mm(b.max_position_error), to_deg(b.max_angle_error))},
                {"gearbox radius", fmt::format("{:.1f} mm", to_mm(b.gearbox_radius))},
                {"yardsticks (notes)", "lower bound 12.98 mm; best known constrained design 17.1 mm"}});
  sec.table(residual_table(b, true), "Residual at each key pose (design − target), in the given order");
  const DesignRun& d = r.design;
  sec.checks(d.verdict.check_list(), "Requirements (Chen et al. 2026, §1.2.1 and Table 4) and gear checks");
  sec.table(tolerance_table(d.tolerance),
            fmt::format("Tolerance Monte Carlo: {} runs, backlash {:.3g} mm per mesh, centre distances ±{:.3g} mm; {}",
                        d.tolerance.runs, to_mm(s.tolerance.backlash), to_mm(s.tolerance.center_distance_error),
                        tolerance_summary(d)));
  sec.figure(f.trajectory.svg(),
             "Static trajectory through the gears, key poses (orange) and the clamp at each pose "
             "(orange: target, blue: design)");
  sec.figure(f.dynamic.svg(), "Dynamic trajectory and the soil surface used for the planting depth and hole width");
  sec.figure(f.ratio.svg(), "Total ratio and its split (eq. (9), (10))");
  sec.figure(f.pitch1.svg(), "Stage-1 pitch curves (eq. (11)–(14))");
  sec.figure(f.pitch2.svg(), "Stage-2 pitch curves");
  sec.figure(f.velocity.svg(), "Clamp-point velocity (Chen et al. 2026, Fig. 13 b)");
  sec.figure(f.flank.svg(), "Backlash: where the planet's load changes tooth flank (the tolerance study's model)");
  sec.paragraph(text);
  return sec;
}

// Trajectory, ratio and pitch-curve tables (CSV, XYZ, DXF R12: each gear in its own body frame, laid side by side).
void curve_files(const DesignRun& d, double forward_speed, io::Sink& out) {
  const Trajectory& t = d.trajectory;
  const TrainGears& g = d.gears;
  const std::vector<double> adeg = times(t.alpha, kDegPerRad), ts = times(t.alpha, 1.0 / t.omega);
  out.csv("trajectory.csv",
          Table::from_columns(
              {"alpha_deg", "t_s", "x_mm", "y_mm", "x_dynamic_mm", "angle_deg", "psi_deg", "vx_m_per_s", "vy_m_per_s",
               "ax_m_per_s2", "ay_m_per_s2", "arm_omega_rad_per_s", "arm_alpha_rad_per_s2"},
              {adeg, ts, times(t.x, 1e3), times(t.y, 1e3), times(dynamic_x(t, forward_speed), 1e3),
               times(t.phi, kDegPerRad), times(t.psi, kDegPerRad), t.vx, t.vy, t.ax, t.ay, t.arm_omega, t.arm_alpha}));
  out.csv("ratio.csv", Table::from_columns({"alpha_deg", "I", "i12", "i34"}, {adeg, g.I, g.i12, stage2_ratio(g)}));
  io::DxfWriter dxf;
  const char* layer[4] = {"SUN1", "GEAR2", "GEAR3", "PLANET4"};
  const char* stem[4] = {"pitch_sun1", "pitch_gear2", "pitch_gear3", "pitch_planet4"};
  const auto curves = pitch_curves(g);
  for (int k = 0; k < 4; ++k) {
    std::vector<double> x, y;
    curves[k]->points(x, y);
    std::vector<double> xs = x;
    for (double& v : xs) v += 0.1 * k;
    dxf.layer(layer[k], k + 1).polyline(layer[k], xs, y, true);
    dxf.circle(layer[k], 0.1 * k, 0.0, 0.001);
    out.text(std::string(stem[k]) + ".xyz", io::xyz_text(x, y, {}, true));
    out.csv(std::string(stem[k]) + ".csv",
            Table::from_columns({"theta_deg", "r_mm", "x_mm", "y_mm", "slope_deg"},
                                {times(curves[k]->theta, kDegPerRad), times(curves[k]->r, 1e3), times(x, 1e3),
                                 times(y, 1e3), times(curves[k]->slope_angle(), kDegPerRad)}));
  }
  out.text("pitch_curves.dxf", dxf.str());
}

void synthesis_files(const StudySpec& s, const SynthesisRun& r, const DesignFigures& f, io::Sink& dir) {
  const DesignRun& d = r.design;
  curve_files(d, s.build.planting.forward_speed, dir);
  dir.csv("requirements.csv", d.verdict.check_list().to_table());
  const std::pair<const char*, const plot::Figure*> svgs[] = {
      {"trajectory.svg", &f.trajectory},     {"dynamic_trajectory.svg", &f.dynamic}, {"ratio.svg", &f.ratio},
      {"pitch_stage1.svg", &f.pitch1},       {"pitch_stage2.svg", &f.pitch2},        {"velocity.svg", &f.velocity},
      {"acceleration.svg", &f.acceleration}, {"arm_rotation.svg", &f.arm},           {"flank_load.svg", &f.flank}};
  for (const auto& [name, fig] : svgs) dir.svg(name, fig->svg());
  const std::vector<double> flank(d.tolerance.load.flank.begin(), d.tolerance.load.flank.end());
  dir.csv("flank_load.csv",
          Table::from_columns({"alpha_deg", "arm_torque_N_m", "flank"},
                              {times(d.trajectory.alpha, kDegPerRad), d.tolerance.load.torque, flank}));
  dir.csv("residuals.csv", residual_table(r.search, false));
  dir.text("design.toml", design_toml(s, r.search.design, r.search.fourier));
}
}  // namespace

report::StudyResult present_paper(const StudySpec& s, const PaperRun& r, io::Sink& files) {
  report::StudyResult out;
  out.json = to_json(s, r);
  out.text = paper_text(r);
  const ChainSummary& c = r.synthesis.chain;
  out.section = report::Section("planetary-paper", "Chen et al. 2026: the paper's method");
  out.section.headline(
      {{"eq. (5) global minimum", fmt::format("{:.7e} mm⁴", c.F * 1e12)},
       {"A, B1", fmt::format("({:.2f}, {:.2f}), ({:.2f}, {:.2f}) mm", to_mm(c.A.x()), to_mm(c.A.y()), to_mm(c.B1.x()),
                             to_mm(c.B1.y()))},
       {"paper's point", r.printed ? fmt::format("{:.2f}× the minimum", r.printed->F / c.F) : "not given"},
       {"defects", fmt::format("{}", r.defects.size())}});
  out.section.paragraph(out.text);
  out.section.table(defect_table(r.defects), "Defects of the paper-method design, pose by pose");
  if (!r.audit.rows.empty()) out.section.audit(r.audit);
  const std::array<plot::Figure, 3> figs = {chain_figure(s.poses, c), relative_angle_figure(r.angles, r.spline),
                                            spline_ratio_figure(r.spline)};
  out.section.figure(figs[0].svg(), "The 2R idealisation at the eq. (5) optimum and its reach annulus");
  out.section.figure(figs[1].svg(), "Relative angles: ψ falls between q3→q5 and q6→q7 (negative ratio)");
  out.section.figure(figs[2].svg(), "The spline's ratio: negative parts cannot be made by gears");
  paper_files(s, r, figs, files);
  out.ok = r.defects.empty();
  return out;
}

report::StudyResult present_synthesis(const StudySpec& s, const SynthesisRun& r, io::Sink& files) {
  report::StudyResult out;
  out.json = to_json(s, r);
  out.text = search_text(s, r) + design_text(s, r.design);
  const DesignFigures f = design_figures(s, r.design);
  out.section = synthesis_section(s, r, f, out.text);
  out.text += verdict_text(r);
  synthesis_files(s, r, f, files);
  out.ok = r.verdict().pass();
  return out;
}

}  // namespace tdk::planetary

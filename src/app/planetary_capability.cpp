// `tdk planetary`: the noncircular-gear planetary planting mechanism of seed 002.
//   synth --method paper      the paper's 2R multi-pose synthesis (eq. (1)–(9)), its defects, the audit
//   synth [--method buildable] a buildable gear train from the key poses, simulated and checked
//   simulate                  a given design ([design] section) through its gears, metrics, tolerances
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "planetary_study.hpp"
#include "tdk/core/audit.hpp"
#include "tdk/core/units.hpp"
#include "tdk/io/output.hpp"
#include "tdk/plot/figure.hpp"

namespace tdk::app {

using namespace tdk::planetary;
using namespace planetary_detail;
using units::to_deg;
using units::to_mm;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
nlohmann::json mm2(const Vec2& v) { return {to_mm(v.x()), to_mm(v.y())}; }

nlohmann::json chain_json(const ChainSummary& c) {
  return {{"objective", c.F * 1e12},       {"objective_unit", "mm^4"},
          {"fixed_pivot_mm", mm2(c.A)},    {"moving_pivot_mm", mm2(c.B1)},
          {"L1_mm", to_mm(c.L11)},         {"L2_mm", to_mm(c.L2)},
          {"L1_mean_mm", to_mm(c.L1_mean)}, {"L1_std_mm", to_mm(c.L1_std)},
          {"L1_min_mm", to_mm(c.L1_min)},  {"L1_max_mm", to_mm(c.L1_max)},
          {"carrier_angle_deg", to_deg(c.theta11)}, {"arm_angle_deg", to_deg(c.theta21)},
          {"length_objective_mm2", c.length_objective * 1e6}, {"length_variance_mm2", c.length_variance * 1e6}};
}

// ---------------------------------------------------------------- the paper's method
VerbResult run_paper(const PlanetarySpec& spec, const io::Study& st, const Invocation& inv,
                     std::chrono::steady_clock::time_point t0) {
  const auto& q = spec.poses;
  const PaperSynthesis ps = synthesize_paper(q, spec.paper);
  if (!ps.summary.ok()) throw RuntimeError(ps.summary.message);
  const ChainSummary& c = ps.chain;
  const RelativeAngles ra = relative_angles(q, c.A, c.B1);
  const SplineRatio sr = spline_ratio(ra);
  const std::vector<Defect> defects = detect_defects(q, c, ra, sr);
  VerbResult r;
  nlohmann::json j = chain_json(c);
  j["method"] = "paper";
  j["buildable"] = false;
  j["evaluations"] = ps.evaluations;
  nlohmann::json dj = nlohmann::json::array();
  for (const auto& d : defects) dj.push_back({{"kind", d.kind}, {"from", d.from + 1}, {"to", d.to + 1}, {"message", d.message}});
  j["defects"] = dj;
  nlohmann::json pj = nlohmann::json::array();
  for (std::size_t i = 0; i < q.size(); ++i)
    pj.push_back({{"pose", pose_name(i)}, {"carrier_angle_deg", to_deg(ra.theta1[i])}, {"arm_angle_deg", to_deg(ra.theta2[i])},
                  {"alpha_deg", to_deg(ra.alpha[i])}, {"psi_deg", to_deg(ra.psi[i])}, {"node_ratio", ra.node_ratio[i]}});
  j["poses"] = pj;
  j["raw_winding"] = ra.raw_winding;
  j["spline_negative_fraction"] = sr.negative_fraction;
  // The paper's printed point, evaluated beside the optimum.
  Audit audit;
  audit.source = "seed 002";
  std::optional<ChainSummary> pc;
  if (spec.paper_A && spec.paper_B1) {
    pc = summarize_chain(q, *spec.paper_A, *spec.paper_B1);
    j["paper_point"] = chain_json(*pc);
    j["paper_point"]["objective_ratio_to_optimum"] = pc->F / c.F;
    const RelativeAngles pra = relative_angles(q, pc->A, pc->B1);
    const auto pdef = detect_defects(q, *pc, pra, spline_ratio(pra));
    nlohmann::json pd = nlohmann::json::array();
    for (const auto& d : pdef) pd.push_back({{"kind", d.kind}, {"from", d.from + 1}, {"to", d.to + 1}, {"message", d.message}});
    j["paper_point"]["defects"] = pd;
    audit.add(audit_compare("planetary.eq5_at_paper_point", "eq. (5) at the printed optimum vs the global minimum", "mm^4",
                            c.F * 1e12, pc->F * 1e12, 0.01 * c.F * 1e12,
                            fmt::format("the printed (−76, 53, 7, 43) is {:.2f}× the minimum; not a minimum of eq. (5)",
                                        pc->F / c.F)));
    audit.add(audit_compare("planetary.L1", "carrier length L1 = |B1 − A| at the printed point", "mm", 83.0, to_mm(pc->L11), 0.5,
                            "rounded to 83 in the paper"));
    audit.add(audit_compare("planetary.L2", "arm length L2 at the printed point", "mm", 192.0, to_mm(pc->L2), 0.5,
                            "rounded to 192"));
    audit.add(audit_compare("planetary.theta11", "initial carrier angle", "deg", -7.0, to_deg(pc->theta11), 0.5, "rounded to −7°"));
    audit.add(audit_compare("planetary.theta21", "initial arm angle", "deg", 2.0, to_deg(pc->theta21), 0.5, "rounded to 2°"));
    AuditRow fit;
    fit.id = "planetary.fitness";
    fit.quantity = "GA fitness 0.44834 of Fig. 5";
    fit.unit = "";
    fit.paper = 0.44834;
    fit.computed = c.F * 1e12;
    fit.verdict = Verdict::kDiffers;
    fit.reason = "no normalisation of eq. (5) reproduces it (notes: only coincidences bracket 0.448); tdk reports F in mm⁴";
    audit.add(fit);
  }
  // Text.
  r.text = fmt::format(
      "paper method (eq. (1)–(5), variable projection): F* = {:.7e} mm^4 at A = ({:.3f}, {:.3f}), B1 = ({:.3f}, {:.3f}) mm\n"
      "  L1 = {:.2f} mm (across poses {:.1f} ± {:.1f}), L2 = {:.2f} mm, θ11 = {:.2f}°, θ21 = {:.2f}° ({} projected evaluations)\n",
      c.F * 1e12, to_mm(c.A.x()), to_mm(c.A.y()), to_mm(c.B1.x()), to_mm(c.B1.y()), to_mm(c.L11), to_mm(c.L1_mean),
      to_mm(c.L1_std), to_mm(c.L2), to_deg(c.theta11), to_deg(c.theta21), ps.evaluations);
  if (pc)
    r.text += fmt::format("  the paper's point (−76, 53, 7, 43): F = {:.4e} mm^4, {:.2f}× the minimum; L1 = {:.2f}, L2 = {:.2f} mm, "
                          "θ11 = {:.2f}°, θ21 = {:.2f}°\n",
                          pc->F * 1e12, pc->F / c.F, to_mm(pc->L11), to_mm(pc->L2), to_deg(pc->theta11), to_deg(pc->theta21));
  r.text += fmt::format("defects ({}): the design cannot be built as a gear train\n", defects.size());
  for (const auto& d : defects) r.text += "  - " + d.message + "\n";
  // Report section.
  r.section = report::Section("planetary-paper", "seed 002: the paper's method");
  r.section.headline({{"eq. (5) global minimum", fmt::format("{:.7e} mm⁴", c.F * 1e12)},
                      {"A, B1", fmt::format("({:.2f}, {:.2f}), ({:.2f}, {:.2f}) mm", to_mm(c.A.x()), to_mm(c.A.y()),
                                            to_mm(c.B1.x()), to_mm(c.B1.y()))},
                      {"paper's point", pc ? fmt::format("{:.2f}× the minimum", pc->F / c.F) : "not given"},
                      {"defects", fmt::format("{}", defects.size())}});
  r.section.paragraph(r.text);
  Table dt({"kind", "from", "to", "defect"});
  for (const auto& d : defects)
    dt.add_row({d.kind, d.from >= 0 ? pose_name(static_cast<std::size_t>(d.from)) : std::string("-"),
                d.to >= 0 ? pose_name(static_cast<std::size_t>(d.to)) : std::string("-"), d.message});
  r.section.table(dt, "Defects of the paper-method design, pose by pose");
  if (!audit.rows.empty()) r.section.audit(audit);
  // Figures: the chain at the poses; ψ(α) nodes and spline; the spline's ratio.
  plot::Figure fc;
  fc.title = "Paper method: 2R chain at the key poses (eq. (5) optimum)";
  fc.xlabel = "x (mm)";
  fc.ylabel = "y (mm)";
  fc.equal_aspect = true;
  fc.width = 720;
  fc.height = 620;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Vec2 B = moving_pivot(q, c.B1, i);
    plot::Style s;
    s.color = "#999999";
    s.width = 1.0;
    fc.line({to_mm(c.A.x()), to_mm(B.x()), to_mm(q[i].x)}, {to_mm(c.A.y()), to_mm(B.y()), to_mm(q[i].y)},
            i == 0 ? "chain A–B_i–q_i" : "", s);
    fc.annotate(to_mm(q[i].x) + 4, to_mm(q[i].y) + 4, pose_name(i));
  }
  {
    std::vector<double> x, y;
    for (const auto& p : q) {
      x.push_back(to_mm(p.x));
      y.push_back(to_mm(p.y));
    }
    plot::Style s;
    s.color = "#d55e00";
    s.marker = "o";
    fc.scatter(x, y, "key poses", s);
    const double L1 = c.L11, L2 = c.L2;
    std::vector<double> cx, cy, cx2, cy2;
    for (int k = 0; k <= 360; ++k) {
      const double a = 2 * std::numbers::pi * k / 360;
      cx.push_back(to_mm(c.A.x() + (L1 + L2) * std::cos(a)));
      cy.push_back(to_mm(c.A.y() + (L1 + L2) * std::sin(a)));
      cx2.push_back(to_mm(c.A.x() + std::abs(L1 - L2) * std::cos(a)));
      cy2.push_back(to_mm(c.A.y() + std::abs(L1 - L2) * std::sin(a)));
    }
    plot::Style rs;
    rs.color = "#0072b2";
    rs.dash = "5 3";
    rs.width = 1.0;
    fc.line(cx, cy, "reach L1 ± L2", rs);
    fc.line(cx2, cy2, "", rs);
  }
  plot::Figure fa;
  fa.title = "Relative angle ψ (eq. (8)) against carrier rotation α";
  fa.xlabel = "carrier rotation α (deg)";
  fa.ylabel = "ψ (deg)";
  {
    std::vector<double> sa, sp, na, np;
    for (std::size_t k = 0; k < sr.alpha.size(); ++k) {
      sa.push_back(to_deg(sr.alpha[k]));
      sp.push_back(to_deg(sr.psi[k]));
    }
    for (std::size_t i = 0; i < ra.alpha.size(); ++i) {
      na.push_back(to_deg(ra.alpha[i]));
      np.push_back(to_deg(ra.psi[i]));
    }
    plot::Style sl;
    sl.color = "#0072b2";
    fa.line(sa, sp, "cubic spline in pose order", sl);
    plot::Style s;
    s.marker = "o";
    s.color = "#d55e00";
    s.width = 0.8;
    s.dash = "3 3";
    fa.line(na, np, "poses (q1 … q10, q1)", s);
  }
  plot::Figure fr;
  fr.title = "Ratio I = dα/dψ along the spline (eq. (9))";
  fr.xlabel = "carrier rotation α (deg)";
  fr.ylabel = "I";
  fr.ymin = -5;
  fr.ymax = 5;
  {
    std::vector<double> sa, si;
    for (std::size_t k = 0; k < sr.alpha.size(); ++k) {
      sa.push_back(to_deg(sr.alpha[k]));
      si.push_back(std::clamp(sr.ratio[k], -5.0, 5.0));
    }
    fr.line(sa, si, "I (clipped to ±5)");
    fr.hline(0.0, "I = 0");
  }
  r.section.figure(fc.svg(), "The 2R idealisation at the eq. (5) optimum and its reach annulus");
  r.section.figure(fa.svg(), "Relative angles: ψ falls between q3→q5 and q6→q7 (negative ratio)");
  r.section.figure(fr.svg(), "The spline's ratio: negative parts cannot be made by gears");
  r.json = j;
  if (inv.write_files) {
    io::OutputDir out(inv.out_dir, {.bom = inv.bom});
    Table pt({"pose", "x_mm", "y_mm", "angle_deg", "carrier_angle_deg", "arm_angle_deg", "alpha_deg", "psi_deg", "node_ratio"});
    for (std::size_t i = 0; i < q.size(); ++i)
      pt.add_row({pose_name(i), to_mm(q[i].x), to_mm(q[i].y), to_deg(q[i].phi), to_deg(ra.theta1[i]), to_deg(ra.theta2[i]),
                  to_deg(ra.alpha[i]), to_deg(ra.psi[i]), ra.node_ratio[i]});
    out.write_csv("relative_angles.csv", pt);
    std::vector<double> sa, sp;
    for (std::size_t k = 0; k < sr.alpha.size(); ++k) {
      sa.push_back(to_deg(sr.alpha[k]));
      sp.push_back(to_deg(sr.psi[k]));
    }
    out.write_csv("spline_ratio.csv", Table::from_columns({"alpha_deg", "psi_deg", "I"}, {sa, sp, sr.ratio}));
    out.write_csv("defects.csv", dt);
    if (!audit.rows.empty()) out.write_csv("audit.csv", audit.to_table());
    out.write_svg("chain.svg", fc.svg(), inv.png);
    out.write_svg("relative_angles.svg", fa.svg(), inv.png);
    out.write_svg("spline_ratio.svg", fr.svg(), inv.png);
    r.files = out.files();
  }
  r.exit_code = defects.empty() ? 0 : 3;
  write_standard_files(inv, "planetary synth", st, r, seconds_since(t0));
  return r;
}

// ---------------------------------------------------------------- buildable synthesis
nlohmann::json design_json(const TrainDesign& d, const std::vector<double>& fourier) {
  const Vec2 B = d.A + d.L1 * kinematics::unit(d.theta10);
  return {{"fixed_pivot_mm", mm2(d.A)},
          {"moving_pivot_mm", mm2(B)},
          {"L1_mm", to_mm(d.L1)},
          {"L2_mm", to_mm(d.L2)},
          {"carrier_angle_deg", to_deg(d.theta10)},
          {"arm_angle_deg", to_deg(d.theta20)},
          {"clamp_offset_deg", to_deg(d.clamp_offset)},
          {"carrier", d.direction < 0 ? "clockwise" : "anticlockwise"},
          {"fourier", fourier}};
}

void residual_output(const PlanetarySpec& spec, const BuildableResult& b, VerbResult& r, nlohmann::json& j) {
  nlohmann::json rj = nlohmann::json::array();
  Table rt({"pose", "alpha_deg", "position_error_mm", "angle_error_deg", "x_mm", "y_mm", "angle_deg"});
  for (std::size_t i = 0; i < b.residuals.size(); ++i) {
    const auto& p = b.residuals[i];
    rj.push_back({{"pose", pose_name(i)}, {"alpha_deg", to_deg(p.alpha)}, {"position_error_mm", to_mm(p.position_error)},
                  {"angle_error_deg", to_deg(p.angle_error)}});
    rt.add_row({pose_name(i), to_deg(p.alpha), to_mm(p.position_error), to_deg(p.angle_error), to_mm(p.reached.x),
                to_mm(p.reached.y), to_deg(p.reached.phi)});
  }
  j["residuals"] = rj;
  r.section.table(rt, "Residual at each key pose (design − target), in the given order");
  (void)spec;
}

std::string design_toml(const PlanetarySpec& spec, const TrainDesign& d, const std::vector<double>& f) {
  std::string s = "# A buildable design written by `tdk planetary synth`; run `tdk planetary simulate` on this file.\n[poses]\n";
  auto arr = [](const std::vector<double>& v) {
    std::string o = "[";
    for (std::size_t i = 0; i < v.size(); ++i) o += fmt::format("{}{:.17g}", i ? ", " : "", v[i]);
    return o + "]";
  };
  std::vector<double> x, y, a;
  for (const auto& p : spec.poses) {
    x.push_back(to_mm(p.x));
    y.push_back(to_mm(p.y));
    a.push_back(to_deg(p.phi));
  }
  s += "x_mm = " + arr(x) + "\ny_mm = " + arr(y) + "\nangle_deg = " + arr(a) + "\n\n[design]\n";
  s += fmt::format("fixed_pivot_mm = [{:.17g}, {:.17g}]\nL1_mm = {:.17g}\nL2_mm = {:.17g}\ncarrier_angle_deg = {:.17g}\n"
                   "arm_angle_deg = {:.17g}\nclamp_offset_deg = {:.17g}\nfourier = {}\n",
                   to_mm(d.A.x()), to_mm(d.A.y()), to_mm(d.L1), to_mm(d.L2), to_deg(d.theta10), to_deg(d.theta20),
                   to_deg(d.clamp_offset), arr(f));
  return s;
}

VerbResult run_buildable(const PlanetarySpec& spec, const io::Study& st, const Invocation& inv,
                         std::chrono::steady_clock::time_point t0, bool given) {
  BuildableResult b;
  if (given) {
    b = evaluate_design(spec.poses, spec.design, spec.fourier, spec.build);
    b.summary.message = "design given in the study";
  } else {
    b = synthesize_buildable(spec.poses, spec.build, inv.run);
  }
  // The price of the enforced requirements: the same search without them (same seed).
  std::optional<BuildableResult> unconstrained;
  if (!given && spec.price) {
    BuildableOptions o = spec.build;
    o.requirements.enforce = 0;
    unconstrained = synthesize_buildable(spec.poses, o, inv.run);
  }
  VerbResult r;
  const bool enforcing = spec.req.enforce != 0 && !given;
  r.section = report::Section(given ? "planetary-simulate" : enforcing ? "planetary-requirements" : "planetary-buildable",
                              given       ? "seed 002: simulation of a given design"
                              : enforcing ? "seed 002: buildable synthesis with the design requirements as constraints"
                                          : "seed 002: buildable synthesis (tdk)");
  nlohmann::json j = design_json(b.design, b.fourier);
  const bool feasible = b.penalty <= 1e-9;
  j["method"] = given ? "given" : "buildable";
  j["objective"] = to_mm(b.objective);
  j["objective_unit"] = "mm (minimax, 1 mm per degree)";
  j["max_position_error_mm"] = to_mm(b.max_position_error);
  j["max_angle_error_deg"] = to_deg(b.max_angle_error);
  j["gearbox_radius_mm"] = to_mm(b.gearbox_radius);
  j["ratio_range"] = {b.ratio_min, b.ratio_max};
  j["max_pitch_slope_deg"] = to_deg(b.max_slope);
  j["search"] = {{"evaluations", b.evaluations}, {"message", b.summary.message},
                 {"seed", spec.build.seed}};
  r.text = fmt::format(
      "{}: pose error {:.2f} mm (minimax, 1 mm/°): position ≤ {:.2f} mm, angle ≤ {:.2f}°\n"
      "  A = ({:.2f}, {:.2f}) mm, L1 = {:.2f} mm, L2 = {:.2f} mm, I in [{:.3f}, {:.3f}], |ν| ≤ {:.1f}°, gearbox {:.1f} mm "
      "({} evaluations)\n",
      given ? "given design" : "buildable synthesis", to_mm(b.objective), to_mm(b.max_position_error),
      to_deg(b.max_angle_error), to_mm(b.design.A.x()), to_mm(b.design.A.y()), to_mm(b.design.L1), to_mm(b.design.L2),
      b.ratio_min, b.ratio_max, to_deg(b.max_slope), to_mm(b.gearbox_radius), b.evaluations);
  // The hardest poses.
  std::vector<std::size_t> order(b.residuals.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto err = [&](std::size_t i) {
    return std::max(b.residuals[i].position_error, spec.build.angle_weight * std::abs(b.residuals[i].angle_error));
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return err(a) > err(c); });
  std::string hard;
  for (std::size_t k = 0; k < std::min<std::size_t>(4, order.size()); ++k)
    hard += fmt::format("{}{} ({:.1f} mm, {:.1f}°)", k ? ", " : "", pose_name(order[k]), to_mm(b.residuals[order[k]].position_error),
                        to_deg(b.residuals[order[k]].angle_error));
  r.text += "  hardest poses: " + hard + "\n";
  j["hardest_poses"] = hard;
  // Which requirements were constraints of the search, and what they cost in pose error.
  std::string enforced;
  for (unsigned i = 0; i < kRequirementCount; ++i)
    if ((spec.req.enforce >> i) & 1u) enforced += (enforced.empty() ? "" : ", ") + requirement_names()[i];
  j["requirements_enforced"] = nlohmann::json::array();
  for (unsigned i = 0; i < kRequirementCount; ++i)
    if ((spec.req.enforce >> i) & 1u) j["requirements_enforced"].push_back(requirement_names()[i]);
  if (!enforced.empty())
    r.text += "  requirements enforced in the search (margin 0.25° / 0.3 mm): " + enforced + "\n";
  if (unconstrained) {
    const double price = b.objective - unconstrained->objective;
    j["price"] = {{"objective_without_requirements_mm", to_mm(unconstrained->objective)},
                  {"max_position_error_without_mm", to_mm(unconstrained->max_position_error)},
                  {"max_angle_error_without_deg", to_deg(unconstrained->max_angle_error)},
                  {"price_mm", to_mm(price)}};
    r.text += fmt::format("  price of the requirements: pose error {:.2f} mm with them, {:.2f} mm without (same search): "
                          "{:+.2f} mm\n",
                          to_mm(b.objective), to_mm(unconstrained->objective), to_mm(price));
    r.section.paragraph(fmt::format(
        "The trade-off: meeting the requirements of §1.2.1 costs {:.2f} mm of minimax pose error ({:.2f} mm against "
        "{:.2f} mm for the same search without them). The poses of Table 2 and the requirements cannot both be met by a "
        "buildable train; the designer chooses which to trust.",
        to_mm(price), to_mm(b.objective), to_mm(unconstrained->objective)));
  }
  r.section.headline({{"pose error (minimax)", fmt::format("{:.2f} mm", to_mm(b.objective))},
                      {"max position / angle error", fmt::format("{:.2f} mm / {:.2f}°", to_mm(b.max_position_error),
                                                                 to_deg(b.max_angle_error))},
                      {"gearbox radius", fmt::format("{:.1f} mm", to_mm(b.gearbox_radius))},
                      {"yardsticks (notes)", "lower bound 12.98 mm; best known constrained design 17.1 mm"}});
  residual_output(spec, b, r, j);
  bool pass = false;
  simulate_and_write(spec, b.design, b.fourier, inv, r, j, pass);
  r.section.paragraph(r.text);
  // Buildable: every gear-train constraint holds (closure, ratio bounds, slope, gearbox, path depth);
  // the Table 4 requirements are reported separately and also decide the exit code.
  bool gears_ok = feasible;
  for (const auto& c : j["requirements"])
    if (c.value("id", std::string()).find("planetary.gear") == 0 || c.value("id", std::string()) == "planetary.planet_closure" ||
        c.value("id", std::string()).find("planetary.ratio") == 0 || c.value("id", std::string()) == "planetary.pitch_slope" ||
        c.value("id", std::string()) == "planetary.path_depth" || c.value("id", std::string()) == "planetary.gearbox_radius")
      gears_ok = gears_ok && c.value("pass", false);
  const bool buildable = gears_ok;
  j["buildable"] = buildable;
  j["requirements_pass"] = pass;
  r.text += buildable ? "buildable: every gear-train constraint holds (closure, ratio, slope, gearbox, path depth)\n"
                      : "NOT buildable: a gear-train constraint fails (see the checks)\n";
  if (!pass) r.text += "the design misses some of seed 002's requirements (§1.2.1): see the requirement table\n";
  bool enforced_fail = false;  // an enforced requirement fails (the requirement table marks those)
  for (const auto& c : j["requirements"])
    enforced_fail = enforced_fail || (!c.value("pass", true) &&
                                      c.value("note", std::string()).find("enforced in the search") != std::string::npos);
  if (enforced_fail && !given)
    r.text += "no design the search found meets every enforced requirement with these poses and bounds: relax a bound, "
              "enforce fewer (enforce_only), or cap the pose error differently\n";
  r.json = j;
  if (inv.write_files) {
    io::OutputDir out(inv.out_dir, {.bom = inv.bom});
    Table rt({"pose", "alpha_deg", "position_error_mm", "angle_error_deg"});
    for (std::size_t i = 0; i < b.residuals.size(); ++i)
      rt.add_row({pose_name(i), to_deg(b.residuals[i].alpha), to_mm(b.residuals[i].position_error),
                  to_deg(b.residuals[i].angle_error)});
    out.write_csv("residuals.csv", rt);
    out.write_text("design.toml", design_toml(spec, b.design, b.fourier));
    for (const auto& f : out.files()) r.files.push_back(f);
  }
  r.exit_code = buildable && pass ? 0 : 3;
  write_standard_files(inv, given ? "planetary simulate" : "planetary synth", st, r, seconds_since(t0));
  return r;
}

VerbResult run_synth(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  PlanetarySpec spec = parse_spec(st, inv);
  if (spec.has_design) st.root().section("design").problem("L1_mm", "synth designs; give a [design] to `simulate` instead");
  st.finish();
  if (spec.method == "paper") return run_paper(spec, st, inv, t0);
  return run_buildable(spec, st, inv, t0, false);
}

VerbResult run_simulate(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  PlanetarySpec spec = parse_spec(st, inv);
  st.finish();
  return run_buildable(spec, st, inv, t0, spec.has_design);
}

}  // namespace

Capability make_planetary_capability() {
  Capability c;
  c.name = "planetary";
  c.help = "Noncircular-gear planetary planting mechanism (seed 002): key poses -> 2R synthesis, buildable gear train, "
           "simulation, Table 4 metrics";
  c.report_title = "Seed 002: the noncircular-gear planetary planting mechanism";
  std::vector<Flag> common = {
      option_flag("poses", "key poses as CSV with columns x_mm,y_mm,angle_deg (instead of the study's [poses])", "CSV"),
      key_flag("buildable.harmonics", "harmonics K of the ratio's log-Fourier series"),
      key_flag("buildable.ratio_min", "lower bound of the total ratio I"),
      key_flag("buildable.ratio_max", "upper bound of the total ratio I"),
      key_flag("buildable.position_cap_mm", "largest position error allowed (trade against angle)"),
      key_flag("buildable.angle_cap_deg", "largest clamp-angle error allowed (trade against position)"),
      key_flag("buildable.angle_weight_mm_per_deg", "weight of angle error in the minimax objective"),
      key_flag("buildable.starts", "independent DE starts of the buildable search"),
      key_flag("buildable.generations", "DE generations per start"),
      switch_flag("requirements.enforce", "make every seed 002 requirement (§1.2.1) a constraint of the buildable search"),
      key_flag("gears.split", "ratio split of eq. (10): closing (k_s = mean(I^-1/2), default) | legacy_ks1 (the paper's "
                              "k_s = 1, does not close)")};
  std::vector<Flag> synth = common;
  synth.insert(synth.begin(), key_flag("synthesis.method", "paper | buildable (default)"));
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

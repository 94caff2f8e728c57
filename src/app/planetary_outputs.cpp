// The simulation of a planetary design and every file written from it: trajectory, ratio and pitch
// curves (CSV with units, XYZ, DXF R12), the Table 4 metrics and requirement table, the tolerance
// Monte Carlo, the figures (seed 002, Fig. 5–13) and the report section.
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "planetary_study.hpp"
#include "tdk/core/units.hpp"
#include "tdk/io/dxf.hpp"
#include "tdk/io/output.hpp"
#include "tdk/plot/figure.hpp"

namespace tdk::app::planetary_detail {

using namespace tdk::planetary;
using units::to_deg;
using units::to_mm;

namespace {
std::vector<double> scaled(const std::vector<double>& v, double f) {
  std::vector<double> o(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) o[i] = v[i] * f;
  return o;
}
std::vector<double> closed(std::vector<double> v) {
  if (!v.empty()) v.push_back(v.front());
  return v;
}

// The clamp drawn as a short segment at a pose (length 25 mm along the clamp angle).
void draw_clamp(plot::Figure& f, const Pose& p, const std::string& color, const std::string& label) {
  const double L = 0.025;
  plot::Style s;
  s.color = color;
  s.width = 2.2;
  f.line({to_mm(p.x), to_mm(p.x + L * std::cos(p.phi))}, {to_mm(p.y), to_mm(p.y + L * std::sin(p.phi))}, label, s);
}

plot::Figure trajectory_figure(const PlanetarySpec& spec, const TrainDesign& d, const Trajectory& t,
                               const std::vector<PoseResidual>& res) {
  plot::Figure f;
  f.title = "Static trajectory of the clamp point, key poses and clamp";
  f.xlabel = "x (mm)";
  f.ylabel = "y (mm)";
  f.equal_aspect = true;
  f.width = 620;
  f.height = 620;
  f.legend = plot::LegendPos::kOutsideRight;
  f.width = 820;
  plot::Style path;
  path.color = "#000000";
  path.width = 1.4;
  f.line(closed(scaled(t.x, 1e3)), closed(scaled(t.y, 1e3)), "static path (through the gears)", path);
  plot::Style tgt;
  tgt.color = "#d55e00";
  tgt.marker = "o";
  tgt.marker_size = 4;
  std::vector<double> px, py;
  for (const auto& p : spec.poses) {
    px.push_back(to_mm(p.x));
    py.push_back(to_mm(p.y));
  }
  f.scatter(px, py, "key poses (target)", tgt);
  for (std::size_t i = 0; i < spec.poses.size(); ++i) {
    draw_clamp(f, spec.poses[i], "#d55e00", i == 0 ? "clamp, target" : "");
    if (i < res.size()) draw_clamp(f, res[i].reached, "#0072b2", i == 0 ? "clamp, design" : "");
    f.annotate(to_mm(spec.poses[i].x) + 4, to_mm(spec.poses[i].y) + 4, pose_name(i));
  }
  plot::Style piv;
  piv.color = "#009e73";
  piv.marker = "s";
  f.scatter({to_mm(d.A.x())}, {to_mm(d.A.y())}, "carrier centre A", piv);
  plot::Style cen;
  cen.color = "#009e73";
  cen.dash = "4 3";
  cen.width = 1.0;
  f.line(closed(scaled(t.bx, 1e3)), closed(scaled(t.by, 1e3)), "planet centre", cen);
  if (spec.planting.tray_edge) {  // the seedling box: its face from the lower edge, 120 mm drawn
    const Vec2 e = *spec.planting.tray_edge;
    const double a = spec.planting.tray_angle, L = 0.12, b = 0.03;
    plot::Style tr;
    tr.color = "#cc79a7";
    tr.width = 2.0;
    f.line({to_mm(e.x() + L * std::cos(a)), to_mm(e.x()), to_mm(e.x() + b * std::sin(a))},
           {to_mm(e.y() + L * std::sin(a)), to_mm(e.y()), to_mm(e.y() - b * std::cos(a))}, "seedling box face, lower edge",
           tr);
  }
  return f;
}
}  // namespace

void simulate_and_write(const PlanetarySpec& spec, const TrainDesign& d, const std::vector<double>& fourier,
                        const Invocation& inv, VerbResult& r, nlohmann::json& j, bool& pass) {
  // 1. Gears (eq. (10)–(14)) and the motion through them.
  // [gears] split = "legacy_ks1" builds the paper's k_s = 1 (a named option: gear 2 does not close).
  const TrainGears g = build_gears(d, spec.legacy_ks1 ? 1.0 : 0.0);
  const Trajectory t = trajectory_from_gears(d, g, spec.planting.omega);
  const BuildableResult ev = evaluate_design(spec.poses, d, fourier, spec.build);
  TrainDesign dd = d;
  dd.pose_alpha = ev.design.pose_alpha;
  const Metrics m = compute_metrics(dd, g, t, spec.planting);
  CheckList checks = requirement_checks(m, spec.req);
  // Gear checks: closure, ratio bounds, slope, cutting.
  const double close2 = g.stage1.driven.turn - 2 * std::numbers::pi, close4 = g.stage2.driven.turn - 2 * std::numbers::pi;
  checks.add(make_check("planetary.gear2_closure", "gear 2 turns once per carrier turn (error)", "deg", to_deg(close2),
                        -1e-6, 1e-6,
                        spec.legacy_ks1
                            ? fmt::format("k_s = 1 (the paper's split, [gears] split = \"legacy_ks1\"): gear 2 turns "
                                          "{:.4f}° per carrier turn, not 360°: the train does not close",
                                          to_deg(g.stage1.driven.turn))
                            : fmt::format("k_s = {:.6f} = mean(I^−1/2); k_s = 1 would give {:.2f}°", g.ks,
                                          to_deg(g.gear2_turn_ks1))));
  checks.add(make_check("planetary.planet_closure", "planet turns once relative to the carrier (error)", "deg",
                        to_deg(close4), -1e-6, 1e-6, "stage 2 integrated over gear 3's own angle"));
  checks.add(make_check("planetary.ratio_min", "smallest total ratio I", "", ev.ratio_min, spec.build.ratio_min,
                        std::numeric_limits<double>::infinity()));
  checks.add(make_check("planetary.ratio_max", "largest total ratio I", "", ev.ratio_max, 0.0, spec.build.ratio_max));
  checks.add(make_check("planetary.pitch_slope", "largest pitch-curve slope |ν| (4 curves)", "deg", to_deg(ev.max_slope), 0.0,
                        to_deg(spec.build.max_slope), "tan ν = r′/r; the pressure angle varies by ν"));
  checks.add(make_check("planetary.path_depth", "path below the lowest pose", "mm",
                        to_mm(std::max(0.0, [&] {
                          double lo = 1e9;
                          for (const auto& p : spec.poses) lo = std::min(lo, p.y);
                          return lo - m.lowest_y;
                        }())),
                        0.0, to_mm(spec.build.max_below_lowest)));
  nlohmann::json cut = nlohmann::json::array();
  std::string cut_text;
  const char* names[4] = {"sun 1", "gear 2", "gear 3", "planet 4"};
  const gears::PitchCurve* curves[4] = {&g.stage1.driver, &g.stage1.driven, &g.stage2.driver, &g.stage2.driven};
  for (int k = 0; k < 4; ++k) {
    const auto c = gears::cutting_check(*curves[k], spec.module, spec.pressure_angle);
    cut.push_back({{"gear", names[k]}, {"teeth", c.teeth}, {"perimeter_mm", to_mm(curves[k]->perimeter())},
                   {"min_convex_radius_mm", to_mm(c.min_convex_radius)}, {"undercut_limit_mm", to_mm(c.undercut_limit)},
                   {"undercut", c.undercut}, {"concave_parts", c.concave_ranges.size()},
                   {"min_concave_radius_mm", to_mm(c.min_concave_radius)}});
    cut_text += fmt::format("{}{} z = {}{}{}", k ? ", " : "", names[k], c.teeth,
                            c.undercut ? fmt::format(" (undercut: ρ_min {:.1f} < {:.1f} mm)", to_mm(c.min_convex_radius),
                                                     to_mm(c.undercut_limit))
                                       : "",
                            c.concave_ranges.empty() ? "" : fmt::format(" [{} concave part(s)]", c.concave_ranges.size()));
  }
  // Tooth checks (tdk gear): a buildable train needs teeth that exist, mesh and can be made.
  std::string teeth_text;
  try {
    const gear_detail::TrainTeeth teeth = gear_detail::train_teeth(g, spec.teeth);
    for (const auto& c : teeth.checks.to_checks().checks) checks.add(c);
    teeth_text = teeth.text;
    j["teeth"] = teeth.json;
  } catch (const RuntimeError& e) {
    checks.add(make_check("teeth.generation", "teeth can be cut on the four gears", "", 0.0, 1.0, 1.0, e.what()));
    teeth_text = fmt::format("teeth: cannot be cut: {}\n", e.what());
  }
  const ToleranceResult tr = tolerance_study(dd, g, t, spec.planting, spec.tol);
  pass = checks.all_pass();
  std::string failing;
  for (const auto& c : checks.checks)
    if (!c.pass)
      failing += fmt::format("  - {}: {:.2f} {} against {} {} (off by {:.2f} {})\n", c.name, c.value, c.unit,
                             c.bound_text(), c.unit, -c.margin, c.unit);

  // 2. JSON.
  auto spread = [](const Spread& s, double f) {
    return nlohmann::json{{"mean", s.mean * f}, {"std", s.std * f}, {"min", s.min * f}, {"max", s.max * f}};
  };
  j["metrics"] = {{"picking_angle_deg", to_deg(m.picking_angle)},   {"pushing_angle_deg", to_deg(m.pushing_angle)},
                  {"angle_difference_deg", to_deg(m.angle_difference)}, {"picking_depth_mm", to_mm(m.picking_depth)},
                  {"gearbox_radius_mm", to_mm(m.gearbox_radius)},   {"surface_y_mm", to_mm(m.surface_y)},
                  {"lowest_y_mm", to_mm(m.lowest_y)},               {"planting_depth_mm", to_mm(m.planting_depth)},
                  {"hole_width_mm", to_mm(m.hole_width)},           {"quick_return_K", m.quick_return},
                  {"peak_down_speed_m_per_s", m.peak_down_speed},   {"speed_at_lowest_m_per_s", m.speed_at_lowest},
                  {"spacing_mm", to_mm(m.spacing)},                 {"uprightness_deg", to_deg(m.uprightness)},
                  {"tray_clearance_mm", to_mm(m.tray_clearance)}};
  j["requirements"] = checks.to_json();
  j["gears"] = {{"k_s", g.ks}, {"split", spec.legacy_ks1 ? "legacy_ks1" : "closing"},
                {"closes", std::abs(to_deg(close2)) <= 1e-6 && std::abs(to_deg(close4)) <= 1e-6},
                {"gear2_turn_deg", to_deg(g.stage1.driven.turn)}, {"planet_turn_deg", to_deg(g.stage2.driven.turn)},
                {"gear2_turn_with_ks1_deg", to_deg(g.gear2_turn_ks1)}, {"a12_mm", to_mm(d.a12)},
                {"a34_mm", to_mm(d.stage2_distance())}, {"cutting", cut}};
  j["tolerance"] = {{"runs", tr.runs},
                    {"backlash_mm", to_mm(spec.tol.backlash)},
                    {"center_distance_error_mm", to_mm(spec.tol.center_distance_error)},
                    {"planting_depth_mm", spread(tr.planting_depth, 1e3)},
                    {"hole_width_mm", spread(tr.hole_width, 1e3)},
                    {"pushing_angle_deg", spread(tr.pushing_angle, 180 / std::numbers::pi)},
                    {"picking_angle_deg", spread(tr.picking_angle, 180 / std::numbers::pi)},
                    {"uprightness_deg", spread(tr.uprightness, 180 / std::numbers::pi)},
                    {"pressure_angle_deg", to_deg(spec.tol.pressure_angle)},
                    {"arm_mass_kg", spec.tol.arm_mass},
                    {"planet_gap_deg", to_deg(tr.nominal_gap)},
                    {"flank_changes", tr.load.change_alpha.size()},
                    {"flank_change_carrier_deg", scaled(tr.load.change_alpha, 180 / std::numbers::pi)}};

  // 3. Text and report.
  r.text += fmt::format(
      "metrics: picking {:.2f}°, pushing {:.2f}°, difference {:.2f}°, picking depth {:.1f} mm, gearbox {:.1f} mm,\n"
      "         planting depth {:.2f} mm, hole width {:.2f} mm, K = {:.2f}, peak downward speed {:.2f} m/s\n"
      "           uprightness {:.1f}°, clamp clear of the seedling box by {:.1f} mm\n"
      "requirements and gear checks: {} of {} pass\n",
      to_deg(m.picking_angle), to_deg(m.pushing_angle), to_deg(m.angle_difference), to_mm(m.picking_depth),
      to_mm(m.gearbox_radius), to_mm(m.planting_depth), to_mm(m.hole_width), m.quick_return, m.peak_down_speed,
      to_deg(m.uprightness), to_mm(m.tray_clearance), checks.checks.size() - checks.failures(), checks.checks.size());
  if (!failing.empty()) r.text += "failing:\n" + failing;
  if (spec.legacy_ks1)
    r.text += fmt::format("k_s = 1 (the paper's split): gear 2 turns {:.3f}°, the planet {:.3f}° per carrier turn: the "
                          "gears do NOT close (tdk's default k_s = mean(I^−1/2) = {:.6f} does)\n",
                          to_deg(g.stage1.driven.turn), to_deg(g.stage2.driven.turn), g.gear2_turn_ks1 / (2 * std::numbers::pi));
  r.text += fmt::format("gear cutting at module {:.2f} mm, pressure angle {:.0f}°: {}\n", to_mm(spec.module),
                        to_deg(spec.pressure_angle), cut_text);
  r.text += teeth_text;
  r.section.checks(checks, "Requirements (seed 002, §1.2.1 and Table 4) and gear checks");
  Table tol({"metric", "unit", "mean", "std", "min", "max"});
  auto tolrow = [&](const char* name, const char* unit, const Spread& s, double f) {
    tol.add_row({std::string(name), std::string(unit), s.mean * f, s.std * f, s.min * f, s.max * f});
  };
  tolrow("planting depth", "mm", tr.planting_depth, 1e3);
  tolrow("hole width", "mm", tr.hole_width, 1e3);
  tolrow("pushing angle", "deg", tr.pushing_angle, 180 / std::numbers::pi);
  tolrow("picking angle", "deg", tr.picking_angle, 180 / std::numbers::pi);
  tolrow("uprightness", "deg", tr.uprightness, 180 / std::numbers::pi);
  std::string changes;
  for (double a : tr.load.change_alpha) changes += fmt::format("{}{:.0f}°", changes.empty() ? "" : ", ", to_deg(a));
  const std::string flank_text =
      tr.load.change_alpha.empty()
          ? fmt::format("the planet's load stays on the {} flank all cycle", tr.load.flank[0] > 0 ? "drive" : "coast")
          : fmt::format("the planet's load changes flank {} times per cycle (carrier at {}), and the arm crosses a "
                        "{:.3f}° gap each time ({:.2f} mm at the clamp)",
                        tr.load.change_alpha.size(), changes, to_deg(tr.nominal_gap), to_mm(tr.nominal_gap * dd.L2));
  r.text += fmt::format("tolerances ({} runs, backlash {:.3g} mm, centre distances ±{:.3g} mm): {}; planting depth "
                        "{:.2f} ± {:.2f} mm, uprightness {:.2f}° … {:.2f}°\n",
                        tr.runs, to_mm(spec.tol.backlash), to_mm(spec.tol.center_distance_error), flank_text,
                        to_mm(tr.planting_depth.mean), to_mm(tr.planting_depth.std), to_deg(tr.uprightness.min),
                        to_deg(tr.uprightness.max));
  r.section.table(tol, fmt::format("Tolerance Monte Carlo: {} runs, backlash {:.3g} mm per mesh, centre distances ±{:.3g} mm; "
                                   "{}",
                                   tr.runs, to_mm(spec.tol.backlash), to_mm(spec.tol.center_distance_error), flank_text));

  // 4. Figures.
  const std::vector<double> adeg = scaled(t.alpha, 180 / std::numbers::pi);
  const plot::Figure ftraj = trajectory_figure(spec, dd, t, ev.residuals);
  plot::Figure fdyn;
  fdyn.title = fmt::format("Dynamic trajectory at {:.2f} m/s, {:.0f} plants/min", spec.planting.forward_speed,
                           spec.planting.omega / (2 * std::numbers::pi) * 60 * 2);
  fdyn.xlabel = "x (mm)";
  fdyn.ylabel = "y (mm)";
  fdyn.equal_aspect = true;
  fdyn.width = 820;
  const auto xd = dynamic_x(t, spec.planting.forward_speed);
  fdyn.line(scaled(xd, 1e3), scaled(t.y, 1e3), "clamp point, one cycle");
  fdyn.hline(to_mm(m.surface_y), "soil surface");
  plot::Figure fratio;
  fratio.title = "Transmission ratios over one carrier turn";
  fratio.xlabel = "carrier angle α (deg)";
  fratio.ylabel = "ratio";
  fratio.line(adeg, g.I, "total I = dα/dψ");
  fratio.line(adeg, g.i12, "stage 1, i12 = k_s√I");
  {
    std::vector<double> i34(g.I.size());
    for (std::size_t k = 0; k < i34.size(); ++k) i34[k] = g.I[k] / g.i12[k];
    fratio.line(adeg, i34, "stage 2, i34 = I/i12");
  }
  fratio.hline(spec.build.ratio_min, "bounds");
  fratio.hline(spec.build.ratio_max);
  auto pitch_fig = [&](const gears::PitchPair& p, const char* n1, const char* n2, const char* title) {
    plot::Figure f;
    f.title = title;
    f.xlabel = "x (mm)";
    f.ylabel = "y (mm)";
    f.equal_aspect = true;
    std::vector<double> x1, y1, x2, y2;
    p.driver.points(x1, y1);
    p.driven.points(x2, y2);
    for (double& v : x2) v = p.center_distance - v;  // the driven gear faces the driver at its angle 0
    f.line(closed(scaled(x1, 1e3)), closed(scaled(y1, 1e3)), n1);
    f.line(closed(scaled(x2, 1e3)), closed(scaled(y2, 1e3)), n2);
    return f;
  };
  const plot::Figure fp1 = pitch_fig(g.stage1, "sun 1 (fixed)", "gear 2", "Stage 1 pitch curves in mesh at α = 0");
  const plot::Figure fp2 = pitch_fig(g.stage2, "gear 3", "planet 4", "Stage 2 pitch curves in mesh at α = 0");
  plot::Figure fvel;
  fvel.title = "Clamp-point velocity (static frame)";
  fvel.xlabel = "time (s)";
  fvel.ylabel = "velocity (m/s)";
  const auto ts = scaled(t.alpha, 1.0 / t.omega);
  fvel.line(ts, t.vx, "v_x");
  fvel.line(ts, t.vy, "v_y");
  plot::Figure facc;
  facc.title = "Clamp-point acceleration";
  facc.xlabel = "time (s)";
  facc.ylabel = "acceleration (m/s²)";
  facc.line(ts, t.ax, "a_x");
  facc.line(ts, t.ay, "a_y");
  plot::Figure farm;
  farm.title = "Arm angular velocity and acceleration (absolute)";
  farm.xlabel = "time (s)";
  farm.ylabel = "ω (rad/s), ε/10 (rad/s²)";
  farm.line(ts, t.arm_omega, "ω");
  farm.line(ts, scaled(t.arm_alpha, 0.1), "ε / 10");
  plot::Figure fload;
  fload.title = "Arm torque about the planet centre, and the loaded flank";
  fload.width = 820;
  fload.xlabel = "carrier angle α (deg)";
  fload.ylabel = "torque (N·m)";
  fload.line(adeg, tr.load.torque, fmt::format("arm {:.2f} kg: inertia + gravity", spec.tol.arm_mass));
  {
    std::vector<double> drive(tr.load.torque.size());
    const double tmax = *std::max_element(tr.load.torque.begin(), tr.load.torque.end());
    const double tmin = *std::min_element(tr.load.torque.begin(), tr.load.torque.end());
    const double amp = 0.5 * std::max(std::abs(tmax), std::abs(tmin));
    for (std::size_t k = 0; k < drive.size(); ++k) drive[k] = amp * tr.load.flank[k];
    fload.line(adeg, drive, "flank: + drive (planet lags), − coast (leads)");
  }
  fload.hline(0.0);
  r.section.figure(ftraj.svg(), "Static trajectory through the gears, key poses (orange) and the clamp at each pose "
                                "(orange: target, blue: design)");
  r.section.figure(fdyn.svg(), "Dynamic trajectory and the soil surface used for the planting depth and hole width");
  r.section.figure(fratio.svg(), "Total ratio and its split (eq. (9), (10))");
  r.section.figure(fp1.svg(), "Stage-1 pitch curves (eq. (11)–(14))");
  r.section.figure(fp2.svg(), "Stage-2 pitch curves");
  r.section.figure(fvel.svg(), "Clamp-point velocity (seed 002, Fig. 13 b)");
  r.section.figure(fload.svg(), "Backlash: where the planet's load changes tooth flank (the tolerance study's model)");

  // 5. Files.
  if (!inv.write_files) return;
  io::OutputDir out(inv.out_dir, {.bom = inv.bom});
  Table tt = Table::from_columns(
      {"alpha_deg", "t_s", "x_mm", "y_mm", "x_dynamic_mm", "angle_deg", "psi_deg", "vx_m_per_s", "vy_m_per_s",
       "ax_m_per_s2", "ay_m_per_s2", "arm_omega_rad_per_s", "arm_alpha_rad_per_s2"},
      {adeg, ts, scaled(t.x, 1e3), scaled(t.y, 1e3), scaled(xd, 1e3), scaled(t.phi, 180 / std::numbers::pi),
       scaled(t.psi, 180 / std::numbers::pi), t.vx, t.vy, t.ax, t.ay, t.arm_omega, t.arm_alpha});
  out.write_csv("trajectory.csv", tt);
  {
    std::vector<double> i34(g.I.size());
    for (std::size_t k = 0; k < i34.size(); ++k) i34[k] = g.I[k] / g.i12[k];
    out.write_csv("ratio.csv", Table::from_columns({"alpha_deg", "I", "i12", "i34"}, {adeg, g.I, g.i12, i34}));
  }
  io::DxfWriter dxf;
  const char* layer[4] = {"SUN1", "GEAR2", "GEAR3", "PLANET4"};
  const char* stem[4] = {"pitch_sun1", "pitch_gear2", "pitch_gear3", "pitch_planet4"};
  for (int k = 0; k < 4; ++k) {
    std::vector<double> x, y;
    curves[k]->points(x, y);
    // Each gear in its own body frame, laid side by side along x in the drawing.
    std::vector<double> xs = x;
    for (double& v : xs) v += 0.1 * k;
    dxf.layer(layer[k], k + 1).polyline(layer[k], xs, y, true);
    dxf.circle(layer[k], 0.1 * k, 0.0, 0.001);
    out.write_text(std::string(stem[k]) + ".xyz", io::xyz_text(x, y, {}, true));
    out.write_csv(std::string(stem[k]) + ".csv",
                  Table::from_columns({"theta_deg", "r_mm", "x_mm", "y_mm", "slope_deg"},
                                      {scaled(curves[k]->theta, 180 / std::numbers::pi), scaled(curves[k]->r, 1e3),
                                       scaled(x, 1e3), scaled(y, 1e3),
                                       scaled(curves[k]->slope_angle(), 180 / std::numbers::pi)}));
  }
  out.write_text("pitch_curves.dxf", dxf.str());
  out.write_csv("requirements.csv", checks.to_table());
  out.write_svg("trajectory.svg", ftraj.svg(), inv.png);
  out.write_svg("dynamic_trajectory.svg", fdyn.svg(), inv.png);
  out.write_svg("ratio.svg", fratio.svg(), inv.png);
  out.write_svg("pitch_stage1.svg", fp1.svg(), inv.png);
  out.write_svg("pitch_stage2.svg", fp2.svg(), inv.png);
  out.write_svg("velocity.svg", fvel.svg(), inv.png);
  out.write_svg("acceleration.svg", facc.svg(), inv.png);
  out.write_svg("arm_rotation.svg", farm.svg(), inv.png);
  out.write_svg("flank_load.svg", fload.svg(), inv.png);
  {
    std::vector<double> flank(tr.load.flank.begin(), tr.load.flank.end());
    out.write_csv("flank_load.csv", Table::from_columns({"alpha_deg", "arm_torque_N_m", "flank"},
                                                        {adeg, tr.load.torque, flank}));
  }
  for (const auto& f : out.files()) r.files.push_back(f);
}

}  // namespace tdk::app::planetary_detail

// The figures of a planetary study: the paper method's chain and angles, a design's paths, ratios,
// pitch curves and loads.
#include "tdk/planetary/figures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "tdk/core/units.hpp"

namespace tdk::planetary {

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
constexpr double kDeg = 180 / std::numbers::pi;
std::vector<double> degrees(const std::vector<double>& v) {
  std::vector<double> o(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) o[i] = to_deg(v[i]);
  return o;
}

plot::Figure xy_figure(std::string title) {
  plot::Figure f;
  f.title = std::move(title);
  f.xlabel = "x (mm)";
  f.ylabel = "y (mm)";
  f.equal_aspect = true;
  return f;
}

// The clamp drawn as a short segment at a pose (length 25 mm along the clamp angle).
void draw_clamp(plot::Figure& f, const Pose& p, const std::string& color, const std::string& label) {
  const double L = 0.025;
  plot::Style s;
  s.color = color;
  s.width = 2.2;
  f.line({to_mm(p.x), to_mm(p.x + L * std::cos(p.phi))}, {to_mm(p.y), to_mm(p.y + L * std::sin(p.phi))}, label, s);
}

// The key poses as orange markers.
void pose_markers(plot::Figure& f, const std::vector<Pose>& q, double marker_size, const char* label) {
  std::vector<double> x, y;
  for (const auto& p : q) {
    x.push_back(to_mm(p.x));
    y.push_back(to_mm(p.y));
  }
  plot::Style s;
  s.color = "#d55e00";
  s.marker = "o";
  if (marker_size > 0) s.marker_size = marker_size;
  f.scatter(x, y, label, s);
}

// The seedling box: its face from the lower edge, 120 mm drawn.
void draw_tray(plot::Figure& f, const PlantingSpec& p) {
  if (!p.tray_edge) return;
  const Vec2 e = *p.tray_edge;
  const double a = p.tray_angle, L = 0.12, b = 0.03;
  plot::Style tr;
  tr.color = "#cc79a7";
  tr.width = 2.0;
  f.line({to_mm(e.x() + L * std::cos(a)), to_mm(e.x()), to_mm(e.x() + b * std::sin(a))},
         {to_mm(e.y() + L * std::sin(a)), to_mm(e.y()), to_mm(e.y() - b * std::cos(a))},
         "seedling box face, lower edge", tr);
}

plot::Figure trajectory_figure(const StudySpec& s, const DesignRun& r) {
  const Trajectory& t = r.trajectory;
  plot::Figure f = xy_figure("Static trajectory of the clamp point, key poses and clamp");
  f.legend = plot::LegendPos::kOutsideRight;
  f.width = 820;
  f.height = 620;
  plot::Style path;
  path.color = "#000000";
  path.width = 1.4;
  f.line(closed(scaled(t.x, 1e3)), closed(scaled(t.y, 1e3)), "static path (through the gears)", path);
  pose_markers(f, s.poses, 4, "key poses (target)");
  const auto& res = r.evaluation.residuals;
  for (std::size_t i = 0; i < s.poses.size(); ++i) {
    draw_clamp(f, s.poses[i], "#d55e00", i == 0 ? "clamp, target" : "");
    if (i < res.size()) draw_clamp(f, res[i].reached, "#0072b2", i == 0 ? "clamp, design" : "");
    f.annotate(to_mm(s.poses[i].x), to_mm(s.poses[i].y), pose_name(i));
  }
  plot::Style piv;
  piv.color = "#009e73";
  piv.marker = "s";
  f.scatter({to_mm(r.design.A.x())}, {to_mm(r.design.A.y())}, "carrier centre A", piv);
  plot::Style cen;
  cen.color = "#009e73";
  cen.dash = "4 3";
  cen.width = 1.0;
  f.line(closed(scaled(t.bx, 1e3)), closed(scaled(t.by, 1e3)), "planet centre", cen);
  draw_tray(f, s.build.planting);
  return f;
}

plot::Figure pitch_figure(const gears::PitchPair& p, const char* n1, const char* n2, const char* title) {
  plot::Figure f = xy_figure(title);
  std::vector<double> x1, y1, x2, y2;
  p.driver.points(x1, y1);
  p.driven.points(x2, y2);
  for (double& v : x2) v = p.center_distance - v;  // the driven gear faces the driver at its angle 0
  f.line(closed(scaled(x1, 1e3)), closed(scaled(y1, 1e3)), n1);
  f.line(closed(scaled(x2, 1e3)), closed(scaled(y2, 1e3)), n2);
  return f;
}

plot::Figure time_figure(std::string title, std::string ylabel) {
  plot::Figure f;
  f.title = std::move(title);
  f.xlabel = "time (s)";
  f.ylabel = std::move(ylabel);
  return f;
}

plot::Figure flank_figure(const StudySpec& s, const DesignRun& r, const std::vector<double>& adeg) {
  const FlankLoad& load = r.tolerance.load;
  plot::Figure f;
  f.title = "Arm torque about the planet centre, and the loaded flank";
  f.width = 820;
  f.xlabel = "carrier angle α (deg)";
  f.ylabel = "torque (N·m)";
  f.line(adeg, load.torque, fmt::format("arm {:.2f} kg: inertia + gravity", s.tolerance.arm_mass));
  // The flank indicator is dimensionless: it has its own axis on the right.
  f.y2label = "loaded flank (+1 drive, −1 coast)";
  f.y2min = -1.3;
  f.y2max = 1.3;
  f.line_right(adeg, std::vector<double>(load.flank.begin(), load.flank.end()),
               "flank: + drive (planet lags), − coast (leads)");
  f.hline(0.0);
  return f;
}
}  // namespace

std::vector<double> stage2_ratio(const TrainGears& g) {
  std::vector<double> i34(g.I.size());
  for (std::size_t k = 0; k < i34.size(); ++k) i34[k] = g.I[k] / g.i12[k];
  return i34;
}

plot::Figure chain_figure(const std::vector<Pose>& q, const ChainSummary& c) {
  plot::Figure f = xy_figure("Paper method: 2R chain at the key poses (eq. (5) optimum)");
  f.width = 720;
  f.height = 620;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Vec2 B = moving_pivot(q, c.B1, i);
    plot::Style s;
    s.color = "#999999";
    s.width = 1.0;
    f.line({to_mm(c.A.x()), to_mm(B.x()), to_mm(q[i].x)}, {to_mm(c.A.y()), to_mm(B.y()), to_mm(q[i].y)},
           i == 0 ? "chain A–B_i–q_i" : "", s);
    f.annotate(to_mm(q[i].x), to_mm(q[i].y), pose_name(i));
  }
  pose_markers(f, q, 0, "key poses");
  std::vector<double> cx, cy, cx2, cy2;
  for (int k = 0; k <= 360; ++k) {
    const double a = 2 * std::numbers::pi * k / 360;
    cx.push_back(to_mm(c.A.x() + (c.L11 + c.L2) * std::cos(a)));
    cy.push_back(to_mm(c.A.y() + (c.L11 + c.L2) * std::sin(a)));
    cx2.push_back(to_mm(c.A.x() + std::abs(c.L11 - c.L2) * std::cos(a)));
    cy2.push_back(to_mm(c.A.y() + std::abs(c.L11 - c.L2) * std::sin(a)));
  }
  plot::Style rs;
  rs.color = "#0072b2";
  rs.dash = "5 3";
  rs.width = 1.0;
  f.line(cx, cy, "reach L1 ± L2", rs);
  f.line(cx2, cy2, "", rs);
  return f;
}

plot::Figure relative_angle_figure(const RelativeAngles& ra, const SplineRatio& sr) {
  plot::Figure f;
  f.title = "Relative angle ψ (eq. (8)) against carrier rotation α";
  f.xlabel = "carrier rotation α (deg)";
  f.ylabel = "ψ (deg)";
  plot::Style sl;
  sl.color = "#0072b2";
  f.line(degrees(sr.alpha), degrees(sr.psi), "cubic spline in pose order", sl);
  plot::Style s;
  s.marker = "o";
  s.color = "#d55e00";
  s.width = 0.8;
  s.dash = "3 3";
  f.line(degrees(ra.alpha), degrees(ra.psi), "poses (q1 … q10, q1)", s);
  return f;
}

plot::Figure spline_ratio_figure(const SplineRatio& sr) {
  plot::Figure f;
  f.title = "Ratio I = dα/dψ along the spline (eq. (9))";
  f.xlabel = "carrier rotation α (deg)";
  f.ylabel = "I";
  f.ymin = -5;
  f.ymax = 5;
  std::vector<double> si;
  for (double v : sr.ratio) si.push_back(std::clamp(v, -5.0, 5.0));
  f.line(degrees(sr.alpha), si, "I (clipped to ±5)");
  f.hline(0.0, "I = 0");
  return f;
}

DesignFigures design_figures(const StudySpec& s, const DesignRun& r) {
  const Trajectory& t = r.trajectory;
  const TrainGears& g = r.gears;
  const PlantingSpec& pl = s.build.planting;
  const std::vector<double> adeg = scaled(t.alpha, kDeg), ts = scaled(t.alpha, 1.0 / t.omega);
  DesignFigures f;
  f.trajectory = trajectory_figure(s, r);
  f.dynamic = xy_figure(fmt::format("Dynamic trajectory at {:.2f} m/s, {:.0f} plants/min", pl.forward_speed,
                                    pl.omega / (2 * std::numbers::pi) * 60 * 2));
  f.dynamic.width = 820;
  f.dynamic.line(scaled(dynamic_x(t, pl.forward_speed), 1e3), scaled(t.y, 1e3), "clamp point, one cycle");
  f.dynamic.hline(to_mm(r.metrics.surface_y), "soil surface");
  f.ratio.title = "Transmission ratios over one carrier turn";
  f.ratio.xlabel = "carrier angle α (deg)";
  f.ratio.ylabel = "ratio";
  f.ratio.line(adeg, g.I, "total I = dα/dψ");
  f.ratio.line(adeg, g.i12, "stage 1, i12 = k_s√I");
  f.ratio.line(adeg, stage2_ratio(g), "stage 2, i34 = I/i12");
  f.ratio.hline(s.build.ratio_min, "bounds");
  f.ratio.hline(s.build.ratio_max);
  f.pitch1 = pitch_figure(g.stage1, "sun 1 (fixed)", "gear 2", "Stage 1 pitch curves in mesh at α = 0");
  f.pitch2 = pitch_figure(g.stage2, "gear 3", "planet 4", "Stage 2 pitch curves in mesh at α = 0");
  f.velocity = time_figure("Clamp-point velocity (static frame)", "velocity (m/s)");
  f.velocity.line(ts, t.vx, "v_x");
  f.velocity.line(ts, t.vy, "v_y");
  f.acceleration = time_figure("Clamp-point acceleration", "acceleration (m/s²)");
  f.acceleration.line(ts, t.ax, "a_x");
  f.acceleration.line(ts, t.ay, "a_y");
  f.arm = time_figure("Arm angular velocity and acceleration (absolute)", "ω (rad/s), ε/10 (rad/s²)");
  f.arm.line(ts, t.arm_omega, "ω");
  f.arm.line(ts, scaled(t.arm_alpha, 0.1), "ε / 10");
  f.flank = flank_figure(s, r, adeg);
  return f;
}

}  // namespace tdk::planetary

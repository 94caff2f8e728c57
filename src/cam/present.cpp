// What `tdk cam run` and `tdk cam schedule` report: figures, tables, the groove for CAD, the report
// section and the files of a cam study (tdk/cam/study.hpp parses and runs it).
#include "tdk/cam/present.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "tdk/core/units.hpp"
#include "tdk/io/dxf.hpp"
#include "tdk/io/output.hpp"
#include "tdk/plot/figure.hpp"

namespace tdk::cam {
namespace {

using nlohmann::json;
namespace u = tdk::units;
using u::to_deg;
using u::to_mm;

Table schedule_table(const Schedule& s, const CamGeometry& g) {
  Table t({"t_s", "s_mm", "v_mm_per_s", "a_m_per_s2", "spacing_mm", "cam_angle_deg"});
  const auto smp = s.motion.sample(601);
  for (std::size_t i = 0; i < smp.x.size(); ++i) {
    // Moves run the rise stretch of the profile (forwards or backwards), so φ follows from s.
    t.add_row({smp.x[i], to_mm(smp.s[i]), to_mm(smp.v[i]), smp.a[i], to_mm(spacing_for_lift(g, smp.s[i])),
               to_deg(angle_for_lift(g, smp.s[i]))});
  }
  return t;
}

// Fig. 4 of the seed: seed 001, eq. (1) over x, with its slope.
plot::Figure profile_figure(const CamSpec& c, const CamRun& r) {
  plot::Figure f("Groove profile (the cam end-effector paper, eq. 1, Fig. 4)", "cam angle φ (deg)",
                 "follower displacement s (mm)");
  std::vector<double> x, y;
  for (std::size_t i = 0; i < r.curves.phi.size(); ++i) {
    x.push_back(to_deg(r.curves.phi[i]));
    y.push_back(to_mm(r.curves.s[i]));
  }
  f.line(x, y,
         fmt::format("s(φ), {} rise / {} return", kinematics::to_string(c.geometry.rise_law),
                     kinematics::to_string(c.geometry.return_law)));
  // The follower positions the schedules start and end at, each marked once with its spacing.
  std::vector<double> px, py;
  for (const auto& s : r.schedules)
    for (auto [phi, sl] : {std::pair{s.phi_from, s.s_from}, std::pair{s.phi_to, s.s_to}}) {
      bool seen = false;
      for (double q : py) seen = seen || std::abs(q - to_mm(sl)) < 1e-9;
      if (seen) continue;
      px.push_back(to_deg(phi));
      py.push_back(to_mm(sl));
      f.annotate(to_deg(phi) + 6.0, to_mm(sl) - 0.3,
                 fmt::format("{:.1f} mm at {:.2f}°", to_mm(spacing_for_lift(c.geometry, sl)), to_deg(phi)));
    }
  if (!px.empty()) f.scatter(px, py, "schedule positions (spacing, cam angle)", plot::Style::points());
  f.legend = plot::LegendPos::kUpperRight;
  f.ymin = 0;
  f.ymax = 1.45 * to_mm(c.geometry.lift);
  f.xmin = 0;
  f.xmax = 360;
  return f;
}

plot::Figure developed_figure(const CamSpec& c, const CamRun& r) {
  plot::Figure f("Developed groove at the mean radius", "arc length r_m·φ (mm)", "axial position (mm)");
  f.equal_aspect = true;
  f.height = 300;
  auto mm = [](const std::vector<double>& v) {
    std::vector<double> o;
    for (double x : v) o.push_back(to_mm(x));
    return o;
  };
  f.line(mm(r.curves.x_mean), mm(r.curves.s), "centreline");
  f.line(mm(r.curves.wall_x_lo), mm(r.curves.wall_y_lo), "groove walls", plot::Style::outline());
  f.line(mm(r.curves.wall_x_hi), mm(r.curves.wall_y_hi), "", plot::Style::outline());
  (void)c;
  f.legend = plot::LegendPos::kOutsideRight;
  return f;
}

plot::Figure pressure_figure(const CamSpec& c, const CamRun& r) {
  plot::Figure f("Pressure angle along the profile", "cam angle φ (deg)", "pressure angle (deg)");
  std::vector<double> x, am, ao, ai;
  for (std::size_t i = 0; i < r.curves.phi.size(); ++i) {
    x.push_back(to_deg(r.curves.phi[i]));
    am.push_back(to_deg(r.curves.alpha_mean[i]));
    ao.push_back(to_deg(r.curves.alpha_outer[i]));
    ai.push_back(to_deg(r.curves.alpha_inner[i]));
  }
  f.line(x, ai, fmt::format("groove bottom r = {:.2f} mm", to_mm(r.alpha[2].radius)));
  f.line(x, am, fmt::format("mean r_m = {:.2f} mm", to_mm(r.alpha[0].radius)));
  f.line(x, ao, fmt::format("outer r = {:.2f} mm", to_mm(r.alpha[1].radius)));
  f.hline(to_deg(c.geometry.pressure_angle_limit),
          fmt::format("limit [φ] = {:.0f}°", to_deg(c.geometry.pressure_angle_limit)), plot::Style::limit());
  f.xmin = 0;
  f.xmax = 360;
  f.ymin = 0;
  f.ymax = 1.45 * to_deg(std::max(r.alpha[2].angle, c.geometry.pressure_angle_limit));
  f.legend = plot::LegendPos::kUpperRight;
  return f;
}

// Fig. 6 of the seed: follower displacement and velocity against time, every schedule.
std::pair<plot::Figure, plot::Figure> schedule_figures(const CamRun& r) {
  plot::Figure fs("Follower displacement (cf. the cam end-effector paper, Fig. 6)", "time t (s)",
                  "follower displacement s (mm)");
  plot::Figure fv("Follower velocity: jumps at every full-speed start and stop", "time t (s)",
                  "follower velocity v (mm/s)");
  for (const auto& s : r.schedules) {
    // Sample each segment separately, so that velocity jumps are drawn as vertical steps.
    std::vector<double> t, sv, vv;
    const auto& segs = s.motion.segments();
    for (std::size_t k = 0; k < segs.size(); ++k) {
      const double x0 = s.motion.segment_start(k), x1 = s.motion.segment_start(k + 1);
      if (k == 0) {
        t.push_back(x0);
        sv.push_back(to_mm(s.s_from));
        vv.push_back(0.0);
      }
      for (int i = 0; i <= 100; ++i) {
        const double x = x0 + (x1 - x0) * i / 100.0;
        const auto p = s.motion.at(x);
        const auto q = (i == 100) ? s.motion.at(x1 - 1e-12 * (x1 - x0)) : p;
        t.push_back(x);
        sv.push_back(to_mm(q.s));
        vv.push_back(to_mm(i == 100 ? q.v : p.v));
      }
    }
    t.push_back(s.motion.length());
    sv.push_back(sv.back());
    vv.push_back(0.0);
    fs.line(t, sv, s.spec.name);
    fv.line(t, vv, s.spec.name);
  }
  fs.xmin = fv.xmin = 0.0;
  double top = 0.0;
  for (const auto& s : r.schedules) top = std::max({top, s.s_from, s.s_to});
  fs.ymin = 0.0;
  fs.ymax = 1.3 * to_mm(top);  // room for the legend above the curves
  return {fs, fv};
}

Table forces_table(const CamSpec& c, const CamRun& r) {
  Table t({"quantity", "value", "unit", "note"});
  auto row = [&](const std::string& q, double v, const std::string& unit, const std::string& n) {
    t.add_row({q, v, unit, n});
  };
  row("max slope ds/dx at r_m", r.slope, "", "eq. (1)");
  row("slope angle γ", to_deg(r.forces.gamma), "deg",
      c.slope_mode == SlopeAngle::kArctan ? "arctan of the slope" : "legacy_arcsin (the paper's 38.7°)");
  row("acceleration of the carried mass", r.acceleration, "m/s²", r.acceleration_source);
  row("rail friction μ′G", r.forces.rail_friction, "N", "eq. (2)");
  row("inertia (G/g)·a", r.forces.inertia, "N",
      c.inertia ? "included (not in the paper)" : "left out (forces.inertia = false)");
  row("normal force N", r.forces.N, "N", "eq. (3)");
  row("friction μN", r.forces.f, "N", "eq. (2)");
  row("tangential force T", r.forces.T, "N", "eq. (3)");
  row("cam torque grooves·T·r_m", r.forces.torque * 1e3, "N·mm", "moment of T about the axis");
  row("legacy torque 2TD", r.forces.torque_legacy_2TD * 1e3, "N·mm", "eq. (4) as printed (D = outer diameter)");
  row("Hertz contact radius a", to_mm(r.hertz.a), "mm", "ball on flat wall (Johnson 1985)");
  row("Hertz peak pressure p₀", r.hertz.p0 / 1e6, "MPa", "at F = N");
  row("legacy line-contact stress", r.line_stress / 1e6, "MPa",
      fmt::format("paper's Table 2 formula, F = (G/{:.3g})·a", c.legacy_g));
  row("drive torque required", r.drive.torque_required * 1e3, "N·mm",
      fmt::format("safety factor {:.2f} × {}", c.safety_factor, c.legacy_torque ? "2TD (legacy)" : "grooves·T·r_m"));
  row("drive speed", r.drive.speed / u::r_per_min.to_si, "r/min", "");
  row("drive power", r.drive.power, "W", "");
  return t;
}

Table schedules_table(const CamRun& r) {
  Table t({"schedule", "from_mm", "to_mm", "s_from_mm", "s_to_mm", "phi_from_deg", "phi_to_deg", "move_s",
           "peak_v_mm_per_s", "peak_a_m_per_s2", "v_jump_mm_per_s"});
  for (const auto& s : r.schedules)
    t.add_row({s.spec.name, to_mm(s.spec.from_spacing), to_mm(s.spec.to_spacing), to_mm(s.s_from), to_mm(s.s_to),
               to_deg(s.phi_from), to_deg(s.phi_to), s.move_time, to_mm(s.peaks.v), s.peaks.a,
               to_mm(s.max_velocity_jump)});
  return t;
}

Table profile_table(const GrooveCurves& cv) {
  Table t({"phi_deg", "s_mm", "x_mean_mm", "x_outer_mm", "x_inner_mm", "pressure_angle_mean_deg",
           "pressure_angle_outer_deg", "pressure_angle_inner_deg"});
  for (std::size_t i = 0; i < cv.phi.size(); ++i)
    t.add_row({to_deg(cv.phi[i]), to_mm(cv.s[i]), to_mm(cv.x_mean[i]), to_mm(cv.x_outer[i]), to_mm(cv.x_inner[i]),
               to_deg(cv.alpha_mean[i]), to_deg(cv.alpha_outer[i]), to_deg(cv.alpha_inner[i])});
  return t;
}

// The figures of a cam run, each once (they go to the report and to files).
struct CamFigures {
  std::string profile, developed, pressure, displacement, velocity;
};

CamFigures cam_figures(const CamSpec& c, const CamRun& r) {
  const auto [fs, fv] = schedule_figures(r);
  return {profile_figure(c, r).svg(), developed_figure(c, r).svg(), pressure_figure(c, r).svg(), fs.svg(), fv.svg()};
}

report::Section cam_section(const CamSpec& c, const CamRun& r, const CamFigures& f, bool schedule_only) {
  const auto& g = c.geometry;
  report::Section sec(schedule_only ? "cam_schedule" : "cam_run",
                      schedule_only ? "Spacing schedules" : "Cylindrical cam: geometry, schedules, forces and stress");
  sec.headline({{"mean radius", fmt::format("{:.2f} mm", to_mm(mean_radius(g)))},
                {"max pressure angle at r_m",
                 fmt::format("{:.2f}° (limit {:.0f}°)", to_deg(r.alpha[0].angle), to_deg(g.pressure_angle_limit))}});
  if (!schedule_only) {
    sec.figure(f.profile, "Groove profile s(φ) of eq. (1), with the schedules' start and end points");
    sec.figure(f.developed, "The groove developed flat at the mean radius (also in groove.dxf)");
    sec.figure(f.pressure, "Pressure angle at the mean, outer and inner radius against the limit");
  }
  if (!r.schedules.empty()) {
    sec.figure(f.displacement, "Follower displacement against time at the cam speed, with dwells");
    sec.figure(f.velocity, "Follower velocity: the drive starts and stops at full speed, so v jumps");
    sec.table(schedules_table(r), "Schedules: follower positions, cam angles φ, times and velocity jumps", 5);
  }
  if (!schedule_only)
    sec.table(forces_table(c, r), "Forces, torque and contact stress (eq. 2–4; Hertz point contact)", 5);
  sec.checks(r.checks, "Design limits");
  return sec;
}

void cam_files(const CamSpec& c, const CamRun& r, const CamFigures& f, bool schedule_only, io::Sink& o) {
  for (std::size_t i = 0; i < r.schedules.size(); ++i)
    o.csv(fmt::format("schedule_{}.csv", schedule_slug(r.schedules[i].spec.name, i)),
          schedule_table(r.schedules[i], c.geometry));
  if (!r.schedules.empty()) {
    o.svg("schedule_displacement.svg", f.displacement);
    o.svg("schedule_velocity.svg", f.velocity);
  }
  if (!schedule_only) {
    const auto& cv = r.curves;
    o.csv("profile.csv", profile_table(cv));
    Table c3({"x_mm", "y_mm", "z_mm"});
    for (std::size_t i = 0; i < cv.phi.size(); ++i) c3.add_row({to_mm(cv.cx[i]), to_mm(cv.cy[i]), to_mm(cv.cz[i])});
    o.csv("groove_centreline_3d.csv", c3);
    o.text("groove_centreline_3d.xyz", io::xyz_text(cv.cx, cv.cy, cv.cz, true));
    o.text("groove.dxf", groove_dxf(c.geometry, cv));
    o.svg("profile.svg", f.profile);
    o.svg("groove_developed.svg", f.developed);
    o.svg("pressure_angle.svg", f.pressure);
    o.csv("forces.csv", forces_table(c, r));
  }
  o.csv("checks.csv", r.checks.to_table());
}

}  // namespace

// The groove for CAD, two drawings side by side on their own layers: the groove developed flat
// (centreline at the mean radius, walls, outer and inner edges; x the arc length from φ = 0, y the
// axial position), and to its right the 3-D centreline on the mean cylinder, its axis moved to
// (x = development's width + r_m + 10 mm, y = r_m) so that the two never overlap. A label names each.
std::string groove_dxf(const CamGeometry& g, const GrooveCurves& cv) {
  io::DxfWriter dxf;
  dxf.layer("DEVELOPED_CENTRELINE", 1).layer("DEVELOPED_WALLS", 7).layer("DEVELOPED_EDGE_OUTER", 5);
  dxf.layer("DEVELOPED_EDGE_INNER", 3).layer("CENTRELINE_3D", 6).layer("LABELS", 8);
  dxf.polyline("DEVELOPED_CENTRELINE", cv.x_mean, cv.s);
  dxf.polyline("DEVELOPED_WALLS", cv.wall_x_lo, cv.wall_y_lo);
  dxf.polyline("DEVELOPED_WALLS", cv.wall_x_hi, cv.wall_y_hi);
  dxf.polyline("DEVELOPED_EDGE_OUTER", cv.x_outer, cv.s);
  dxf.polyline("DEVELOPED_EDGE_INNER", cv.x_inner, cv.s);
  const double width = *std::max_element(cv.x_outer.begin(), cv.x_outer.end());
  const double rm = mean_radius(g);
  const double ox = width + rm + 0.010, oy = rm;
  std::vector<double> x3(cv.cx), y3(cv.cy);
  for (auto& x : x3) x += ox;
  for (auto& y : y3) y += oy;
  dxf.polyline("CENTRELINE_3D", x3, y3, cv.cz);
  const double below = *std::min_element(cv.wall_y_lo.begin(), cv.wall_y_lo.end()) - 0.006;
  dxf.text("LABELS", 0.0, below, 0.003, "groove developed at the mean radius (x: arc length, y: axial)");
  dxf.text("LABELS", ox - rm, std::min(below, oy - rm - 0.006), 0.003, "3-D centreline (z: axial)");
  return dxf.str();
}

report::StudyResult present_run(const CamSpec& c, const CamRun& r, bool schedule_only, io::Sink& files) {
  const CamFigures figs = cam_figures(c, r);
  report::StudyResult out;
  out.json = to_json(c, r, !schedule_only);
  out.json["capability"] = schedule_only ? "cam schedule" : "cam run";
  out.text = summary_text(c, r, !schedule_only);
  out.section = cam_section(c, r, figs, schedule_only);
  cam_files(c, r, figs, schedule_only, files);
  out.ok = r.checks.all_pass();
  return out;
}

report::StudyResult present_cad(const CamSpec& c, const Barrel& b) {
  const CamGeometry& g = c.geometry;
  report::StudyResult r;
  const double volume = io::mesh_volume(b.mesh);
  r.json = {{"capability", "cam cad"},
            {"length_mm", to_mm(b.length)},
            {"outer_diameter_mm", to_mm(g.outer_diameter)},
            {"grooves", g.grooves},
            {"groove_width_mm", to_mm(g.groove_width)},
            {"groove_depth_mm", to_mm(g.groove_depth)},
            {"triangles", b.mesh.triangles.size()},
            {"volume_mm3", volume * 1e9}};
  r.text = fmt::format(
      "cam solid: barrel Ø{:.1f} × {:.1f} mm with {} groove(s) {:.1f} wide, {:.1f} deep; {} facets, {:.0f} mm³\n",
      to_mm(g.outer_diameter), to_mm(b.length), g.grooves, to_mm(g.groove_width), to_mm(g.groove_depth),
      b.mesh.triangles.size(), volume * 1e9);
  r.section = report::Section("cam_cad", "Cylindrical cam for CAD");
  r.section.paragraph(r.text);
  return r;
}

}  // namespace tdk::cam

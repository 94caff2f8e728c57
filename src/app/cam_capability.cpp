// `tdk cam`: the cylindrical cam of seed 001's adjustable-spacing end-effector (run, schedule, audit).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "seed001_parse.hpp"
#include "tdk/cam/contact.hpp"
#include "tdk/cam/cylindrical_cam.hpp"
#include "tdk/cam/forces.hpp"
#include "tdk/cam/paper_audit.hpp"
#include "tdk/cam/schedule.hpp"
#include "tdk/core/units.hpp"
#include "tdk/io/dxf.hpp"
#include "tdk/io/output.hpp"
#include "tdk/plot/figure.hpp"

namespace tdk::app {
namespace {

using io::Bounds;
using nlohmann::json;
namespace u = tdk::units;
using u::to_deg;
using u::to_mm;

enum class ContactModel { kHertzPoint, kLegacyLine };

// Everything a cam study says, in SI.
struct CamStudy {
  cam::CamGeometry geom;
  double speed = u::kPi / 2.0;  // rad/s
  double safety_factor = 2.0;
  std::optional<double> motor_torque;  // N·m
  std::optional<double> start_ramp;    // s
  cam::ForceInputs forces;
  cam::SlopeAngle slope_mode = cam::SlopeAngle::kArctan;
  bool inertia = true;
  bool legacy_torque = false;  // the drive check uses 2TD
  std::optional<double> acceleration;  // m/s², overrides the schedules'
  ContactModel contact = ContactModel::kHertzPoint;
  cam::Material cam_mat = cam::seed001_resin(), ball_mat = cam::seed001_steel();
  double legacy_g = 10.0;
  bool legacy_eq5 = false;  // the r_m pressure-angle check uses eq. (5) as printed
  std::vector<cam::ScheduleSpec> schedules;
  std::vector<std::string> schedule_origin;  // how each spacing was obtained
};

cam::Material parse_material(io::Section s, cam::Material m) {
  m.name = s.string("name", m.name);
  m.E = s.quantity("youngs_modulus_MPa", u::MPa, m.E, Bounds::positive());
  m.nu = s.number("poisson_ratio", m.nu, Bounds::open(-1.0, 0.5));
  m.density = s.quantity("density_kg_per_m3", u::kg_per_m3, m.density, Bounds::non_negative());
  m.allowable = s.quantity("allowable_stress_MPa", u::MPa, m.allowable, Bounds::positive());
  return m;
}

// One spacing of a [[schedule]]: a tray (`<end>_tray`) or a number (`<end>_spacing_mm`).
std::optional<double> parse_end(io::Section s, const std::string& end, const std::vector<tray::Tray>& user,
                                seed001::PitchRule rule, std::string& origin) {
  const std::string tk = end + "_tray", sk = end + "_spacing_mm";
  if (s.has(tk) && s.has(sk)) {
    s.problem(sk, fmt::format("give either {} or {}, not both", tk, sk));
    return std::nullopt;
  }
  if (s.has(tk)) {
    const std::string name = s.string(tk);
    const tray::Tray* t = seed001::resolve_tray(s, tk, name, user);
    if (!t) return std::nullopt;
    auto v = seed001::tray_spacing(s, tk, *t, rule);
    if (v) origin += fmt::format("{} {} ({} pitch {:.2f} mm) ", end, name, seed001::to_string(rule), to_mm(*v));
    return v;
  }
  const double v = s.quantity(sk, u::mm, std::nullopt, Bounds::positive());
  origin += fmt::format("{} {:.2f} mm ", end, to_mm(v));
  return v;
}

std::string slug(const std::string& s, std::size_t k);

CamStudy parse_cam_study(io::Study& st) {
  CamStudy c;
  io::Section root = st.root();
  io::Section cs = root.section("cam");
  c.geom = seed001::parse_cam(cs);
  c.legacy_eq5 = cs.choice("pressure_angle_model", {"profile", "legacy_eq5"}, "profile") == "legacy_eq5";
  const auto user = seed001::parse_user_trays(root);

  io::Section d = root.section("drive");
  c.speed = d.quantity("speed_r_per_min", u::r_per_min, c.speed, Bounds::positive());
  c.safety_factor = d.number("safety_factor", c.safety_factor, Bounds::closed(1.0, 100.0));
  if (d.has("motor_torque_N_mm")) c.motor_torque = d.quantity("motor_torque_N_mm", u::N_mm, std::nullopt, Bounds::positive());
  if (d.has("start_ramp_s")) c.start_ramp = d.quantity("start_ramp_s", u::s, std::nullopt, Bounds::positive());
  c.legacy_torque = d.choice("torque", {"moment", "legacy_2TD"}, "moment") == "legacy_2TD";

  io::Section f = root.section("forces");
  c.forces.mu = f.number("groove_friction", c.forces.mu, Bounds::closed(0.0, 2.0));
  c.forces.mu_rail = f.number("rail_friction", c.forces.mu_rail, Bounds::closed(0.0, 2.0));
  c.forces.weight = f.quantity("weight_N", u::N, c.forces.weight, Bounds::positive());
  c.forces.g = f.quantity("g_m_per_s2", u::m_per_s2, u::kG, Bounds::positive());
  c.slope_mode = f.choice("slope_angle", {"arctan", "legacy_arcsin"}, "arctan") == "legacy_arcsin"
                     ? cam::SlopeAngle::kLegacyArcsin
                     : cam::SlopeAngle::kArctan;
  c.inertia = f.boolean("inertia", true);
  if (f.has("acceleration_m_per_s2"))
    c.acceleration = f.quantity("acceleration_m_per_s2", u::m_per_s2, std::nullopt, Bounds::non_negative());

  io::Section k = root.section("contact");
  c.contact = k.choice("model", {"hertz_point", "legacy_line"}, "hertz_point") == "legacy_line"
                  ? ContactModel::kLegacyLine
                  : ContactModel::kHertzPoint;
  c.legacy_g = k.quantity("legacy_g_m_per_s2", u::m_per_s2, 10.0, Bounds::positive());
  c.cam_mat = parse_material(k.section("cam_material"), c.cam_mat);
  c.ball_mat = parse_material(k.section("ball_material"), c.ball_mat);

  const auto [lo, hi] = cam::spacing_range(c.geom);
  for (io::Section s : root.sections("schedule")) {
    cam::ScheduleSpec sp;
    std::string origin;
    const auto rule = seed001::parse_pitch_rule(s, "pitch");
    auto from = parse_end(s, "from", user, rule, origin);
    auto to = parse_end(s, "to", user, rule, origin);
    sp.name = s.string("name", fmt::format("schedule {}", c.schedules.size() + 1));
    sp.cam_speed = c.speed;
    sp.dwell = s.quantity("dwell_s", u::s, 0.5, Bounds::non_negative());
    sp.dwell_before = s.quantity("dwell_before_s", u::s, 0.0, Bounds::non_negative());
    sp.dwell_after = s.quantity("dwell_after_s", u::s, 0.0, Bounds::non_negative());
    sp.return_move = s.boolean("return", true);
    for (auto [v, key] : {std::pair{from, std::string("from")}, std::pair{to, std::string("to")}}) {
      if (v && (*v < lo - 1e-12 || *v > hi + 1e-12))
        s.problem(s.has(key + "_tray") ? key + "_tray" : key + "_spacing_mm",
                  fmt::format("spacing {:.2f} mm is outside the cam's range {:.2f}–{:.2f} mm (min_spacing + 2·lift)",
                              to_mm(*v), to_mm(lo), to_mm(hi)),
                  "choose another tray or spacing, or size a cam for these trays with `tdk tray steps`");
    }
    if (from && to) {
      sp.from_spacing = *from;
      sp.to_spacing = *to;
    }
    // Each schedule writes schedule_<slug of its name>.csv: two names with one slug would overwrite.
    for (std::size_t j = 0; j < c.schedules.size(); ++j)
      if (slug(c.schedules[j].name, j) == slug(sp.name, c.schedules.size()))
        s.problem("name", fmt::format("schedules {} and {} would both write schedule_{}.csv", j + 1,
                                      c.schedules.size() + 1, slug(sp.name, c.schedules.size())),
                  "give the schedules names that differ in their letters or digits");
    c.schedules.push_back(sp);
    c.schedule_origin.push_back(origin);
  }
  return c;
}

// What a cam run computes.
struct CamRun {
  cam::GrooveCurves curves;
  std::vector<cam::PressureAnglePeak> alpha;
  std::vector<cam::Schedule> schedules;
  double acceleration = 0.0;       // used for inertia and contact, m/s²
  std::string acceleration_source;
  double slope = 0.0;              // max ds/dx at r_m
  cam::ForceResult forces;
  double contact_force = 0.0;      // N
  double stress = 0.0;             // Pa, the chosen model
  cam::HertzPoint hertz;
  double line_stress = 0.0;        // Pa, legacy line model (always computed, for comparison)
  cam::DriveCheck drive;
  CheckList checks;
};

CamRun run_cam(const CamStudy& c) {
  CamRun r;
  const auto& g = c.geom;
  r.curves = cam::groove_curves(g, 721);
  r.alpha = cam::pressure_angle_peaks(g);
  for (const auto& s : c.schedules) r.schedules.push_back(cam::plan_schedule(g, s));

  // The acceleration the carried mass sees: given, or the velocity jump over the drive's start
  // ramp, or the smooth cam-law peak of the schedules (a full-speed start is an impulse).
  if (c.acceleration) {
    r.acceleration = *c.acceleration;
    r.acceleration_source = "given (forces.acceleration_m_per_s2)";
  } else if (c.start_ramp) {
    double jump = 0.0;
    for (const auto& s : r.schedules) jump = std::max(jump, s.max_velocity_jump);
    r.acceleration = jump / *c.start_ramp;
    r.acceleration_source = fmt::format("largest velocity jump {:.3f} mm/s over the start ramp {:.4g} s",
                                        jump * 1e3, *c.start_ramp);
  } else {
    for (const auto& s : r.schedules) r.acceleration = std::max(r.acceleration, s.peaks.a);
    if (r.schedules.empty())
      r.acceleration = kinematics::peaks(g.rise_law).a * g.lift / (g.rise_angle * g.rise_angle) * c.speed * c.speed;
    r.acceleration_source = "peak of the cam law at the cam speed (velocity jumps at starts not included)";
  }

  // Forces, eq. (2)-(4), at the steepest point of the profile.
  r.slope = std::tan(r.alpha[0].angle);
  cam::ForceInputs fi = c.forces;
  fi.acceleration = c.inertia ? r.acceleration : 0.0;
  r.forces = cam::cam_forces(cam::slope_angle(r.slope, c.slope_mode), fi, g.grooves, cam::mean_radius(g),
                             g.outer_diameter);

  // Contact stress on the groove wall.
  const double Es = cam::effective_modulus(c.cam_mat, c.ball_mat);
  r.contact_force = r.forces.N;
  r.hertz = cam::hertz_sphere_on_flat(std::isfinite(r.contact_force) ? r.contact_force : 0.0, 0.5 * g.ball_diameter, Es);
  r.line_stress = cam::line_contact_stress_legacy(c.forces.weight / c.legacy_g * r.acceleration, g.groove_depth,
                                                  0.5 * g.ball_diameter, Es);
  r.stress = c.contact == ContactModel::kHertzPoint ? r.hertz.p0 : r.line_stress;

  // Drive.
  cam::ForceResult drive_f = r.forces;
  if (c.legacy_torque) drive_f.torque = r.forces.torque_legacy_2TD;
  r.drive = cam::drive_check(drive_f, c.speed, c.safety_factor);

  // Requirements.
  const char* where[] = {"mean radius", "outer radius", "groove bottom"};
  const char* ids[] = {"cam.pressure_angle_mean", "cam.pressure_angle_outer", "cam.pressure_angle_inner"};
  for (int i = 0; i < 3; ++i) {
    if (i == 0 && c.legacy_eq5) {
      // seed 001, eq. (5) as printed: arctan(h/(r_m·σ)) with σ = arctan μ taken in degrees as a number.
      const double sigma_deg = to_deg(std::atan(c.forces.mu));
      const double a5 = cam::legacy_pressure_angle_eq5(to_mm(g.lift), to_mm(cam::mean_radius(g)), sigma_deg);
      r.checks.add(make_check(ids[i], "max pressure angle at r_m ≤ [φ] (legacy_eq5: eq. 5 as printed)", "deg",
                              to_deg(a5), -INFINITY, to_deg(g.pressure_angle_limit),
                              fmt::format("legacy: σ = {:.2f} used as a bare number; the profile gives {:.2f}°",
                                          sigma_deg, to_deg(r.alpha[0].angle))));
      continue;
    }
    r.checks.add(make_check(ids[i], fmt::format("max pressure angle at the {} ≤ [φ]", where[i]), "deg",
                            to_deg(r.alpha[i].angle), -INFINITY, to_deg(g.pressure_angle_limit),
                            fmt::format("r = {:.2f} mm, at φ = {:.1f}°", to_mm(r.alpha[i].radius), to_deg(r.alpha[i].phi))));
  }
  r.checks.add(make_check("cam.not_self_locking", "cos γ − μ sin γ > 0 (the groove can drive the follower)", "",
                          std::cos(r.forces.gamma) - c.forces.mu * std::sin(r.forces.gamma), 0.0, INFINITY, "eq. (3)"));
  const std::string model = c.contact == ContactModel::kHertzPoint ? "Hertz point contact" : "legacy line contact";
  for (const cam::Material* m : {&c.cam_mat, &c.ball_mat})
    r.checks.add(make_check(m == &c.cam_mat ? "contact.cam_material" : "contact.ball_material",
                            fmt::format("contact stress ≤ allowable of {} ({})", m->name, model), "MPa", r.stress / 1e6,
                            -INFINITY, m->allowable / 1e6,
                            fmt::format("margin {:.0f}% of the allowable", 100.0 * (m->allowable - r.stress) / m->allowable)));
  if (c.motor_torque)
    r.checks.add(make_check("drive.torque", "motor torque ≥ safety factor × cam torque", "N·mm", *c.motor_torque * 1e3,
                            r.drive.torque_required * 1e3, INFINITY));
  return r;
}

std::string slug(const std::string& s, std::size_t k) {
  std::string out;
  for (char ch : s) {
    if (std::isalnum(static_cast<unsigned char>(ch))) out += ch;
    else if (!out.empty() && out.back() != '_') out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? fmt::format("schedule_{}", k + 1) : out;
}

Table schedule_table(const cam::Schedule& s, const cam::CamGeometry& g) {
  Table t({"t_s", "s_mm", "v_mm_per_s", "a_m_per_s2", "spacing_mm", "cam_angle_deg"});
  const auto smp = s.motion.sample(601);
  for (std::size_t i = 0; i < smp.x.size(); ++i) {
    // Moves run the rise stretch of the profile (forwards or backwards), so φ follows from s.
    t.add_row({smp.x[i], to_mm(smp.s[i]), to_mm(smp.v[i]), smp.a[i], to_mm(cam::spacing_for_lift(g, smp.s[i])),
               to_deg(cam::angle_for_lift(g, smp.s[i]))});
  }
  return t;
}

json schedule_json(const cam::Schedule& s, const std::string& origin) {
  json joints = json::array();
  for (const auto& j : s.joints)
    joints.push_back({{"t_s", j.x}, {"ds_mm", to_mm(j.ds)}, {"dv_mm_per_s", to_mm(j.dv)}, {"da_m_per_s2", j.da},
                      {"continuity", j.continuity}});
  return {{"name", s.spec.name},
          {"origin", origin},
          {"from_spacing_mm", to_mm(s.spec.from_spacing)},
          {"to_spacing_mm", to_mm(s.spec.to_spacing)},
          {"s_from_mm", to_mm(s.s_from)},
          {"s_to_mm", to_mm(s.s_to)},
          {"follower_step_mm", to_mm(s.follower_step)},
          {"spacing_step_mm", to_mm(s.spacing_step)},
          {"phi_from_deg", to_deg(s.phi_from)},
          {"phi_to_deg", to_deg(s.phi_to)},
          {"move_time_s", s.move_time},
          {"peak_velocity_mm_per_s", to_mm(s.peaks.v)},
          {"peak_acceleration_m_per_s2", s.peaks.a},
          {"max_velocity_jump_mm_per_s", to_mm(s.max_velocity_jump)},
          {"joints", joints}};
}

// Fig. 4 of the seed: eq. (1) over x, with its slope.
plot::Figure profile_figure(const CamStudy& c, const CamRun& r) {
  plot::Figure f;
  f.title = "Groove profile (seed 001, eq. 1, Fig. 4)";
  f.xlabel = "cam angle φ (deg)";
  f.ylabel = "follower displacement s (mm)";
  std::vector<double> x, y;
  for (std::size_t i = 0; i < r.curves.phi.size(); ++i) {
    x.push_back(to_deg(r.curves.phi[i]));
    y.push_back(to_mm(r.curves.s[i]));
  }
  f.line(x, y, fmt::format("s(φ), {} rise / {} return", kinematics::to_string(c.geom.rise_law),
                           kinematics::to_string(c.geom.return_law)));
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
                 fmt::format("{:.1f} mm at {:.2f}°", to_mm(cam::spacing_for_lift(c.geom, sl)), to_deg(phi)));
    }
  if (!px.empty()) {
    plot::Style st;
    st.marker = "o";
    st.marker_size = 4.5;
    st.color = "#d55e00";
    f.scatter(px, py, "schedule positions (spacing, cam angle)", st);
  }
  f.legend = plot::LegendPos::kUpperRight;
  f.ymin = 0;
  f.ymax = 1.45 * to_mm(c.geom.lift);
  f.xmin = 0;
  f.xmax = 360;
  return f;
}

plot::Figure developed_figure(const CamStudy& c, const CamRun& r) {
  plot::Figure f;
  f.title = "Developed groove at the mean radius";
  f.xlabel = "arc length r_m·φ (mm)";
  f.ylabel = "axial position (mm)";
  f.equal_aspect = true;
  f.height = 300;
  auto mm = [](const std::vector<double>& v) {
    std::vector<double> o;
    for (double x : v) o.push_back(to_mm(x));
    return o;
  };
  f.line(mm(r.curves.x_mean), mm(r.curves.s), "centreline");
  plot::Style wall;
  wall.color = "#555555";
  wall.width = 1.0;
  f.line(mm(r.curves.wall_x_lo), mm(r.curves.wall_y_lo), "groove walls", wall);
  f.line(mm(r.curves.wall_x_hi), mm(r.curves.wall_y_hi), "", wall);
  (void)c;
  f.legend = plot::LegendPos::kOutsideRight;
  return f;
}

plot::Style limit_style() {
  plot::Style s;
  s.color = "#cc0000";
  s.dash = "6 3";
  return s;
}

plot::Figure pressure_figure(const CamStudy& c, const CamRun& r) {
  plot::Figure f;
  f.title = "Pressure angle along the profile";
  f.xlabel = "cam angle φ (deg)";
  f.ylabel = "pressure angle (deg)";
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
  f.hline(to_deg(c.geom.pressure_angle_limit), fmt::format("limit [φ] = {:.0f}°", to_deg(c.geom.pressure_angle_limit)),
          limit_style());
  f.xmin = 0;
  f.xmax = 360;
  f.ymin = 0;
  f.ymax = 1.45 * to_deg(std::max(r.alpha[2].angle, c.geom.pressure_angle_limit));
  f.legend = plot::LegendPos::kUpperRight;
  return f;
}

// Fig. 6 of the seed: follower displacement and velocity against time, every schedule.
std::pair<plot::Figure, plot::Figure> schedule_figures(const CamRun& r) {
  plot::Figure fs, fv;
  fs.title = "Follower displacement (cf. seed 001, Fig. 6)";
  fs.xlabel = "time t (s)";
  fs.ylabel = "follower displacement s (mm)";
  fv.title = "Follower velocity: jumps at every full-speed start and stop";
  fv.xlabel = "time t (s)";
  fv.ylabel = "follower velocity v (mm/s)";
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

Table forces_table(const CamStudy& c, const CamRun& r) {
  Table t({"quantity", "value", "unit", "note"});
  auto row = [&](const std::string& q, double v, const std::string& unit, const std::string& n) {
    t.add_row({q, v, unit, n});
  };
  row("max slope ds/dx at r_m", r.slope, "", "seed 001, eq. (1)");
  row("slope angle γ", to_deg(r.forces.gamma), "deg",
      c.slope_mode == cam::SlopeAngle::kArctan ? "arctan of the slope" : "legacy_arcsin (the paper's 38.7°)");
  row("acceleration of the carried mass", r.acceleration, "m/s²", r.acceleration_source);
  row("rail friction μ′G", r.forces.rail_friction, "N", "eq. (2)");
  row("inertia (G/g)·a", r.forces.inertia, "N", c.inertia ? "included (not in the paper)" : "left out (forces.inertia = false)");
  row("normal force N", r.forces.N, "N", "eq. (3)");
  row("friction μN", r.forces.f, "N", "eq. (2)");
  row("tangential force T", r.forces.T, "N", "eq. (3)");
  row("cam torque grooves·T·r_m", r.forces.torque * 1e3, "N·mm", "moment of T about the axis");
  row("legacy torque 2TD", r.forces.torque_legacy_2TD * 1e3, "N·mm", "seed 001, eq. (4) as printed (D = outer diameter)");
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

VerbResult cam_verb(const Invocation& inv, bool schedule_only) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  CamStudy c = parse_cam_study(st);
  st.finish();
  if (schedule_only && c.schedules.empty())
    throw InputError(Problem{st.file(), 0, 0, "schedule", "no [[schedule]] in the study", "add a [[schedule]] table"});
  const CamRun r = run_cam(c);
  const auto& g = c.geom;

  VerbResult out;
  json sched = json::array();
  for (std::size_t i = 0; i < r.schedules.size(); ++i) sched.push_back(schedule_json(r.schedules[i], c.schedule_origin[i]));
  out.json = {{"capability", schedule_only ? "cam schedule" : "cam run"},
              {"geometry",
               {{"outer_diameter_mm", to_mm(g.outer_diameter)}, {"groove_depth_mm", to_mm(g.groove_depth)},
                {"groove_width_mm", to_mm(g.groove_width)}, {"grooves", g.grooves}, {"lift_mm", to_mm(g.lift)},
                {"rise_angle_deg", to_deg(g.rise_angle)}, {"rise_law", kinematics::to_string(g.rise_law)},
                {"return_law", kinematics::to_string(g.return_law)}, {"mean_radius_mm", to_mm(cam::mean_radius(g))},
                {"spacing_range_mm", {to_mm(cam::spacing_range(g).first), to_mm(cam::spacing_range(g).second)}}}},
              {"pressure_angle_deg",
               {{"mean", to_deg(r.alpha[0].angle)}, {"outer", to_deg(r.alpha[1].angle)},
                {"inner", to_deg(r.alpha[2].angle)}, {"limit", to_deg(g.pressure_angle_limit)}}},
              {"schedules", sched}};
  if (!schedule_only) {
    out.json["forces"] = {{"slope", r.slope},
                          {"gamma_deg", to_deg(r.forces.gamma)},
                          {"acceleration_m_per_s2", r.acceleration},
                          {"rail_friction_N", r.forces.rail_friction},
                          {"inertia_N", r.forces.inertia},
                          {"normal_force_N", r.forces.N},
                          {"tangential_force_N", r.forces.T},
                          {"torque_N_mm", r.forces.torque * 1e3},
                          {"torque_legacy_2TD_N_mm", r.forces.torque_legacy_2TD * 1e3},
                          {"self_locking", r.forces.self_locking}};
    out.json["contact"] = {{"model", c.contact == ContactModel::kHertzPoint ? "hertz_point" : "legacy_line"},
                           {"force_N", r.contact_force},
                           {"effective_modulus_MPa", cam::effective_modulus(c.cam_mat, c.ball_mat) / 1e6},
                           {"hertz_p0_MPa", r.hertz.p0 / 1e6},
                           {"hertz_radius_mm", to_mm(r.hertz.a)},
                           {"legacy_line_MPa", r.line_stress / 1e6},
                           {"stress_MPa", r.stress / 1e6}};
    out.json["drive"] = {{"torque_required_N_mm", r.drive.torque_required * 1e3},
                         {"speed_r_per_min", r.drive.speed / u::r_per_min.to_si},
                         {"power_W", r.drive.power},
                         {"safety_factor", r.drive.safety_factor}};
  }
  out.json["checks"] = r.checks.to_json();
  out.json["pass"] = r.checks.all_pass();

  // Human summary.
  std::string& t = out.text;
  t += fmt::format("cam D = {:.2f} mm, r_m = {:.2f} mm, lift {:.2f} mm, {} law; spacing {:.1f}–{:.1f} mm\n",
                   to_mm(g.outer_diameter), to_mm(cam::mean_radius(g)), to_mm(g.lift), kinematics::to_string(g.rise_law),
                   to_mm(cam::spacing_range(g).first), to_mm(cam::spacing_range(g).second));
  t += fmt::format("max pressure angle {:.2f}° at r_m, {:.2f}° outer, {:.2f}° inner (limit {:.0f}°)\n",
                   to_deg(r.alpha[0].angle), to_deg(r.alpha[1].angle), to_deg(r.alpha[2].angle),
                   to_deg(g.pressure_angle_limit));
  for (const auto& s : r.schedules)
    t += fmt::format("{}: s {:.3f} → {:.3f} mm, φ {:.2f}° → {:.2f}°, move {:.3f} s, peak v {:.3f} mm/s, "
                     "a {:.4f} m/s², velocity jump {:.2f} mm/s\n",
                     s.spec.name, to_mm(s.s_from), to_mm(s.s_to), to_deg(s.phi_from), to_deg(s.phi_to), s.move_time,
                     to_mm(s.peaks.v), s.peaks.a, to_mm(s.max_velocity_jump));
  if (!schedule_only)
    t += fmt::format("γ = {:.2f}°, N = {:.4f} N, T = {:.4f} N, torque {:.3f} N·mm (2TD legacy {:.2f}), p₀ = {:.2f} MPa, "
                     "drive {:.3f} N·mm\n",
                     to_deg(r.forces.gamma), r.forces.N, r.forces.T, r.forces.torque * 1e3,
                     r.forces.torque_legacy_2TD * 1e3, r.hertz.p0 / 1e6, r.drive.torque_required * 1e3);
  t += fmt::format("{} of {} requirements met", r.checks.checks.size() - r.checks.failures(), r.checks.checks.size());

  // Report section.
  report::Section& sec = out.section;
  sec = report::Section(schedule_only ? "cam_schedule" : "cam_run",
                        schedule_only ? "Spacing schedules" : "Cylindrical cam: geometry, schedules, forces and stress");
  sec.headline({{"mean radius", fmt::format("{:.2f} mm", to_mm(cam::mean_radius(g)))},
                {"max pressure angle at r_m", fmt::format("{:.2f}° (limit {:.0f}°)", to_deg(r.alpha[0].angle),
                                                         to_deg(g.pressure_angle_limit))}});
  const auto [fs, fv] = schedule_figures(r);
  const plot::Figure fp = profile_figure(c, r), fd = developed_figure(c, r), fa = pressure_figure(c, r);
  if (!schedule_only) {
    sec.figure(fp.svg(), "Groove profile s(φ) of eq. (1), with the schedules' start and end points");
    sec.figure(fd.svg(), "The groove developed flat at the mean radius (also in groove.dxf)");
    sec.figure(fa.svg(), "Pressure angle at the mean, outer and inner radius against the limit");
  }
  if (!r.schedules.empty()) {
    sec.figure(fs.svg(), "Follower displacement against time at the cam speed, with dwells");
    sec.figure(fv.svg(), "Follower velocity: the drive starts and stops at full speed, so v jumps");
    Table st_tab({"schedule", "from_mm", "to_mm", "s_from_mm", "s_to_mm", "phi_from_deg", "phi_to_deg", "move_s",
                  "peak_v_mm_per_s", "peak_a_m_per_s2", "v_jump_mm_per_s"});
    for (const auto& s : r.schedules)
      st_tab.add_row({s.spec.name, to_mm(s.spec.from_spacing), to_mm(s.spec.to_spacing), to_mm(s.s_from), to_mm(s.s_to),
                      to_deg(s.phi_from), to_deg(s.phi_to), s.move_time, to_mm(s.peaks.v), s.peaks.a,
                      to_mm(s.max_velocity_jump)});
    sec.table(st_tab, "Schedules: follower positions, cam angles φ, times and velocity jumps", 5);
  }
  const Table ft = forces_table(c, r);
  if (!schedule_only) sec.table(ft, "Forces, torque and contact stress (eq. 2–4; Hertz point contact)", 5);
  sec.checks(r.checks, "Design limits");

  // Files.
  if (inv.write_files) {
    io::OutputDir o(inv.out_dir, {.bom = inv.bom});
    for (std::size_t i = 0; i < r.schedules.size(); ++i)
      o.write_csv(fmt::format("schedule_{}.csv", slug(r.schedules[i].spec.name, i)),
                  schedule_table(r.schedules[i], g));
    if (!r.schedules.empty()) {
      o.write_svg("schedule_displacement.svg", fs.svg(), inv.png);
      o.write_svg("schedule_velocity.svg", fv.svg(), inv.png);
    }
    if (!schedule_only) {
      Table pt({"phi_deg", "s_mm", "x_mean_mm", "x_outer_mm", "x_inner_mm", "pressure_angle_mean_deg",
                "pressure_angle_outer_deg", "pressure_angle_inner_deg"});
      const auto& cv = r.curves;
      for (std::size_t i = 0; i < cv.phi.size(); ++i)
        pt.add_row({to_deg(cv.phi[i]), to_mm(cv.s[i]), to_mm(cv.x_mean[i]), to_mm(cv.x_outer[i]), to_mm(cv.x_inner[i]),
                    to_deg(cv.alpha_mean[i]), to_deg(cv.alpha_outer[i]), to_deg(cv.alpha_inner[i])});
      o.write_csv("profile.csv", pt);
      Table c3({"x_mm", "y_mm", "z_mm"});
      for (std::size_t i = 0; i < cv.phi.size(); ++i) c3.add_row({to_mm(cv.cx[i]), to_mm(cv.cy[i]), to_mm(cv.cz[i])});
      o.write_csv("groove_centreline_3d.csv", c3);
      o.write_text("groove_centreline_3d.xyz", io::xyz_text(cv.cx, cv.cy, cv.cz, true));
      io::DxfWriter dxf;
      dxf.layer("CENTRELINE_MEAN", 1).layer("GROOVE_WALLS", 7).layer("EDGE_OUTER", 5).layer("EDGE_INNER", 3);
      dxf.layer("CENTRELINE_3D", 6);
      dxf.polyline("CENTRELINE_MEAN", cv.x_mean, cv.s);
      dxf.polyline("GROOVE_WALLS", cv.wall_x_lo, cv.wall_y_lo);
      dxf.polyline("GROOVE_WALLS", cv.wall_x_hi, cv.wall_y_hi);
      dxf.polyline("EDGE_OUTER", cv.x_outer, cv.s);
      dxf.polyline("EDGE_INNER", cv.x_inner, cv.s);
      dxf.polyline("CENTRELINE_3D", cv.cx, cv.cy, cv.cz);
      o.write_text("groove.dxf", dxf.str());
      o.write_svg("profile.svg", fp.svg(), inv.png);
      o.write_svg("groove_developed.svg", fd.svg(), inv.png);
      o.write_svg("pressure_angle.svg", fa.svg(), inv.png);
      o.write_csv("forces.csv", ft);
    }
    o.write_csv("checks.csv", r.checks.to_table());
    out.files = o.files();
  }
  out.exit_code = r.checks.all_pass() ? 0 : 3;
  write_standard_files(inv, schedule_only ? "cam schedule" : "cam run", st, out,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return out;
}

VerbResult cam_audit(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  CamStudy c = parse_cam_study(st);
  st.finish();
  cam::AuditInputs ai;
  ai.geometry = c.geom;
  ai.forces = c.forces;
  ai.cam = c.cam_mat;
  ai.ball = c.ball_mat;
  ai.cam_speed = c.speed;
  Audit a = cam::seed001_cam_audit(ai);
  // The spacing steps the cam gives against the pitch steps of 540 × 280 trays (the app wires the
  // tray catalogue to the cam; design-equations.md part 1, row 20).
  const std::pair<const char*, const char*> pairs[] = {{"cn72", "cn50"}, {"cn128", "cn72"}, {"cn128", "cn50"}};
  const double paper_steps[] = {10.0, 10.0, 20.0};  // 2 × the follower steps 5 / 5 / 10 mm of Table 2
  for (int i = 0; i < 3; ++i) {
    const auto ps = tray::pitch_step(*tray::find_tray(pairs[i].first), *tray::find_tray(pairs[i].second));
    a.add(audit_compare(fmt::format("cam.spacing_step_{}_{}", pairs[i].first + 2, pairs[i].second + 2),
                        fmt::format("spacing step {} → {} (540 × 280 pitch, long side)", pairs[i].first + 2,
                                    pairs[i].second + 2),
                        "mm", paper_steps[i], to_mm(ps.step_long), 0.005,
                        fmt::format("the cam's equal steps miss the tray pitch step by {:+.2f} mm (short side {:.2f})",
                                    paper_steps[i] - to_mm(ps.step_long), to_mm(ps.step_short))));
  }
  return audit_result(inv, st, "cam audit", "cam_audit", "Audit of seed 001 §2.1 (cam and force analysis)", a, t0);
}

std::vector<FlagSpec> cam_flags() {
  return {
      {"outer_diameter_mm", "Cam outer diameter D (mm)", "cam.outer_diameter_mm"},
      {"lift_mm", "Follower lift h (mm)", "cam.lift_mm"},
      {"rise_law", "Motion law of the rise: harmonic, cycloidal, poly345, ...", "cam.rise_law"},
      {"speed_r_per_min", "Cam speed (r/min)", "drive.speed_r_per_min"},
      {"safety_factor", "Safety factor of the drive check", "drive.safety_factor"},
      {"slope_angle", "arctan (default) or legacy_arcsin (the paper's 38.7°)", "forces.slope_angle"},
      {"acceleration_m_per_s2", "Acceleration of the carried mass for inertia and contact (m/s²)",
       "forces.acceleration_m_per_s2"},
      {"contact_model", "hertz_point (default) or legacy_line (Table 2)", "contact.model"},
  };
}

}  // namespace

Capability make_cam_capability() {
  Capability c;
  c.name = "cam";
  c.help = "Cylindrical cam of seed 001's adjustable-spacing end-effector: profile, schedules, forces, stress";
  c.report_title = "Seed 001: the cylindrical-cam spacing mechanism";
  c.verbs = {
      {"run", "Cam geometry, groove (CSV, SVG, DXF), pressure angles, schedules, forces, contact stress, drive",
       cam_flags(), [](const Invocation& i) { return cam_verb(i, false); }},
      {"schedule", "Spacing schedules only: follower positions, cam angles, time histories (Fig. 4 and 6)", cam_flags(),
       [](const Invocation& i) { return cam_verb(i, true); }},
      {"audit", "The paper's figures (§2.1) next to tdk's, with the difference and the reason", cam_flags(), cam_audit},
  };
  c.demo = {{"run", "seed001_cam.toml", "seed001_cam"},
            {"schedule", "seed001_cam_128_72.toml", "seed001_cam_128_72"},
            {"audit", "seed001_cam.toml", "seed001_cam_audit"}};
  return c;
}

}  // namespace tdk::app

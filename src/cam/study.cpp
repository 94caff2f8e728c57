// A cam study: parse the spec, run the profile, schedules, forces, contact stress and drive, and
// check the requirements (the cam end-effector paper, Cui et al. 2022, section 2.1).
#include "tdk/cam/study.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tdk/cam/paper_audit.hpp"
#include "tdk/core/units.hpp"
#include "tdk/tray/study.hpp"

namespace tdk::cam {

using io::Bounds;
namespace u = tdk::units;
using u::to_deg;
using u::to_mm;

CamGeometry parse_geometry(io::Section s) {
  CamGeometry g;
  const auto laws = kinematics::motion_law_names();
  g.outer_diameter = s.quantity("outer_diameter_mm", u::mm, g.outer_diameter, Bounds::positive());
  g.groove_depth = s.quantity("groove_depth_mm", u::mm, g.groove_depth, Bounds::positive());
  g.groove_width = s.quantity("groove_width_mm", u::mm, g.groove_width, Bounds::positive());
  g.grooves = static_cast<int>(s.integer("grooves", g.grooves, 1, 8));
  g.lift = s.quantity("lift_mm", u::mm, g.lift, Bounds::positive());
  g.rise_angle = s.quantity("rise_angle_deg", u::deg, g.rise_angle, Bounds::open(0.0, 2.0 * u::kPi));
  g.rise_law = *kinematics::motion_law_from_string(s.choice("rise_law", laws, "harmonic"));
  g.return_law = *kinematics::motion_law_from_string(s.choice("return_law", laws, "harmonic"));
  g.ball_diameter = s.quantity("ball_diameter_mm", u::mm, g.ball_diameter, Bounds::positive());
  g.min_spacing = s.quantity("min_spacing_mm", u::mm, g.min_spacing, Bounds::positive());
  g.pressure_angle_limit =
      s.quantity("pressure_angle_limit_deg", u::deg, g.pressure_angle_limit, Bounds::open(0.0, 0.5 * u::kPi));
  // Checks across keys.
  if (g.groove_depth >= 0.5 * g.outer_diameter)
    s.problem("groove_depth_mm",
              fmt::format("groove depth {:.4g} mm reaches the cam axis (D/2 = {:.4g} mm)", u::to_mm(g.groove_depth),
                          u::to_mm(0.5 * g.outer_diameter)),
              "a groove must be shallower than the cam radius");
  if (g.ball_diameter > g.groove_width + 1e-12)
    s.problem("ball_diameter_mm",
              fmt::format("ball Ø{:.4g} mm does not fit the {:.4g} mm groove", u::to_mm(g.ball_diameter),
                          u::to_mm(g.groove_width)),
              "groove_width_mm must be at least the ball diameter");
  return g;
}

namespace {

Material parse_material(io::Section s, Material m) {
  m.name = s.string("name", m.name);
  m.E = s.quantity("youngs_modulus_MPa", u::MPa, m.E, Bounds::positive());
  m.nu = s.number("poisson_ratio", m.nu, Bounds::open(-1.0, 0.5));
  m.density = s.quantity("density_kg_per_m3", u::kg_per_m3, m.density, Bounds::non_negative());
  m.allowable = s.quantity("allowable_stress_MPa", u::MPa, m.allowable, Bounds::positive());
  return m;
}

// One spacing of a [[schedule]]: a tray (`<end>_tray`) or a number (`<end>_spacing_mm`).
std::optional<double> parse_end(io::Section s, const std::string& end, const std::vector<tray::Tray>& user,
                                tray::PitchRule rule, std::string& origin) {
  const std::string tk = end + "_tray", sk = end + "_spacing_mm";
  if (s.has(tk) && s.has(sk)) {
    s.problem(sk, fmt::format("give either {} or {}, not both", tk, sk));
    return std::nullopt;
  }
  if (s.has(tk)) {
    const std::string name = s.string(tk);
    const tray::Tray* t = tray::resolve_tray(s, tk, name, user);
    if (!t) return std::nullopt;
    auto v = tray::tray_spacing(s, tk, *t, rule);
    if (v) origin += fmt::format("{} {} ({} pitch {:.2f} mm) ", end, name, tray::to_string(rule), to_mm(*v));
    return v;
  }
  const double v = s.quantity(sk, u::mm, std::nullopt, Bounds::positive());
  origin += fmt::format("{} {:.2f} mm ", end, to_mm(v));
  return v;
}

}  // namespace

std::string schedule_slug(const std::string& name, std::size_t k) {
  std::string out;
  for (char ch : name) {
    if (std::isalnum(static_cast<unsigned char>(ch)))
      out += ch;
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? fmt::format("schedule_{}", k + 1) : out;
}

CamSpec parse_spec(io::Study& st) {
  CamSpec c;
  io::Section root = st.root();
  io::Section cs = root.section("cam");
  c.geometry = parse_geometry(cs);
  c.legacy_eq5 = cs.choice("pressure_angle_model", {"profile", "legacy_eq5"}, "profile") == "legacy_eq5";
  const auto user = tray::parse_user_trays(root);

  io::Section d = root.section("drive");
  c.speed = d.quantity("speed_r_per_min", u::r_per_min, c.speed, Bounds::positive());
  c.safety_factor = d.number("safety_factor", c.safety_factor, Bounds::closed(1.0, 100.0));
  if (d.has("motor_torque_N_mm"))
    c.motor_torque = d.quantity("motor_torque_N_mm", u::N_mm, std::nullopt, Bounds::positive());
  if (d.has("start_ramp_s")) c.start_ramp = d.quantity("start_ramp_s", u::s, std::nullopt, Bounds::positive());
  c.legacy_torque = d.choice("torque", {"moment", "legacy_2TD"}, "moment") == "legacy_2TD";

  io::Section f = root.section("forces");
  c.forces.mu = f.number("groove_friction", c.forces.mu, Bounds::closed(0.0, 2.0));
  c.forces.mu_rail = f.number("rail_friction", c.forces.mu_rail, Bounds::closed(0.0, 2.0));
  c.forces.weight = f.quantity("weight_N", u::N, c.forces.weight, Bounds::positive());
  c.forces.g = f.quantity("g_m_per_s2", u::m_per_s2, c.forces.g, Bounds::positive());
  c.slope_mode = f.choice("slope_angle", {"arctan", "legacy_arcsin"}, "arctan") == "legacy_arcsin"
                     ? SlopeAngle::kLegacyArcsin
                     : SlopeAngle::kArctan;
  c.inertia = f.boolean("inertia", c.inertia);
  if (f.has("acceleration_m_per_s2"))
    c.acceleration = f.quantity("acceleration_m_per_s2", u::m_per_s2, std::nullopt, Bounds::non_negative());

  io::Section k = root.section("contact");
  c.contact = k.choice("model", {"hertz_point", "legacy_line"}, "hertz_point") == "legacy_line"
                  ? ContactModel::kLegacyLine
                  : ContactModel::kHertzPoint;
  c.legacy_g = k.quantity("legacy_g_m_per_s2", u::m_per_s2, c.legacy_g, Bounds::positive());
  c.cam_material = parse_material(k.section("cam_material"), c.cam_material);
  c.ball_material = parse_material(k.section("ball_material"), c.ball_material);

  const auto [lo, hi] = spacing_range(c.geometry);
  for (io::Section s : root.sections("schedule")) {
    ScheduleSpec sp;
    std::string origin;
    const auto rule = tray::parse_pitch_rule(s, "pitch");
    auto from = parse_end(s, "from", user, rule, origin);
    auto to = parse_end(s, "to", user, rule, origin);
    sp.name = s.string("name", fmt::format("schedule {}", c.schedules.size() + 1));
    sp.cam_speed = c.speed;
    sp.dwell = s.quantity("dwell_s", u::s, sp.dwell, Bounds::non_negative());
    sp.dwell_before = s.quantity("dwell_before_s", u::s, sp.dwell_before, Bounds::non_negative());
    sp.dwell_after = s.quantity("dwell_after_s", u::s, sp.dwell_after, Bounds::non_negative());
    sp.return_move = s.boolean("return", sp.return_move);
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
      if (schedule_slug(c.schedules[j].name, j) == schedule_slug(sp.name, c.schedules.size()))
        s.problem("name",
                  fmt::format("schedules {} and {} would both write schedule_{}.csv", j + 1, c.schedules.size() + 1,
                              schedule_slug(sp.name, c.schedules.size())),
                  "give the schedules names that differ in their letters or digits");
    c.schedules.push_back(sp);
    c.schedule_origin.push_back(origin);
  }
  return c;
}

CamRun run(const CamSpec& c) {
  CamRun r;
  const auto& g = c.geometry;
  r.curves = groove_curves(g, 721);
  r.alpha = pressure_angle_peaks(g);
  for (const auto& s : c.schedules) r.schedules.push_back(plan_schedule(g, s));

  // The acceleration the carried mass sees: given, or the velocity jump over the drive's start
  // ramp, or the smooth cam-law peak of the schedules (a full-speed start is an impulse).
  if (c.acceleration) {
    r.acceleration = *c.acceleration;
    r.acceleration_source = "given (forces.acceleration_m_per_s2)";
  } else if (c.start_ramp) {
    double jump = 0.0;
    for (const auto& s : r.schedules) jump = std::max(jump, s.max_velocity_jump);
    r.acceleration = jump / *c.start_ramp;
    r.acceleration_source =
        fmt::format("largest velocity jump {:.3f} mm/s over the start ramp {:.4g} s", jump * 1e3, *c.start_ramp);
  } else {
    for (const auto& s : r.schedules) r.acceleration = std::max(r.acceleration, s.peaks.a);
    if (r.schedules.empty())
      r.acceleration = kinematics::peaks(g.rise_law).a * g.lift / (g.rise_angle * g.rise_angle) * c.speed * c.speed;
    r.acceleration_source = "peak of the cam law at the cam speed (velocity jumps at starts not included)";
  }

  // Forces, seed 001, eq. (2); seed 001, eq. (3); seed 001, eq. (4), at the steepest point of the profile.
  r.slope = std::tan(r.alpha[0].angle);
  ForceInputs fi = c.forces;
  fi.acceleration = c.inertia ? r.acceleration : 0.0;
  r.forces = cam_forces(slope_angle(r.slope, c.slope_mode), fi, g.grooves, mean_radius(g), g.outer_diameter);

  // Contact stress on the groove wall.
  const double Es = effective_modulus(c.cam_material, c.ball_material);
  r.contact_force = r.forces.N;
  // A self-locking groove cannot drive the follower: N is infinite and so is every contact stress
  // (never a stress computed from a stand-in force).
  const double inf = std::numeric_limits<double>::infinity();
  if (std::isfinite(r.contact_force))
    r.hertz = hertz_sphere_on_flat(r.contact_force, 0.5 * g.ball_diameter, Es);
  else
    r.hertz = {.a = inf, .p0 = inf, .delta = inf};
  r.line_stress = line_contact_stress_legacy(c.forces.weight / c.legacy_g * r.acceleration, g.groove_depth,
                                             0.5 * g.ball_diameter, Es);
  r.stress = r.forces.self_locking ? inf : c.contact == ContactModel::kHertzPoint ? r.hertz.p0 : r.line_stress;

  // Drive.
  ForceResult drive_f = r.forces;
  if (c.legacy_torque) drive_f.torque = r.forces.torque_legacy_2TD;
  r.drive = drive_check(drive_f, c.speed, c.safety_factor);

  // Requirements.
  const char* where[] = {"mean radius", "outer radius", "groove bottom"};
  const char* ids[] = {"cam.pressure_angle_mean", "cam.pressure_angle_outer", "cam.pressure_angle_inner"};
  for (int i = 0; i < 3; ++i) {
    if (i == 0 && c.legacy_eq5) {
      // seed 001, eq. (5) as printed: arctan(h/(r_m·σ)) with σ = arctan μ taken in degrees as a number.
      const double sigma_deg = to_deg(std::atan(c.forces.mu));
      const double a5 = legacy_pressure_angle_eq5(to_mm(g.lift), to_mm(mean_radius(g)), sigma_deg);
      r.checks.add(make_check(ids[i], "max pressure angle at r_m ≤ [φ] (legacy_eq5: eq. 5 as printed)", "deg",
                              to_deg(a5), -INFINITY, to_deg(g.pressure_angle_limit),
                              fmt::format("legacy: σ = {:.2f} used as a bare number; the profile gives {:.2f}°",
                                          sigma_deg, to_deg(r.alpha[0].angle))));
      continue;
    }
    r.checks.add(
        make_check(ids[i], fmt::format("max pressure angle at the {} ≤ [φ]", where[i]), "deg", to_deg(r.alpha[i].angle),
                   -INFINITY, to_deg(g.pressure_angle_limit),
                   fmt::format("r = {:.2f} mm, at φ = {:.1f}°", to_mm(r.alpha[i].radius), to_deg(r.alpha[i].phi))));
  }
  r.checks.add(make_check("cam.not_self_locking", "cos γ − μ sin γ > 0 (the groove can drive the follower)", "",
                          std::cos(r.forces.gamma) - c.forces.mu * std::sin(r.forces.gamma), 0.0, INFINITY, "eq. (3)"));
  const std::string model = c.contact == ContactModel::kHertzPoint ? "Hertz point contact" : "legacy line contact";
  for (const Material* m : {&c.cam_material, &c.ball_material}) {
    const std::string note =
        r.forces.self_locking
            ? std::string("self-locking: the groove cannot drive the follower (N infinite)")
            : fmt::format("margin {:.0f}% of the allowable", 100.0 * (m->allowable - r.stress) / m->allowable);
    r.checks.add(make_check(m == &c.cam_material ? "contact.cam_material" : "contact.ball_material",
                            fmt::format("contact stress ≤ allowable of {} ({})", m->name, model), "MPa", r.stress / 1e6,
                            -INFINITY, m->allowable / 1e6, note));
  }
  if (c.motor_torque)
    r.checks.add(make_check("drive.torque", "motor torque ≥ safety factor × cam torque", "N·mm", *c.motor_torque * 1e3,
                            r.drive.torque_required * 1e3, INFINITY));
  return r;
}

namespace {

nlohmann::json schedule_json(const Schedule& s, const std::string& origin) {
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& j : s.joints)
    joints.push_back({{"t_s", j.x},
                      {"ds_mm", to_mm(j.ds)},
                      {"dv_mm_per_s", to_mm(j.dv)},
                      {"da_m_per_s2", j.da},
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

}  // namespace

nlohmann::json to_json(const CamSpec& c, const CamRun& r, bool forces) {
  const auto& g = c.geometry;
  nlohmann::json sched = nlohmann::json::array();
  for (std::size_t i = 0; i < r.schedules.size(); ++i)
    sched.push_back(schedule_json(r.schedules[i], c.schedule_origin[i]));
  nlohmann::json j = {{"geometry",
                       {{"outer_diameter_mm", to_mm(g.outer_diameter)},
                        {"groove_depth_mm", to_mm(g.groove_depth)},
                        {"groove_width_mm", to_mm(g.groove_width)},
                        {"grooves", g.grooves},
                        {"lift_mm", to_mm(g.lift)},
                        {"rise_angle_deg", to_deg(g.rise_angle)},
                        {"rise_law", kinematics::to_string(g.rise_law)},
                        {"return_law", kinematics::to_string(g.return_law)},
                        {"mean_radius_mm", to_mm(mean_radius(g))},
                        {"spacing_range_mm", {to_mm(spacing_range(g).first), to_mm(spacing_range(g).second)}}}},
                      {"pressure_angle_deg",
                       {{"mean", to_deg(r.alpha[0].angle)},
                        {"outer", to_deg(r.alpha[1].angle)},
                        {"inner", to_deg(r.alpha[2].angle)},
                        {"limit", to_deg(g.pressure_angle_limit)}}},
                      {"schedules", sched}};
  if (forces) {
    j["forces"] = {{"slope", r.slope},
                   {"gamma_deg", to_deg(r.forces.gamma)},
                   {"acceleration_m_per_s2", r.acceleration},
                   {"rail_friction_N", r.forces.rail_friction},
                   {"inertia_N", r.forces.inertia},
                   {"normal_force_N", r.forces.N},
                   {"tangential_force_N", r.forces.T},
                   {"torque_N_mm", r.forces.torque * 1e3},
                   {"torque_legacy_2TD_N_mm", r.forces.torque_legacy_2TD * 1e3},
                   {"self_locking", r.forces.self_locking}};
    j["contact"] = {{"model", c.contact == ContactModel::kHertzPoint ? "hertz_point" : "legacy_line"},
                    {"force_N", r.contact_force},
                    {"effective_modulus_MPa", effective_modulus(c.cam_material, c.ball_material) / 1e6},
                    {"hertz_p0_MPa", r.hertz.p0 / 1e6},
                    {"hertz_radius_mm", to_mm(r.hertz.a)},
                    {"legacy_line_MPa", r.line_stress / 1e6},
                    {"stress_MPa", r.stress / 1e6}};
    j["drive"] = {{"torque_required_N_mm", r.drive.torque_required * 1e3},
                  {"speed_r_per_min", r.drive.speed / u::r_per_min.to_si},
                  {"power_W", r.drive.power},
                  {"safety_factor", r.drive.safety_factor}};
  }
  j["checks"] = r.checks.to_json();
  j["pass"] = r.checks.all_pass();

  return j;
}

std::string summary_text(const CamSpec& c, const CamRun& r, bool forces) {
  const auto& g = c.geometry;
  std::string t;
  t += fmt::format("cam D = {:.2f} mm, r_m = {:.2f} mm, lift {:.2f} mm, {} law; spacing {:.1f}–{:.1f} mm\n",
                   to_mm(g.outer_diameter), to_mm(mean_radius(g)), to_mm(g.lift), kinematics::to_string(g.rise_law),
                   to_mm(spacing_range(g).first), to_mm(spacing_range(g).second));
  t += fmt::format("max pressure angle {:.2f}° at r_m, {:.2f}° outer, {:.2f}° inner (limit {:.0f}°)\n",
                   to_deg(r.alpha[0].angle), to_deg(r.alpha[1].angle), to_deg(r.alpha[2].angle),
                   to_deg(g.pressure_angle_limit));
  for (const auto& s : r.schedules)
    t += fmt::format(
        "{}: s {:.3f} → {:.3f} mm, φ {:.2f}° → {:.2f}°, move {:.3f} s, peak v {:.3f} mm/s, "
        "a {:.4f} m/s², velocity jump {:.2f} mm/s\n",
        s.spec.name, to_mm(s.s_from), to_mm(s.s_to), to_deg(s.phi_from), to_deg(s.phi_to), s.move_time,
        to_mm(s.peaks.v), s.peaks.a, to_mm(s.max_velocity_jump));
  if (forces)
    t += fmt::format(
        "γ = {:.2f}°, N = {:.4f} N, T = {:.4f} N, torque {:.3f} N·mm (2TD legacy {:.2f}), p₀ = {:.2f} MPa, "
        "drive {:.3f} N·mm\n",
        to_deg(r.forces.gamma), r.forces.N, r.forces.T, r.forces.torque * 1e3, r.forces.torque_legacy_2TD * 1e3,
        r.hertz.p0 / 1e6, r.drive.torque_required * 1e3);
  t += r.checks.brief();

  return t;
}

}  // namespace tdk::cam

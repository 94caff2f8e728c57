// The cam end-effector paper's section 2.1 against a cam study (design-equations.md part 1). Every
// reason is built from the numbers of the study, so a study other than the paper's gets reasons
// that are true of it.
#include "tdk/cam/paper_audit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "tdk/core/text.hpp"
#include "tdk/core/units.hpp"
#include "tdk/tray/tray.hpp"

namespace tdk::cam {

using units::to_deg;
using units::to_mm;
using units::to_rad;

const std::vector<PaperFigure>& seed001_cam_figures() {
  static const std::vector<PaperFigure> f = {
      {"cam.mean_radius", 10.0, 0.005, false, "the printed precision"},
      {"cam.lift", 12.5, 0.005, false, "the printed precision"},
      {"cam.max_slope", 0.625, 5e-4, false, "the printed precision"},
      {"cam.slope_angle", 38.7, 0.05, false, "the printed precision"},
      {"cam.torque_2TD_paper", 14.76, 0.015, true, "the paper rounded N and the bracket"},
      {"cam.torque_2TD", 14.76, 0.015, true, "the paper rounded N and the bracket"},
      {"cam.torque", 14.76, 0.015, true, "the paper rounded N and the bracket"},
      {"cam.friction_angle", 14.03, 0.01, false, "the printed precision"},
      {"cam.pressure_angle_eq5_legacy", 5.1, 0.05, false, "the printed precision"},
      {"cam.pressure_angle_mean", 5.1, 0.05, false, "the printed precision"},
      {"cam.harmonic_peak_acceleration", 7.59, 0.005, false, "the printed precision"},  // Table 2, 72 → 50
      {"cam.table2_acceleration_128_72", 5.39, 0.005, false, "the printed precision"},
      {"cam.table2_acceleration_128_50", 3.68, 0.005, false, "the printed precision"},
      {"cam.table2_stress_72_50", 10.73, 0.005, false, "the printed precision"},
      {"cam.table2_stress_128_72", 9.04, 0.005, false, "the printed precision"},
      {"cam.table2_stress_128_50", 7.47, 0.005, false, "the printed precision"},
      {"cam.hertz_table2", 10.73, 0.005, false, "the printed precision"},
      {"cam.velocity_jump_s2_5", 7.7, 0.02, true, "reading the ADAMS start spike off Fig. 6"},
      {"cam.velocity_jump_s7_5", 9.5, 0.02, true, "reading the ADAMS start spike off Fig. 6"},
      {"cam.velocity_jump_72_50", -7.9, 0.02, true, "reading the ADAMS start spike off Fig. 6"},
      // 2 × the follower steps 5 / 5 / 10 mm of Table 2.
      {"cam.spacing_step_72_50", 10.0, 0.005, false, "the printed precision"},
      {"cam.spacing_step_128_72", 10.0, 0.005, false, "the printed precision"},
      {"cam.spacing_step_128_50", 20.0, 0.005, false, "the printed precision"},
  };
  return f;
}

double legacy_pressure_angle_eq5(double h, double r_m, double sigma_deg) {
  return std::atan(h / (r_m * sigma_deg));  // seed 001, eq. (5), σ as printed (degrees as a number)
}

namespace {

const PaperFigure& figure(const std::string& id) {
  for (const auto& f : seed001_cam_figures())
    if (f.id == id) return f;
  throw std::logic_error("no paper figure " + id);
}

// "agrees within 1.5 % (the paper rounded N and the bracket): +1.3 %" or "differs by +21.0 %, more
// than the 1.5 % that the paper rounded N and the bracket allows".
std::string agreement(const PaperFigure& f, double computed, const std::string& unit) {
  const double d = computed - f.value;
  const double tol = f.relative ? f.tolerance * std::fabs(f.value) : f.tolerance;
  const std::string tol_text = f.relative ? fmt::format("{:g} %", 100.0 * f.tolerance)
                                          : fmt::format("{:g}{}{}", tol, unit.empty() ? "" : " ", unit);
  const std::string diff = f.relative ? signed_fixed(100.0 * d / std::fabs(f.value), 1) + " %"
                                      : signed_general(d, 3) + (unit.empty() ? "" : " ") + unit;
  if (std::fabs(d) <= tol) return fmt::format("agrees within {} ({}): {}", tol_text, f.why, diff);
  return fmt::format("differs by {}, more than the {} that {} allows", diff, tol_text, f.why);
}

// A row against the paper's figure `id`: verdict from the figure's tolerance, reason = `because`
// followed by the agreement built from the numbers.
AuditRow compare(const std::string& id, std::string quantity, std::string unit, double computed,
                 const std::string& because, Verdict when_differs = Verdict::kDiffers) {
  const PaperFigure& f = figure(id);
  const double tol = f.relative ? f.tolerance * std::fabs(f.value) : f.tolerance;
  AuditRow r = audit_compare(id, std::move(quantity), unit, f.value, computed, tol, "");
  if (r.verdict == Verdict::kDiffers) r.verdict = when_differs;
  r.reason = because.empty() ? agreement(f, computed, unit) : because + "; " + agreement(f, computed, unit);
  return r;
}

AuditRow derived(std::string id, std::string quantity, std::string unit, double computed, std::string reason,
                 Verdict v = Verdict::kDerived, std::string paper_text = {}) {
  return {std::move(id),     std::move(quantity),  std::move(unit), std::nullopt, computed, v,
          std::move(reason), std::move(paper_text)};
}

}  // namespace

Audit seed001_cam_audit(const CamSpec& spec) {
  const CamGeometry& g = spec.geometry;
  const ForceInputs& in = spec.forces;
  const std::string law = kinematics::to_string(g.rise_law);
  Audit a;
  a.source = "Cui et al. 2022 (the cam end-effector paper), §2.1: cylindrical cam, forces, contact stress";
  const double rm = mean_radius(g);
  const auto prof = profile(g);

  // Geometry and seed 001, eq. (1).
  a.add(compare("cam.mean_radius", "mean radius r_m = D/2 − depth/2", "mm", to_mm(rm),
                fmt::format("{:.4g} − {:.4g} mm; x in eq. (1) is arc length at r_m", to_mm(outer_radius(g)),
                            to_mm(0.5 * g.groove_depth))));
  a.add(compare("cam.lift", "s at the end of the rise (eq. 1)", "mm", to_mm(prof.at(g.rise_angle).s),
                fmt::format("the rise ends at φ = {:.4g}°", to_deg(g.rise_angle))));
  const auto pk = pressure_angle_peaks(g);
  const double k = std::tan(pk[0].angle);  // the steepest slope ds/dx at r_m
  a.add(compare("cam.max_slope", fmt::format("max slope ds/dx at r_m ({} law)", law), "", k, ""));
  const std::string arcsin = k <= 1.0 ? fmt::format("arcsin {:.4g} = {:.2f}°", k, to_deg(std::asin(k)))
                                      : fmt::format("arcsin {:.4g} is undefined", k);
  a.add(compare("cam.slope_angle", "slope angle γ_max", "deg", to_deg(std::atan(k)),
                fmt::format("γ = arctan {:.4g} = {:.2f}°; {} (forces.slope_angle = \"legacy_arcsin\")", k,
                            to_deg(std::atan(k)), arcsin)));

  // seed 001, eq. (3); seed 001, eq. (4) at the paper's γ = 38.7°, then at the profile's γ.
  ForceInputs f0 = in;
  f0.acceleration = 0.0;
  const double gamma_paper = to_rad(figure("cam.slope_angle").value);
  const ForceResult fp = cam_forces(gamma_paper, f0, g.grooves, rm, g.outer_diameter);
  const std::string inputs = fmt::format("μ = {:g}, μ′ = {:g}, G = {:g} N", in.mu, in.mu_rail, in.weight);
  a.add(derived("cam.normal_force_paper", "N at the paper's γ = 38.7° (eq. 3)", "N", fp.N, inputs));
  a.add(derived("cam.tangential_force_paper", "T at γ = 38.7° (eq. 3)", "N", fp.T, ""));
  a.add(compare("cam.torque_2TD_paper", "M_max = 2TD at γ = 38.7° (eq. 4)", "N·mm", fp.torque_legacy_2TD * 1e3,
                fmt::format("2 · {:.4g} N · {:.4g} mm", fp.T, to_mm(g.outer_diameter))));
  const double gamma = std::atan(k);
  const ForceResult fc = cam_forces(gamma, f0, g.grooves, rm, g.outer_diameter);
  a.add(compare("cam.torque_2TD", fmt::format("2TD at γ = {:.2f}° (eq. 4, legacy form)", to_deg(gamma)), "N·mm",
                fc.torque_legacy_2TD * 1e3, "the same formula at the profile's γ"));
  a.add(compare("cam.torque", fmt::format("torque {}·T·r_m at γ = {:.2f}°", g.grooves, to_deg(gamma)), "N·mm",
                fc.torque * 1e3,
                fmt::format("T acts at the contact radius r_m; 2TD multiplies by the outer diameter and gives {:.2f}× "
                            "this moment",
                            fc.torque_legacy_2TD / fc.torque),
                Verdict::kModel));
  const double sigma_deg = to_deg(std::atan(in.mu));
  a.add(compare("cam.friction_angle", "friction angle σ = arctan μ", "deg", sigma_deg,
                fmt::format("σ = arctan {:g} = {:.2f}°", in.mu, sigma_deg)));

  // Eq. (5) and the pressure angle.
  const double eq5 = to_deg(legacy_pressure_angle_eq5(to_mm(g.lift), to_mm(rm), sigma_deg));
  const double eq5_rad = to_deg(std::atan(to_mm(g.lift) / (to_mm(rm) * std::atan(in.mu))));
  a.add(compare("cam.pressure_angle_eq5_legacy",
                fmt::format("eq. (5) as printed, σ = {:.2f} as a bare number", sigma_deg), "deg", eq5,
                fmt::format("σ in degrees used as a number; with σ in rad eq. (5) gives {:.1f}°", eq5_rad)));
  const double limit = to_deg(g.pressure_angle_limit);
  a.add(compare("cam.pressure_angle_mean", fmt::format("max pressure angle at r_m ({} law)", law), "deg",
                to_deg(pk[0].angle),
                fmt::format("tan α = max|ds/dφ|/r_m = {:.4g}; {} the paper's own [φ] = {:.0f}°", k,
                            to_deg(pk[0].angle) > limit ? "exceeds" : "within", limit)));
  a.add(derived("cam.pressure_angle_outer", "max pressure angle at the outer radius", "deg", to_deg(pk[1].angle),
                fmt::format("r = {:.2f} mm", to_mm(pk[1].radius))));
  a.add(derived("cam.pressure_angle_inner", "max pressure angle at the groove bottom", "deg", to_deg(pk[2].angle),
                fmt::format("r = {:.2f} mm", to_mm(pk[2].radius))));

  // Table 2: accelerations and contact stress, with the study's legacy g.
  const double a_law =
      kinematics::peaks(g.rise_law).a * g.lift / (g.rise_angle * g.rise_angle) * spec.speed * spec.speed;
  const char* cases[] = {"72_50", "128_72", "128_50"};
  const std::string acc_ids[] = {"cam.harmonic_peak_acceleration", "cam.table2_acceleration_128_72",
                                 "cam.table2_acceleration_128_50"};
  double acc[3], lo = INFINITY, hi = 0.0;
  for (int i = 0; i < 3; ++i) {
    acc[i] = figure(acc_ids[i]).value;
    lo = std::min(lo, acc[i] / a_law);
    hi = std::max(hi, acc[i] / a_law);
  }
  a.add(compare(acc_ids[0], fmt::format("peak acceleration of the {} law at the cam speed", law), "m/s²", a_law,
                fmt::format("Table 2's {:g}/{:g}/{:g} m/s² are {:.0f}–{:.0f}× the cam law: ADAMS spikes at the "
                            "full-speed starts (velocity jumps), set by solver step and contact stiffness",
                            acc[0], acc[1], acc[2], lo, hi)));
  const double Es = effective_modulus(spec.cam_material, spec.ball_material);
  const double m_legacy = in.weight / spec.legacy_g;
  double line[3];
  for (int i = 0; i < 3; ++i) {
    line[i] = line_contact_stress_legacy(m_legacy * acc[i], g.groove_depth, 0.5 * g.ball_diameter, Es);
    a.add(compare(
        fmt::format("cam.table2_stress_{}", cases[i]),
        fmt::format("Table 2 contact stress at a = {:g} m/s² (legacy line contact, g = {:g})", acc[i], spec.legacy_g),
        "MPa", line[i] / 1e6, "line contact F = (G/g)·a, b = groove depth, ρ = ball radius; N left out"));
  }
  const HertzPoint hs = hertz_sphere_on_flat(fp.N, 0.5 * g.ball_diameter, Es);
  a.add(derived("cam.hertz_static", fmt::format("Hertz point contact p₀ at N = {:.3f} N (ball on flat wall)", fp.N),
                "MPa", hs.p0 / 1e6, fmt::format("E* = {:.0f} MPa", Es / 1e6), Verdict::kModel));
  const HertzPoint hd = hertz_sphere_on_flat(m_legacy * acc[0] + fp.N, 0.5 * g.ball_diameter, Es);
  const double allow = spec.cam_material.allowable;
  a.add(
      compare("cam.hertz_table2", fmt::format("Hertz p₀ at F = m·{:g} + N", acc[0]), "MPa", hd.p0 / 1e6,
              fmt::format("point contact is {:.1f}× the line-contact figure; margin to the {}'s {:.0f} MPa is {:.0f}%",
                          hd.p0 / line[0], spec.cam_material.name, allow / 1e6, 100.0 * (allow - hd.p0) / allow),
              Verdict::kModel));

  // Fig. 6: the velocity at each full-speed start.
  const double v25 = prof.at(angle_for_lift(g, std::min(0.0025, g.lift))).v * spec.speed * 1e3;
  const double v75 = prof.at(angle_for_lift(g, std::min(0.0075, g.lift))).v * spec.speed * 1e3;
  a.add(compare("cam.velocity_jump_s2_5", "velocity at the start from s = 2.5 mm (128-cell)", "mm/s", v25,
                "the cam law at the cam speed"));
  a.add(compare("cam.velocity_jump_s7_5", "velocity at s = 7.5 mm (72-cell)", "mm/s", v75,
                "the cam law at the cam speed"));
  a.add(compare("cam.velocity_jump_72_50", "start velocity of 72 → 50", "mm/s", v75,
                fmt::format("the 72 → 50 move starts at s = 7.5 mm, where the cam law gives {:.2f} mm/s", v75)));

  // The spacing steps the cam gives against the pitch steps of 540 × 280 trays (design-equations.md
  // part 1, row 20): the cam's equal steps are twice the follower steps of Table 2.
  const std::pair<const char*, const char*> pairs[] = {{"cn72", "cn50"}, {"cn128", "cn72"}, {"cn128", "cn50"}};
  for (const auto& [from, to] : pairs) {
    const auto ps = tray::pitch_step(*tray::find_tray(from), *tray::find_tray(to));
    const std::string id = fmt::format("cam.spacing_step_{}_{}", from + 2, to + 2);
    const double paper = figure(id).value;
    a.add(compare(id, fmt::format("spacing step {} → {} (540 × 280 pitch, long side)", from + 2, to + 2), "mm",
                  to_mm(ps.step_long),
                  fmt::format("the cam's equal steps miss the tray pitch step by {} mm (short side {:.2f})",
                              signed_fixed(paper - to_mm(ps.step_long), 2), to_mm(ps.step_short))));
  }
  return a;
}

}  // namespace tdk::cam

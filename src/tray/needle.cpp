// Finger and needle geometry against a tray cell (seed 001, §2.2; seed 001, eq. (6); seed 001, eq. (7); seed 001, eq.
// (8); seed 001, eq. (9); seed 001, eq. (10)).
#include "tdk/tray/needle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"

namespace tdk::tray {

using units::to_deg;
using units::to_mm;
constexpr double kHalfPi = std::numbers::pi / 2.0;
using tdk::units::kInf;

const char* to_string(EntryConvention c) {
  switch (c) {
    case EntryConvention::kHorizontal: return "horizontal";
    case EntryConvention::kVertical: return "vertical";
    case EntryConvention::kWall: return "wall";
  }
  return "?";
}

EntryRange entry_angle_range(double theta, double eps, double h_z) {
  TDK_ASSERT(theta >= 0.0 && theta < kHalfPi && eps > 0.0 && h_z > 0.0);
  // seed 001, eq. (8): l_AB = ε, l_BC = h_z/cos θ, angle B = 90° − θ; the law of cosines gives
  // l_AC, then the angle at C, which is β_max − β_min (λ = 90° + θ − C).
  EntryRange r;
  r.theta = theta;
  r.l_AB = eps;
  r.l_BC = h_z / std::cos(theta);
  r.l_AC = std::sqrt(eps * eps + r.l_BC * r.l_BC - 2.0 * eps * r.l_BC * std::cos(kHalfPi - theta));
  const double cosC = (r.l_AC * r.l_AC + r.l_BC * r.l_BC - eps * eps) / (2.0 * r.l_AC * r.l_BC);
  r.angle_C = std::acos(std::clamp(cosC, -1.0, 1.0));
  r.lambda = kHalfPi + theta - r.angle_C;
  r.beta_min = kHalfPi - theta;
  r.beta_max = 2.0 * kHalfPi - r.lambda;
  return r;
}

double beta_from_horizontal(double angle, EntryConvention c, double theta) {
  switch (c) {
    case EntryConvention::kHorizontal: return angle;
    case EntryConvention::kVertical: return kHalfPi - angle;
    case EntryConvention::kWall: return kHalfPi - theta + angle;
  }
  return angle;
}

double tip_opening(double d1, double alpha, double h_k) { return d1 - 2.0 * h_k * std::tan(0.5 * alpha); }

double wall_contact_depth(double theta, double tilt_from_vertical, double eps) {
  const double d = std::tan(theta) - std::tan(tilt_from_vertical);
  return d > 0.0 ? eps / d : kInf;
}

NeedleFit check_needle(const Finger& f, const Tray& t, const NeedleOptions& o) {
  TDK_ASSERT(t.has_cell_geometry());
  const double l1 = *t.cell_top, l2 = *t.cell_bottom, hk = *t.depth;
  NeedleFit r;
  r.tray = t.name;
  r.theta_computed = ridge_angle(t);
  r.theta = (o.ridge == RidgeSource::kMeasured && t.ridge_measured) ? *t.ridge_measured : r.theta_computed;
  const std::string theta_src =
      (o.ridge == RidgeSource::kMeasured && t.ridge_measured) ? "measured" : "eq. (7) from top, bottom and depth";
  const double hz = f.insertion_depth ? *f.insertion_depth : hk;
  r.range = entry_angle_range(r.theta, f.edge_distance, hz);
  r.beta = beta_from_horizontal(f.entry_angle, f.convention, r.theta);
  r.tip_opening = tip_opening(f.root_opening, f.included_angle, hk);
  r.alpha_for_tip = 2.0 * std::atan((f.root_opening - l2) / (2.0 * hk));
  r.wall_contact_depth = wall_contact_depth(r.theta, kHalfPi - r.beta, f.edge_distance);

  // Eq. (6): openings.
  r.checks.add(make_check("needle.root_opening", "root opening d1 < cell top l1 (eq. 6)", "mm", to_mm(f.root_opening),
                          -kInf, to_mm(l1)));
  r.checks.add(make_check("needle.tip_opening", "tip opening d2 < cell bottom l2 (eq. 6)", "mm", to_mm(r.tip_opening),
                          -kInf, to_mm(l2),
                          fmt::format("d2 = d1 − 2·h_k·tan(α/2) (assumed; the paper gives no d2); needs α ≥ {:.2f}°",
                                      to_deg(r.alpha_for_tip))));
  // Eq. (7): included angle against the ridge angle.
  r.checks.add(make_check("needle.included_angle", "included angle α ≥ ridge angle θ (eq. 7)", "deg",
                          to_deg(f.included_angle), to_deg(r.theta), kInf, "θ " + theta_src));
  // Eq. (8): the entry angle inside the triangle's range (compared from the horizontal).
  r.checks.add(make_check(
      "needle.entry_angle", "entry angle β in [β_min, β_max] (eq. 8, from horizontal)", "deg", to_deg(r.beta),
      to_deg(r.range.beta_min), to_deg(r.range.beta_max),
      fmt::format("given {:.2f}° from the {}; range from vertical {:.2f}–{:.2f}°, to the wall 0–{:.2f}°; {}",
                  to_deg(f.entry_angle), to_string(f.convention), 90.0 - to_deg(r.range.beta_max),
                  90.0 - to_deg(r.range.beta_min), to_deg(r.range.angle_C),
                  std::isfinite(r.wall_contact_depth)
                      ? fmt::format("the needle meets the wall at {:.1f} mm depth", to_mm(r.wall_contact_depth))
                      : std::string("the needle never meets the wall"))));
  // Eq. (9): insertion depth and needle length.
  r.checks.add(make_check("needle.insertion_depth", "insertion depth h_z ≤ cell depth h_k (eq. 9)", "mm", to_mm(hz),
                          -kInf, to_mm(hk)));
  const double cos_a = std::cos(f.included_angle);
  r.length_limit = o.length_form == NeedleLengthForm::kPrinted ? hk * cos_a : hk / cos_a;
  if (f.needle_length)
    r.checks.add(make_check("needle.length", "needle length l ≤ eq. (9) bound", "mm", to_mm(*f.needle_length), -kInf,
                            to_mm(r.length_limit),
                            o.length_form == NeedleLengthForm::kPrinted ? "l/cos α = h_z ≤ h_k as printed"
                                                                        : "geometric form l·cos α ≤ h_k"));
  // Eq. (10): l₂/2 < d₃/sin β + ε < l₂, for every β of the admissible range and at the finger's β.
  const double c_lo = 0.5 * l2 - f.edge_distance, c_hi = l2 - f.edge_distance;
  const double s_min = std::sin(r.range.beta_min), s_max = std::sin(r.range.beta_max);
  r.d3_lo = std::max(c_lo * s_min, c_lo * s_max);
  r.d3_hi = std::min(c_hi * s_min, c_hi * s_max);
  r.d3_lo_beta = c_lo * std::sin(r.beta);
  r.d3_hi_beta = c_hi * std::sin(r.beta);
  r.checks.add(make_check("needle.spacing_range", "needle spacing d3 in the eq. (10) window for every admissible β",
                          "mm", to_mm(f.needle_spacing), to_mm(r.d3_lo), to_mm(r.d3_hi)));
  r.checks.add(make_check("needle.spacing_at_beta", "needle spacing d3 in the eq. (10) window at the finger's β", "mm",
                          to_mm(f.needle_spacing), to_mm(r.d3_lo_beta), to_mm(r.d3_hi_beta)));
  return r;
}

namespace {
std::string failed_ids(const NeedleFit& a, const NeedleFit& b) {
  std::string s;
  for (const NeedleFit* f : {&a, &b})
    for (const auto& c : f->checks.checks)
      if (!c.pass) s += (s.empty() ? "" : ", ") + f->tray + " " + c.id.substr(7);
  return s;
}
}  // namespace

Audit seed001_needle_audit(const Finger& f, const Tray* t72, const Tray* t128) {
  Audit a;
  a.source = "Cui et al. 2022 (the cam end-effector paper), §2.2: finger and needles";
  if (!t72) t72 = find_tray("seed001_72");
  if (!t128) t128 = find_tray("seed001_128");
  const NeedleOptions paper_theta{RidgeSource::kMeasured, NeedleLengthForm::kPrinted};
  const NeedleFit c72 = check_needle(f, *t72, {}), c128 = check_needle(f, *t128, {});
  const NeedleFit p72 = check_needle(f, *t72, paper_theta), p128 = check_needle(f, *t128, paper_theta);
  const double alpha = to_deg(f.included_angle);
  auto cell = [](const Tray& t) {
    return fmt::format("{:g}/{:g}/{:g} mm", to_mm(*t.cell_top), to_mm(*t.cell_bottom), to_mm(*t.depth));
  };
  auto measured = [](const NeedleFit& p) { return to_deg(p.theta); };

  // Eq. (7): the ridge angle, and α against it.
  for (const auto& [fit, paper_fit, t, paper, id] :
       {std::tuple{&c72, &p72, t72, 11.2, "72"}, std::tuple{&c128, &p128, t128, 11.9, "128"}})
    a.add(audit_compare(fmt::format("needle.ridge_angle_{}", id), fmt::format("ridge angle θ, {} (eq. 7)", t->name),
                        "deg", paper, to_deg(fit->theta_computed), 0.05,
                        fmt::format("eq. (7) with {} gives {:.2f}°; the paper's {:g}° is a measured value "
                                    "(the tray's measured θ: {:.2f}°)",
                                    cell(*t), to_deg(fit->theta_computed), paper, measured(*paper_fit))));
  const double margin72 = to_deg(f.included_angle - c72.theta_computed);
  const double margin128 = to_deg(f.included_angle - c128.theta_computed);
  a.add({"needle.included_angle_margin", fmt::format("α − θ for α = {:g}° (eq. 7 needs ≥ 0), {}", alpha, t72->name),
         "deg", std::nullopt, margin72, std::min(margin72, margin128) >= 0.0 ? Verdict::kAgrees : Verdict::kDiffers,
         fmt::format("α = {:g}° against θ = {:.2f}/{:.2f}° measured and {:.2f}/{:.2f}° by eq. (7): margin {:+.2f}° "
                     "({}), {:+.2f}° ({})",
                     alpha, measured(p72), measured(p128), to_deg(c72.theta_computed), to_deg(c128.theta_computed),
                     margin72, t72->name, margin128, t128->name),
         "α = 10° chosen as satisfying eq. (7)"});

  // Eq. (6): the openings.
  const double root128 = to_mm(*t128->cell_top - f.root_opening), root72 = to_mm(*t72->cell_top - f.root_opening);
  a.add({"needle.root_margin_128", "d1 margin to the 128-cell top (eq. 6)", "mm", std::nullopt, root128,
         Verdict::kDerived,
         fmt::format("d1 = {:g} mm against the {:g} mm top: margin {:+.2f} mm ({:+.2f} mm on {})",
                     to_mm(f.root_opening), to_mm(*t128->cell_top), root128, root72, t72->name),
         ""});
  const bool tip_fits = c128.tip_opening < *t128->cell_bottom;
  a.add(
      {"needle.tip_opening_128",
       fmt::format("tip opening d2 on {} (bottom {:g} mm)", t128->name, to_mm(*t128->cell_bottom)), "mm", std::nullopt,
       to_mm(c128.tip_opening), tip_fits ? Verdict::kAgrees : Verdict::kDiffers,
       fmt::format("d2 = d1 − 2h_k tan(α/2) = {:.2f} mm {} the {:g} mm bottom{}", to_mm(c128.tip_opening),
                   tip_fits ? "<" : "≥", to_mm(*t128->cell_bottom),
                   tip_fits ? std::string() : fmt::format(": this tray needs α ≥ {:.2f}°", to_deg(c128.alpha_for_tip))),
       "compatible with 72- and 128-cell trays"});

  // Eq. (8): the entry-angle range at the measured θ.
  const std::string tri = fmt::format("triangle ABC solved; ε = {:g} mm, h_z = h_k", to_mm(f.edge_distance));
  for (const auto& [p, t, id] : {std::tuple{&p72, t72, "72"}, std::tuple{&p128, t128, "128"}}) {
    a.add({fmt::format("needle.beta_min_{}", id), fmt::format("β_min, {} (eq. 8, paper θ, from horizontal)", t->name),
           "deg", std::nullopt, to_deg(p->range.beta_min), Verdict::kDerived,
           fmt::format("90° − θ = 90° − {:.2f}°", to_deg(p->theta)), ""});
    a.add({fmt::format("needle.beta_max_{}", id), fmt::format("β_max, {} (eq. 8, paper θ, from horizontal)", t->name),
           "deg", std::nullopt, to_deg(p->range.beta_max), Verdict::kDerived, tri, ""});
  }
  const double bmin = to_deg(p72.range.beta_min), bmax = to_deg(p72.range.beta_max), e = to_deg(f.entry_angle);
  auto in = [&](double lo, double hi) { return e >= lo && e <= hi; };
  const bool ok = in(90.0 - bmax, 90.0 - bmin) && f.convention == EntryConvention::kVertical;
  a.add({"needle.entry_angle_wall_depth_72",
         fmt::format("depth where the {:g}° needle (from the {}) meets the {} wall", e, to_string(f.convention),
                     t72->name),
         "mm", std::nullopt, to_mm(p72.wall_contact_depth), ok ? Verdict::kAgrees : Verdict::kDiffers,
         fmt::format("{:g}° is {} β's range from the horizontal ({:.2f}–{:.2f}°), {} it from the vertical "
                     "({:.2f}–{:.2f}°) and {} the range to the wall (0–{:.2f}°)",
                     e, in(bmin, bmax) ? "inside" : "outside", bmin, bmax,
                     in(90.0 - bmax, 90.0 - bmin) ? "inside" : "outside", 90.0 - bmax, 90.0 - bmin,
                     in(0.0, bmax - bmin) ? "inside" : "outside", bmax - bmin),
         "entry angle 4° (optimum)"});

  // Eq. (9) and (10): the needle length and the spacing window.
  const double cos_a = std::cos(f.included_angle);
  for (const auto& [p, t, id] : {std::tuple{&p72, t72, "72"}, std::tuple{&p128, t128, "128"}})
    a.add(
        {fmt::format("needle.length_limit_{}", id), fmt::format("needle length bound, {} (eq. 9 as printed)", t->name),
         "mm", std::nullopt, to_mm(p->length_limit), Verdict::kDerived,
         fmt::format("l ≤ h_k cos α; the geometric form l ≤ h_k/cos α gives {:.2f} mm", to_mm(*t->depth) / cos_a), ""});
  const double d3 = to_mm(f.needle_spacing);
  for (const auto& [p, t, id] : {std::tuple{&p72, t72, "72"}, std::tuple{&p128, t128, "128"}}) {
    a.add({fmt::format("needle.d3_lo_{}", id),
           fmt::format("d3 window lower end, {} (eq. 10, all admissible β)", t->name), "mm", std::nullopt,
           to_mm(p->d3_lo), Verdict::kDerived,
           fmt::format("the chosen d3 = {:g} mm is {:+.2f} mm from it", d3, d3 - to_mm(p->d3_lo)), ""});
    a.add({fmt::format("needle.d3_hi_{}", id), fmt::format("d3 window upper end, {}", t->name), "mm", std::nullopt,
           to_mm(p->d3_hi), Verdict::kDerived,
           fmt::format("the chosen d3 = {:g} mm is {:+.2f} mm from it", d3, to_mm(p->d3_hi) - d3), ""});
  }
  const std::size_t fails = c72.checks.failures() + c128.checks.failures();
  a.add({"needle.failures", fmt::format("failed constraints, the finger on {} + {} (eq. 6–10)", t72->name, t128->name),
         "", std::nullopt, static_cast<double>(fails), fails ? Verdict::kDiffers : Verdict::kAgrees,
         fails ? "not met: " + failed_ids(c72, c128) : std::string("every constraint met"), "meets all requirements"});
  return a;
}

}  // namespace tdk::tray

// The planetary summaries as JSON, in mm and degrees.
#include "tdk/planetary/summary.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "tdk/core/units.hpp"

namespace tdk::planetary {

using units::to_deg;
using units::to_mm;

namespace {
nlohmann::json mm2(const Vec2& v) { return {to_mm(v.x()), to_mm(v.y())}; }

nlohmann::json chain_json(const ChainSummary& c) {
  return {{"objective", c.F * 1e12},
          {"objective_unit", "mm^4"},
          {"fixed_pivot_mm", mm2(c.A)},
          {"moving_pivot_mm", mm2(c.B1)},
          {"L1_mm", to_mm(c.L11)},
          {"L2_mm", to_mm(c.L2)},
          {"L1_mean_mm", to_mm(c.L1_mean)},
          {"L1_std_mm", to_mm(c.L1_std)},
          {"L1_min_mm", to_mm(c.L1_min)},
          {"L1_max_mm", to_mm(c.L1_max)},
          {"carrier_angle_deg", to_deg(c.theta11)},
          {"arm_angle_deg", to_deg(c.theta21)},
          {"length_objective_mm2", c.length_objective * 1e6},
          {"length_variance_mm2", c.length_variance * 1e6}};
}

nlohmann::json defects_json(const std::vector<Defect>& defects) {
  nlohmann::json dj = nlohmann::json::array();
  for (const auto& d : defects)
    dj.push_back({{"kind", d.kind}, {"from", d.from + 1}, {"to", d.to + 1}, {"message", d.message}});
  return dj;
}

nlohmann::json spread_json(const Spread& s, double f) {
  return nlohmann::json{{"mean", s.mean * f}, {"std", s.std * f}, {"min", s.min * f}, {"max", s.max * f}};
}

nlohmann::json metrics_json(const Metrics& m) {
  return {{"picking_angle_deg", to_deg(m.picking_angle)},
          {"pushing_angle_deg", to_deg(m.pushing_angle)},
          {"angle_difference_deg", to_deg(m.angle_difference)},
          {"picking_depth_mm", to_mm(m.picking_depth)},
          {"gearbox_radius_mm", to_mm(m.gearbox_radius)},
          {"surface_y_mm", to_mm(m.surface_y)},
          {"lowest_y_mm", to_mm(m.lowest_y)},
          {"planting_depth_mm", to_mm(m.planting_depth)},
          {"hole_width_mm", to_mm(m.hole_width)},
          {"quick_return_K", m.quick_return},
          {"peak_down_speed_m_per_s", m.peak_down_speed},
          {"speed_at_lowest_m_per_s", m.speed_at_lowest},
          {"spacing_mm", to_mm(m.spacing)},
          {"uprightness_deg", to_deg(m.uprightness)},
          {"tray_clearance_mm", to_mm(m.tray_clearance)}};
}

nlohmann::json gears_json(const StudySpec& s, const DesignRun& r) {
  const TrainGears& g = r.gears;
  const auto curves = pitch_curves(g);
  nlohmann::json cut = nlohmann::json::array();
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const auto& c = r.cutting[k];
    cut.push_back({{"gear", gear_names()[k]},
                   {"teeth", c.teeth},
                   {"perimeter_mm", to_mm(curves[k]->perimeter())},
                   {"min_convex_radius_mm", to_mm(c.min_convex_radius)},
                   {"undercut_limit_mm", to_mm(c.undercut_limit)},
                   {"undercut", c.undercut},
                   {"concave_parts", c.concave_ranges.size()},
                   {"min_concave_radius_mm", to_mm(c.min_concave_radius)}});
  }
  const bool closes =
      r.verdict.at(CheckId::kGear2Closure).check.pass && r.verdict.at(CheckId::kPlanetClosure).check.pass;
  return {{"k_s", g.ks},
          {"split", s.gears.split == Split::kLegacyKs1 ? "legacy_ks1" : "closing"},
          {"closes", closes},
          {"gear2_turn_deg", to_deg(g.stage1.driven.turn)},
          {"planet_turn_deg", to_deg(g.stage2.driven.turn)},
          {"gear2_turn_with_ks1_deg", to_deg(g.gear2_turn_ks1)},
          {"a12_mm", to_mm(r.design.a12)},
          {"a34_mm", to_mm(r.design.stage2_distance())},
          {"cutting", cut}};
}

nlohmann::json tolerance_json(const StudySpec& s, const ToleranceResult& tr) {
  const double deg = 180 / std::numbers::pi;
  std::vector<double> changes;
  for (double a : tr.load.change_alpha) changes.push_back(a * deg);
  return {{"runs", tr.runs},
          {"backlash_mm", to_mm(s.tolerance.backlash)},
          {"center_distance_error_mm", to_mm(s.tolerance.center_distance_error)},
          {"planting_depth_mm", spread_json(tr.planting_depth, 1e3)},
          {"hole_width_mm", spread_json(tr.hole_width, 1e3)},
          {"pushing_angle_deg", spread_json(tr.pushing_angle, deg)},
          {"picking_angle_deg", spread_json(tr.picking_angle, deg)},
          {"uprightness_deg", spread_json(tr.uprightness, deg)},
          {"pressure_angle_deg", to_deg(s.tolerance.pressure_angle)},
          {"arm_mass_kg", s.tolerance.arm_mass},
          {"planet_gap_deg", to_deg(tr.nominal_gap)},
          {"flank_changes", tr.load.change_alpha.size()},
          {"flank_change_carrier_deg", changes}};
}

nlohmann::json residuals_json(const BuildableResult& b) {
  nlohmann::json rj = nlohmann::json::array();
  for (std::size_t i = 0; i < b.residuals.size(); ++i) {
    const auto& p = b.residuals[i];
    rj.push_back({{"pose", pose_name(i)},
                  {"alpha_deg", to_deg(p.alpha)},
                  {"position_error_mm", to_mm(p.position_error)},
                  {"angle_error_deg", to_deg(p.angle_error)}});
  }
  return rj;
}
}  // namespace

nlohmann::json to_json(const StudySpec& s, const PaperRun& r) {
  const auto& q = s.poses;
  const ChainSummary& c = r.synthesis.chain;
  const RelativeAngles& ra = r.angles;
  nlohmann::json j = chain_json(c);
  j["method"] = "paper";
  j["buildable"] = r.buildable();
  j["evaluations"] = r.synthesis.evaluations;
  j["defects"] = defects_json(r.defects);
  nlohmann::json pj = nlohmann::json::array();
  for (std::size_t i = 0; i < q.size(); ++i)
    pj.push_back({{"pose", pose_name(i)},
                  {"carrier_angle_deg", to_deg(ra.theta1[i])},
                  {"arm_angle_deg", to_deg(ra.theta2[i])},
                  {"alpha_deg", to_deg(ra.alpha[i])},
                  {"psi_deg", to_deg(ra.psi[i])},
                  {"node_ratio", ra.node_ratio[i]}});
  j["poses"] = pj;
  j["raw_winding"] = ra.raw_winding;
  j["spline_negative_fraction"] = r.spline.negative_fraction;
  if (r.printed) {
    j["paper_point"] = chain_json(*r.printed);
    j["paper_point"]["objective_ratio_to_optimum"] = r.printed->F / c.F;
    j["paper_point"]["defects"] = defects_json(r.printed_defects);
  }
  return j;
}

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

std::string hardest_poses(const BuildableResult& b, double angle_weight) {
  std::vector<std::size_t> order(b.residuals.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto err = [&](std::size_t i) {
    return std::max(b.residuals[i].position_error, angle_weight * std::abs(b.residuals[i].angle_error));
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return err(a) > err(c); });
  std::string hard;
  for (std::size_t k = 0; k < std::min<std::size_t>(4, order.size()); ++k)
    hard += fmt::format("{}{} ({:.1f} mm, {:.1f}°)", k ? ", " : "", pose_name(order[k]),
                        to_mm(b.residuals[order[k]].position_error), to_deg(b.residuals[order[k]].angle_error));
  return hard;
}

std::string enforced_names(const Requirements& r) {
  std::string enforced;
  for (unsigned i = 0; i < kRequirementCount; ++i)
    if ((r.enforce >> i) & 1u) enforced += (enforced.empty() ? "" : ", ") + requirement_names()[i];
  return enforced;
}

nlohmann::json to_json(const StudySpec& s, const SynthesisRun& r) {
  const BuildableResult& b = r.search;
  nlohmann::json j = design_json(b.design, b.fourier);
  j["method"] = r.given ? "given" : "buildable";
  j["objective"] = to_mm(b.objective);
  j["objective_unit"] = "mm (minimax, 1 mm per degree)";
  j["max_position_error_mm"] = to_mm(b.max_position_error);
  j["max_angle_error_deg"] = to_deg(b.max_angle_error);
  j["gearbox_radius_mm"] = to_mm(b.gearbox_radius);
  j["ratio_range"] = {b.ratio_min, b.ratio_max};
  j["max_pitch_slope_deg"] = to_deg(b.max_slope);
  if (s.build.min_curvature_radius > 0.0)
    j["rack_cuttable"] = {{"min_radius_of_curvature_limit_mm", to_mm(s.build.min_curvature_radius)},
                          {"largest_curvature_times_limit", b.curvature_ratio_max},
                          {"smallest_curvature_times_limit", b.curvature_ratio_min},
                          {"met", b.curvature_ratio_max <= 1.0 && b.curvature_ratio_min > 0.0}};
  j["search"] = {{"evaluations", b.evaluations}, {"message", b.summary.message}, {"seed", r.seed}};
  j["hardest_poses"] = hardest_poses(b, s.build.angle_weight);
  j["requirements_enforced"] = nlohmann::json::array();
  for (unsigned i = 0; i < kRequirementCount; ++i)
    if ((s.build.requirements.enforce >> i) & 1u) j["requirements_enforced"].push_back(requirement_names()[i]);
  if (r.unconstrained)
    j["price"] = {{"objective_without_requirements_mm", to_mm(r.unconstrained->objective)},
                  {"max_position_error_without_mm", to_mm(r.unconstrained->max_position_error)},
                  {"max_angle_error_without_deg", to_deg(r.unconstrained->max_angle_error)},
                  {"price_mm", to_mm(b.objective - r.unconstrained->objective)}};
  j["residuals"] = residuals_json(b);
  const DesignRun& d = r.design;
  j["metrics"] = metrics_json(d.metrics);
  j["requirements"] = d.verdict.check_list().to_json();
  j["gears"] = gears_json(s, d);
  j["tolerance"] = tolerance_json(s, d.tolerance);
  j["buildable"] = d.verdict.buildable;
  j["requirements_pass"] = d.verdict.requirements_pass;
  return j;
}

}  // namespace tdk::planetary

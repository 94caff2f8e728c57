// The typed verdict on a planetary design: requirements of seed 002 (§1.2.1) and the gear-train
// constraints, each with its id, decided from the ids.
#include "tdk/planetary/verdict.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "tdk/core/units.hpp"

namespace tdk::planetary {

using units::to_deg;
using units::to_mm;

namespace {
constexpr std::array<std::string_view, kFixedCheckCount + 1> kKeys = {
    "planetary.picking_angle",  "planetary.pushing_angle",  "planetary.angle_difference", "planetary.picking_depth",
    "planetary.gearbox_radius", "planetary.planting_depth", "planetary.hole_width",       "planetary.uprightness",
    "planetary.tray_clearance", "planetary.gear2_closure",  "planetary.planet_closure",   "planetary.ratio_min",
    "planetary.ratio_max",      "planetary.pitch_slope",    "planetary.path_depth",       "teeth"};

// The gear-train constraints (closure, ratio bounds, slope, path depth, gearbox radius).
CheckList gear_checks(const DesignFacts& f) {
  const TrainGears& g = f.gears;
  const BuildableOptions& o = f.options;
  const double close2 = g.stage1.driven.turn - 2 * std::numbers::pi,
               close4 = g.stage2.driven.turn - 2 * std::numbers::pi;
  const std::string split_note =
      f.legacy_ks1
          ? fmt::format(
                "k_s = 1 (the paper's split, [gears] split = \"legacy_ks1\"): gear 2 turns "
                "{:.4f}° per carrier turn, not 360°: the train does not close",
                to_deg(g.stage1.driven.turn))
          : fmt::format("k_s = {:.6f} = mean(I^−1/2); k_s = 1 would give {:.2f}°", g.ks, to_deg(g.gear2_turn_ks1));
  CheckList c;
  c.add(make_check(std::string(check_key(CheckId::kGear2Closure)), "gear 2 turns once per carrier turn (error)", "deg",
                   to_deg(close2), -1e-6, 1e-6, split_note));
  c.add(make_check(std::string(check_key(CheckId::kPlanetClosure)), "planet turns once relative to the carrier (error)",
                   "deg", to_deg(close4), -1e-6, 1e-6, "stage 2 integrated over gear 3's own angle"));
  c.add(make_check(std::string(check_key(CheckId::kRatioMin)), "smallest total ratio I", "", f.evaluation.ratio_min,
                   o.ratio_min, std::numeric_limits<double>::infinity()));
  c.add(make_check(std::string(check_key(CheckId::kRatioMax)), "largest total ratio I", "", f.evaluation.ratio_max, 0.0,
                   o.ratio_max));
  c.add(make_check(std::string(check_key(CheckId::kPitchSlope)), "largest pitch-curve slope |ν| (4 curves)", "deg",
                   to_deg(f.evaluation.max_slope), 0.0, to_deg(o.max_slope),
                   "tan ν = r′/r; the pressure angle varies by ν"));
  c.add(make_check(std::string(check_key(CheckId::kPathDepth)), "path below the lowest pose", "mm",
                   to_mm(std::max(0.0, f.lowest_pose_y - f.metrics.lowest_y)), 0.0, to_mm(o.max_below_lowest)));
  return c;
}
}  // namespace

std::string_view check_key(CheckId id) { return kKeys[static_cast<unsigned>(id)]; }

bool is_gear_train(CheckId id) {
  switch (id) {
    case CheckId::kGearboxRadius:
    case CheckId::kGear2Closure:
    case CheckId::kPlanetClosure:
    case CheckId::kRatioMin:
    case CheckId::kRatioMax:
    case CheckId::kPitchSlope:
    case CheckId::kPathDepth:
    case CheckId::kTooth: return true;
    default: return false;
  }
}

std::vector<const DesignCheck*> DesignVerdict::failures() const {
  std::vector<const DesignCheck*> out;
  for (const auto& c : checks)
    if (!c.check.pass) out.push_back(&c);
  return out;
}

CheckList DesignVerdict::check_list() const {
  CheckList l;
  for (const auto& c : checks) l.add(c.check);
  return l;
}

DesignVerdict check_design(const DesignFacts& f) {
  DesignVerdict v;
  const Requirements& r = f.options.requirements;
  CheckList all = requirement_checks(f.metrics, r);  // the nine requirements, in RequirementId order
  for (auto& c : gear_checks(f).checks) all.add(std::move(c));
  TDK_ASSERT(all.checks.size() == kFixedCheckCount);
  for (unsigned i = 0; i < all.checks.size(); ++i) {
    const auto id = static_cast<CheckId>(i);
    TDK_ASSERT(all.checks[i].id == check_key(id));
    const bool enforced = i < kRequirementCount && ((r.enforce >> i) & 1u);
    v.checks.push_back({id, std::move(all.checks[i]), enforced});
  }
  if (f.teeth)
    for (const auto& c : f.teeth->checks) v.checks.push_back({CheckId::kTooth, c, false});
  v.search_feasible = f.search_penalty <= 1e-9;
  v.buildable = v.search_feasible;
  v.requirements_pass = true;
  for (const auto& c : v.checks) {
    if (is_gear_train(c.id)) v.buildable = v.buildable && c.check.pass;
    v.requirements_pass = v.requirements_pass && c.check.pass;
    v.enforced_fails = v.enforced_fails || (c.enforced && !c.check.pass);
  }
  return v;
}

}  // namespace tdk::planetary

#pragma once
// The verdict on a planetary design: can the gear train be built, and does it meet seed 002's
// requirements (§1.2.1, Table 4)? Each check has a typed id; the verdict is decided from those ids,
// never from the text of a check.
#include <string_view>
#include <vector>

#include "tdk/core/check.hpp"
#include "tdk/planetary/buildable.hpp"
#include "tdk/planetary/metrics.hpp"
#include "tdk/planetary/train.hpp"

namespace tdk::planetary {

/// Every check of a design, in the order of its table: the requirements (in RequirementId order),
/// then the gear-train constraints.
enum class CheckId : unsigned {
  kPickingAngle,
  kPushingAngle,
  kAngleDifference,
  kPickingDepth,
  kGearboxRadius,
  kPlantingDepth,
  kHoleWidth,
  kUprightness,
  kTrayClearance,
  kGear2Closure,   ///< gear 2 turns once per carrier turn (eq. (10) split)
  kPlanetClosure,  ///< the planet turns once relative to the carrier
  kRatioMin,       ///< smallest total ratio I against buildable.ratio_min
  kRatioMax,       ///< largest total ratio I against buildable.ratio_max
  kPitchSlope,     ///< largest pitch-curve slope |ν| against buildable.max_slope_deg
  kPathDepth,      ///< the path below the lowest pose against buildable.max_below_lowest_mm
  kTooth,          ///< a gear-tooth check (any number, after the others; its own id is "teeth.*")
};
/// The checks every design has, one each: all ids before kTooth.
inline constexpr unsigned kFixedCheckCount = static_cast<unsigned>(CheckId::kTooth);

/// The stable id of a fixed check in summaries and tables: "planetary.picking_angle", …
std::string_view check_key(CheckId id);
/// A gear-train constraint: the train cannot be made (or does not close) when it fails. The gearbox
/// radius is both a requirement of §1.2.1 and a constraint of the train (it bounds the search).
bool is_gear_train(CheckId id);

struct DesignCheck {
  CheckId id;
  Check check;            ///< value, bounds, pass, margin, note (shown in deg and mm)
  bool enforced = false;  ///< a requirement the search enforced as a constraint
};

struct DesignVerdict {
  std::vector<DesignCheck> checks;  ///< in CheckId order: the fixed checks, then the tooth checks
  bool search_feasible = true;      ///< the search left no gear-train penalty
  bool buildable = false;           ///< search_feasible and every gear-train check passes
  bool requirements_pass = false;   ///< every check passes, requirements and gear-train alike
  bool enforced_fails = false;      ///< a requirement the search enforced still fails

  /// Buildable and meeting every requirement: the study's exit code is 0, else 3.
  bool pass() const { return buildable && requirements_pass; }
  /// A fixed check (id before kTooth).
  const DesignCheck& at(CheckId id) const { return checks[static_cast<unsigned>(id)]; }
  std::vector<const DesignCheck*> failures() const;
  /// As a plain check table (for the report, CSV and JSON).
  CheckList check_list() const;
};

/// What the verdict is computed from: the design's metrics through its gears, its gears, the
/// evaluation of the design against the poses (ratio range, pitch slope), and the options it was
/// searched with (bounds, requirements and which are enforced).
struct DesignFacts {
  const Metrics& metrics;
  const TrainGears& gears;
  const BuildableResult& evaluation;
  const BuildableOptions& options;
  double lowest_pose_y = 0.0;        ///< m: the lowest target pose (path depth is measured from it)
  double search_penalty = 0.0;       ///< gear-train penalty the search left (0: feasible)
  bool legacy_ks1 = false;           ///< the gears were split with the paper's k_s = 1
  const CheckList* teeth = nullptr;  ///< gear-tooth checks, when the teeth were generated (gear-train constraints)
};

/// The typed verdict. Pure.
DesignVerdict check_design(const DesignFacts& f);

}  // namespace tdk::planetary

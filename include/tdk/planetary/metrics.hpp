#pragma once
// The planting metrics of seed 002, Table 4, computed from a simulated trajectory, with the
// definitions written out in docs/planetary.md, the requirement table of §1.2.1, and a tolerance
// Monte Carlo over backlash and centre-distance errors.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tdk/core/check.hpp"
#include "tdk/core/run.hpp"
#include "tdk/planetary/train.hpp"

namespace tdk::planetary {

/// Which key poses define the metrics (zero-based indices into the design's pose_alpha) and the
/// operating point.
struct PlantingSpec {
  int picking_pose = 0;                    ///< q1: the picking angle is the clamp angle here
  int picking_end_pose = 2;                ///< q3: picking depth is the chord q1–q3
  int planting_pose = 5;                   ///< q6 (used for K)
  int hole_pose_a = 4, hole_pose_b = 6;    ///< q5, q7: default soil surface at their mean height
  int picking_start_pose = 9;              ///< q10: the working stroke runs from here to planting
  std::optional<double> surface_y;         ///< soil surface height, m (default: mean y at q5, q7)
  double omega = 2.0 * 3.141592653589793;  ///< carrier speed, rad/s (60 r/min: 120 plants/min, two arms)
  double forward_speed = 0.6;              ///< machine speed along +x, m/s
  double gearbox_allowance = 0.0;          ///< addendum + wall beyond the planet pitch curve, m
  /// Seedling box (tray) face: angle to the horizontal (seed 002, §1.2.1 (1): 55°) and the lower edge
  /// of the face, m. The box is the region behind the face and above its lower edge (docs/planetary.md).
  /// Unset edge: the design's clamp point at `picking_pose` (the capability sets the target q1).
  double tray_angle = 0.9599310885968813;
  std::optional<Vec2> tray_edge;
};

/// The spec's metric poses with their study keys ("picking_pose", …, "picking_start_pose"), zero-based.
std::array<std::pair<const char*, int>, 6> metric_poses(const PlantingSpec& s);

struct Metrics {
  double picking_angle = 0.0;     ///< clamp angle at q1, rad
  double pushing_angle = 0.0;     ///< |clamp angle| at the lowest point of the path, rad
  double angle_difference = 0.0;  ///< pushing − picking, rad
  double picking_depth = 0.0;     ///< chord between the clamp points at q1 and q3, m
  double gearbox_radius = 0.0;    ///< L1 + max planet pitch radius + allowance, m
  double surface_y = 0.0;         ///< soil surface used, m
  double lowest_y = 0.0;          ///< lowest clamp point, m
  double planting_depth = 0.0;    ///< surface − lowest point, m
  double hole_width = 0.0;        ///< x-extent of the dynamic path below the surface, m
  double quick_return = 0.0;      ///< K = time q10→q6 / time q6→q10
  double peak_down_speed = 0.0;   ///< most negative vertical clamp speed, m/s
  double speed_at_lowest = 0.0;   ///< absolute (dynamic) clamp speed at the lowest point, m/s
  double spacing = 0.0;           ///< plant spacing = forward speed × time per plant (two arms), m
  double uprightness = 0.0;       ///< seedling axis to the ground at planting, rad, in [0, π/2]
  double tray_clearance = 0.0;    ///< least signed distance clamp point → seedling box from q3 to q10, m
};

/// Samples (α_j = 2πj/m) at which the poses that define the metrics are reached.
struct PoseSamples {
  std::size_t pick = 0, pick_end = 0, hole_a = 0, hole_b = 0, pick_start = 0;
  /// q3's timing between samples, in samples (|offset| ≤ 0.5): the chord q1–q3 is read at
  /// pick_end + offset by linear interpolation (the search's coarse grid would otherwise move it).
  double pick_end_offset = 0.0;
};

/// The path metrics from clamp samples x, y (m) and phi (rad) at α_j = 2πj/m, j < m, at carrier
/// speed ω (rad/s): picking angle and depth, lowest point, pushing angle, difference, surface,
/// planting depth, hole width (crossings of the surface interpolated linearly), uprightness and
/// tray clearance; the other fields of `out` are left as they are. Allocates nothing (the search's
/// objective calls it). Preconditions: m ≥ 8, every index < m.
void path_metrics(const double* x, const double* y, const double* phi, std::size_t m, const PoseSamples& js,
                  const PlantingSpec& s, double omega, Metrics& out);

/// Signed distance of point p to the seedling box of `s` (negative inside), m.
double tray_distance(const PlantingSpec& s, const Vec2& edge, const Vec2& p);

/// Static → dynamic: x + v·t with t = α/ω (the machine moves along +x).
std::vector<double> dynamic_x(const Trajectory& t, double forward_speed);

/// Precondition: d.pose_alpha holds every index the spec names.
Metrics compute_metrics(const TrainDesign& d, const TrainGears& g, const Trajectory& t, const PlantingSpec& s);

/// Requirement bounds of seed 002, §1.2.1 (angles rad, lengths m); each can be changed by the study.
struct Requirements {
  double picking_angle_min = -0.0872664626, picking_angle_max = 0.2617993878;  // −5° … 15°
  double pushing_angle_min = 0.872664626;                                      // > 50°
  double difference_min = 0.872664626, difference_max = 1.0471975512;          // 50° … 60°
  double picking_depth_min = 0.040;                                            // > 40 mm
  double gearbox_radius_max = 0.150;                                           // < 150 mm
  double planting_depth_min = 0.015, planting_depth_max = 0.025;               // 15 … 25 mm
  double hole_width_max = 0.030;                                               // < 30 mm
  double uprightness_min = 1.2217304764;                                       // ≥ 70° (§1.2.1 (8))
  double tray_clearance_min = 0.0;                                             // > 0 at q4 (§2.2, Table 1)
  unsigned enforce = 0;  ///< bit (1 << RequirementId) set: the requirement is a constraint of the search
};

/// The requirements, in the order of the requirement table; bit i of Requirements::enforce.
enum RequirementId : unsigned {
  kPickingAngle,
  kPushingAngle,
  kAngleDifference,
  kPickingDepth,
  kGearboxRadius,
  kPlantingDepth,
  kHoleWidth,
  kUprightness,
  kTrayClearance,
  kRequirementCount
};
/// Study names of the requirements ("picking_angle", …, "tray_clearance"), indexed by RequirementId.
const std::vector<std::string>& requirement_names();

/// Violation of the enforced requirements, in metres (angles × `angle_weight`, m/rad), each bound
/// tightened by `margin_angle` (rad) or `margin_length` (m): 0 when every enforced one holds.
double requirement_violation(const Metrics& m, const Requirements& r, double angle_weight, double margin_angle,
                             double margin_length);

/// The Table 4 comparison as checks (values shown in deg and mm).
CheckList requirement_checks(const Metrics& m, const Requirements& r);

struct ToleranceSpec {
  int runs = 200;
  double backlash = 0.0001;                        ///< design circumferential backlash per mesh, m (0.1 mm)
  double center_distance_error = 0.00005;          ///< ± uniform error of each centre distance, m (0.05 mm)
  double pressure_angle = kStandardPressureAngle;  ///< of the tooth profile, rad: Δj = 2 Δa tan α
  // The load the planet carries (arm, clamp and seedling as one rigid body), which decides the flank
  // in contact: mass, centre of mass on the line planet centre → clamp point at `arm_cg_fraction` of
  // L2, radius of gyration about that centre (≤ 0: L2/√12, a slender bar of length L2).
  double arm_mass = 0.5;  ///< kg
  double arm_cg_fraction = 0.5;
  double arm_gyration_radius = 0.0;  ///< m
  double gravity = 9.81;             ///< m/s², along −y
  std::uint64_t seed = 1;
};

struct Spread {
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;
};

/// Which tooth flank carries the planet's load over the cycle (quasi-static: gear inertia, friction
/// and soil forces left out). torque[j] is the torque about the planet centre (N·m, +z) that the
/// arm needs at sample j: I_P φ̈ + m r_G × a_P − m r_G × g, with φ̈ the arm's absolute angular
/// acceleration, a_P the planet centre's acceleration and r_G the centre of mass from the planet
/// centre. flank[j] = +1 when the mesh pushes the planet along its rotation relative to the carrier
/// (drive flank: the planet lags by the backlash), −1 when the arm overruns (coast flank: it leads).
struct FlankLoad {
  std::vector<double> torque;
  std::vector<int> flank;
  std::vector<double> change_alpha;  ///< carrier angles (rad) at which the flank changes
};
FlankLoad flank_load(const TrainDesign& d, const Trajectory& t, const ToleranceSpec& ts);

struct ToleranceResult {
  Spread planting_depth, hole_width, pushing_angle, picking_angle, uprightness, lowest_y;  ///< SI
  int runs = 0;
  FlankLoad load;            ///< of the nominal design
  double nominal_gap = 0.0;  ///< planet angle between the two flanks at the design backlash, rad
  bool cancelled = false;    ///< run.cancel was set: the spreads are not computed
};

/// Monte Carlo over manufacturing errors with flank-switching backlash: each run draws the error of
/// both centre distances (uniform ±e); each mesh's backlash is then j + 2 Δa tan α (≥ 0), and the
/// planet sits δ = j12/(2 r̄2) + j34/(2 r̄4) behind its ideal angle where the drive flank is loaded and
/// δ ahead where the coast flank is, switching where the arm's torque changes sign (flank_load);
/// the errors also lengthen the carrier. The path is retraced and the planting metrics measured.
/// `run.cancel` is polled every run (a cancelled study returns with `cancelled` set).
ToleranceResult tolerance_study(const TrainDesign& d, const TrainGears& g, const Trajectory& base,
                                const PlantingSpec& s, const ToleranceSpec& ts, const RunOptions& run = {});

}  // namespace tdk::planetary

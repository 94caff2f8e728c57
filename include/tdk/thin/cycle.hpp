#pragma once
// The machine of a thinning job and the time of one trip: the six steps of the cam end-effector
// paper's cycle (Cui et al. 2022, §1.2) on a Cartesian gantry.
//
//   1. Move to the source cells (XY) while the spacing drive sets the source spacing.
//   2. Descend (Z).   3. Drive the needles in (pen cylinders extend).   4. Rise (Z), pots out.
//   5. Move to the target cells (XY) while the drive turns to the target spacing.
//   6. Descend (Z), retract the needles (cylinders), rise (Z).
// A descent waits for both the XY move and the spacing change: where the drive is slower, the arm
// waits, and the wait is on the critical path.
//
// The spacing drive comes in as data: its spacing range, its followers and its drive angle for
// each spacing, composed by the caller from the mechanism that changes the spacing (a thinning
// machine's mechanism is not this module's: it only needs how far the drive turns).
#include <functional>
#include <string>
#include <vector>

#include "tdk/kinematics/point_to_point.hpp"
#include "tdk/thin/layout.hpp"

namespace tdk::thin {

/// One gantry axis: speed/acceleration(/jerk) limits, or a recorded table of move time against
/// distance (both arrays, distances ascending from > 0; interpolated linearly, the time of a
/// distance beyond the last entry extrapolated from the last two).
struct Axis {
  kinematics::MoveLimits limits{0.25, 1.0};  ///< m/s, m/s², m/s³ (infinite jerk: trapezoid)
  std::vector<double> table_distance;        ///< m
  std::vector<double> table_time;            ///< s
  bool recorded() const { return !table_distance.empty(); }
  /// Time of a rest-to-rest move of |d|, s (0 for d = 0).
  double time(double d) const;
  /// Fraction of the distance covered at fraction `f` of the move's time (for drawing); the
  /// trapezoid's shape, or for a recorded axis the shape of a triangle of speed.
  double progress(double d, double f) const;
};

struct Gantry {
  Axis x, y, z;
  double travel_height = 0.06;  ///< above the pick/place height, where XY moves happen, m
  double pick_depth = 0.0;      ///< extra descent below the source's pick height, m (needles reach the pot top at 0)
  double place_depth = 0.0;     ///< likewise at the target, m
  Point home{0.0, 0.0};         ///< start and end of the job, m
  bool return_home = true;      ///< the job ends back at home
};

/// The pen cylinders that drive the needles (one per finger, all at once).
struct Cylinder {
  double stroke = 0.050;       ///< m (the paper: 50 mm)
  double extend_speed = 0.1;   ///< m/s
  double retract_speed = 0.1;  ///< m/s
  double delay = 0.0;          ///< valve switching before each stroke, s
  double extend_time() const { return delay + stroke / extend_speed; }
  double retract_time() const { return delay + stroke / retract_speed; }
};

/// The spacing mechanism, as data.
struct SpacingDrive {
  std::string name = "spacing drive";
  int followers = 2;           ///< fingers it can carry
  double min_spacing = 0.025;  ///< m
  double max_spacing = 0.050;  ///< m
  /// Drive angle for a finger spacing in [min_spacing, max_spacing], rad (monotone).
  std::function<double(double)> angle;
  kinematics::MoveLimits motor{1.5707963267948966};  ///< rad/s, rad/s², rad/s³ (infinite: starts at full speed)
  /// Time to change the spacing from a to b, s.
  double time(double a, double b) const;
};

/// When the drive may turn to the target spacing.
enum class SpacingStart {
  kAfterRise,  ///< once the pots are out of the cells (default)
  kWithRise,   ///< as the rise begins
};

struct Machine {
  int fingers = 2;
  Gantry gantry;
  Cylinder cylinder;
  SpacingDrive drive;
  SpacingStart spacing_start = SpacingStart::kAfterRise;
};

/// Time of an XY move, s (both axes start together; the slower one decides). `which`: 'x' or 'y'.
double xy_time(const Gantry& g, Point a, Point b, char* which = nullptr);

/// One activity of a trip, on its own lane (resource).
struct Activity {
  std::string name;               ///< "move to source", "descend", …
  std::string resource;           ///< "gantry XY", "gantry Z", "cylinders", "spacing drive"
  int step = 0;                   ///< the paper's step 1 … 6
  double start = 0.0, end = 0.0;  ///< s from the trip's start
  bool critical = false;          ///< on the critical path
};

/// The timing of one trip, from the previous trip's end (arm up at its place point) to this one's.
struct TripTiming {
  double move_to_source = 0.0, spacing_to_source = 0.0, wait_source = 0.0;
  double descend_pick = 0.0, extend = 0.0, rise_pick = 0.0;
  double move_to_target = 0.0, spacing_to_target = 0.0, wait_target = 0.0;
  double descend_place = 0.0, retract = 0.0, rise_place = 0.0;
  char source_axis = 'x', target_axis = 'x';  ///< XY axis that decided each move
  double duration = 0.0;
  std::vector<Activity> activities;
};

/// Times one trip: from `from` at spacing `spacing_from` to pick at `pick` (spacing `s_pick`), then
/// place at `place` (spacing `s_place`).
TripTiming time_trip(const Machine& m, Point from, double spacing_from, Point pick, double s_pick, Point place,
                     double s_place);

}  // namespace tdk::thin

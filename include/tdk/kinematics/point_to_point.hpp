#pragma once
// Rest-to-rest point-to-point moves of one axis under speed, acceleration and (optionally) jerk
// limits: the trapezoidal velocity profile (jerk unlimited) and the jerk-limited "S-curve"
// (seven segments of constant jerk). Closed-form time, and the position, velocity and
// acceleration at any time for plots and animations (Biagiotti & Melchiorri 2008, "Trajectory
// Planning for Automatic Machines and Robots", §3.2 trapezoidal, §3.4 double-S).
//
//   using namespace tdk::kinematics;
//   MoveLimits lim{.speed = 0.5, .acceleration = 2.0};   // m/s, m/s²; jerk infinite: trapezoid
//   double t = move_time(0.3, lim);                       // s
//   MoveProfile p = plan_move(0.3, lim);  p.at(0.1).s     // position at 0.1 s
//
// The same functions move a rotary axis: distance in rad, limits in rad/s, rad/s², rad/s³.
#include <limits>
#include <vector>

namespace tdk::kinematics {

/// Limits of one axis. `acceleration` or `jerk` infinite: that limit is absent (a trapezoid, or a
/// drive that starts at full speed). `speed` must be finite and > 0; the others > 0.
struct MoveLimits {
  double speed = 1.0;                                             ///< m/s (or rad/s)
  double acceleration = std::numeric_limits<double>::infinity();  ///< m/s² (or rad/s²)
  double jerk = std::numeric_limits<double>::infinity();          ///< m/s³ (or rad/s³)
};

/// State on a move at one time.
struct MoveState {
  double s = 0.0;  ///< distance travelled, m
  double v = 0.0;  ///< m/s
  double a = 0.0;  ///< m/s²
};

/// A planned move: up to seven pieces of constant jerk (zero-length pieces kept, for a fixed shape).
struct MoveProfile {
  double distance = 0.0;            ///< m, ≥ 0
  double duration = 0.0;            ///< s
  double peak_speed = 0.0;          ///< speed reached, m/s (≤ the limit)
  double peak_acceleration = 0.0;   ///< m/s² (infinite: a velocity step)
  bool reaches_speed = false;       ///< the cruise at the speed limit exists
  std::vector<double> piece_time;   ///< duration of each piece, s
  std::vector<double> piece_jerk;   ///< jerk of each piece, m/s³
  std::vector<double> piece_accel;  ///< acceleration during a piece when its jerk is zero (trapezoid), m/s²

  /// State at time t, clamped to [0, duration].
  MoveState at(double t) const;
};

/// Plans a rest-to-rest move of `distance` (its absolute value is used). Precondition (TDK_ASSERT):
/// limits valid as MoveLimits says.
MoveProfile plan_move(double distance, const MoveLimits& lim);

/// Duration of the move, s. Closed forms: trapezoid d/v + v/a when d ≥ v²/a, else 2√(d/a);
/// S-curve d/v + v/a + a/j when the speed and acceleration limits are both reached (the other
/// cases in plan_move).
double move_time(double distance, const MoveLimits& lim);

}  // namespace tdk::kinematics

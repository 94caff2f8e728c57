#pragma once
// A spacing schedule of the end-effector (seed 001, §2.1.1, Fig. 6): the fingers change spacing
// from a source tray to a target tray while the cam turns at a constant speed, hold (dwell), and
// come back. The drive starts and stops at full speed, so the follower's velocity jumps at every
// start and stop (reported with their size; the paper's ADAMS run shows them as spikes).
#include <string>
#include <vector>

#include "tdk/cam/cylindrical_cam.hpp"
#include "tdk/kinematics/motion_program.hpp"

namespace tdk::cam {

/// One schedule. Spacings must lie in spacing_range(geometry) (the study parser checks).
struct ScheduleSpec {
  std::string name;                       ///< e.g. "128 → 72"
  double from_spacing = 0.030;            ///< finger spacing at the source tray, m
  double to_spacing = 0.040;              ///< at the target tray, m
  double cam_speed = 1.5707963267948966;  ///< ω, rad/s (seed: 15 r/min = π/2 rad/s)
  double dwell_before = 0.0;              ///< s, at the source spacing before the move
  double dwell = 0.5;                     ///< s, at the target spacing (seed: 0.5 s)
  bool return_move = true;                ///< come back to the source spacing after the dwell
  double dwell_after = 0.0;               ///< s, after the return
};

struct Schedule {
  ScheduleSpec spec;
  double s_from = 0.0, s_to = 0.0;        ///< follower positions, m
  double phi_from = 0.0, phi_to = 0.0;    ///< cam angles on the rise, rad (seed: acos(1 − s/6.25))
  double move_time = 0.0;                 ///< one move, s = |Δφ|/ω
  double follower_step = 0.0;             ///< s_to − s_from, m
  double spacing_step = 0.0;              ///< to_spacing − from_spacing, m
  kinematics::MotionProgram motion;       ///< follower s(t), m over s
  std::vector<kinematics::Joint> joints;  ///< continuity at every start, stop and dwell (from rest)
  kinematics::ProgramPoint peaks;         ///< peak |v| (m/s), |a| (m/s²), |j| of the smooth parts
  double max_velocity_jump = 0.0;         ///< largest |Δv| at a joint, m/s
};

/// Plans a schedule on the cam. Preconditions: both spacings inside spacing_range(g), ω > 0, and
/// the rise law odd-symmetric (every law of motion_law.hpp is), so a return runs the same stretch
/// of the rise backwards.
Schedule plan_schedule(const CamGeometry& g, const ScheduleSpec& spec);

}  // namespace tdk::cam

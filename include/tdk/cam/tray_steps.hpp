#pragma once
// The pitch steps between plug trays against the spacing steps a cam makes, and a cam sized to
// match the trays exactly (the cam end-effector paper, section 2.1; `tdk tray steps`).
#include <string>
#include <vector>

#include "tdk/cam/cylindrical_cam.hpp"
#include "tdk/core/check.hpp"
#include "tdk/core/table.hpp"
#include "tdk/io/study.hpp"
#include "tdk/tray/tray.hpp"

namespace tdk::cam {

/// [steps] of a tray study, with [cam] (the law and radius of the sized cam) and [[tray]].
struct TrayStepsSpec {
  std::vector<tray::Tray> user;                            ///< the study's own trays (the pairs may point into it)
  std::vector<std::pair<std::string, std::string>> pairs;  ///< tray names, from → to
  tray::Side side = tray::Side::kLong;                     ///< which pitch the fingers follow
  std::vector<double> cam_steps;                           ///< the cam's spacing step per pair, m (empty: none given)
  double tolerance = 0.5e-3;                               ///< allowed |cam step − pitch step|, m
  CamGeometry base;                                        ///< law, radius and limit of the sized cam
};
/// Reads the spec (records every problem; the caller calls finish()).
TrayStepsSpec parse_tray_steps(io::Study& st);

struct TrayStep {
  std::string from, to;
  double pitch_from = 0.0, pitch_to = 0.0;  ///< m, on the chosen side
  double step = 0.0, other_side = 0.0;      ///< pitch step on the chosen and the other side, m
  double cam_step = 0.0;                    ///< m; NaN without cam steps
};

struct TrayStepsResult {
  std::vector<TrayStep> steps;
  bool sized = false;                 ///< a matching cam exists (the pitches differ)
  CamGeometry sized_cam;              ///< s = 0 at the smallest pitch, lift to the largest
  double sized_pressure_angle = 0.0;  ///< at r_m, rad
  Table positions;                    ///< tray, pitch_mm, follower_s_mm, cam_angle_deg of the sized cam
  CheckList checks;                   ///< each mismatch within the tolerance; the sized cam's pressure angle
};
/// Pure.
TrayStepsResult run_tray_steps(const TrayStepsSpec& spec);

}  // namespace tdk::cam

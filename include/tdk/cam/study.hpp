#pragma once
// A cam study of the cam end-effector paper (Cui et al. 2022; docs/study-cam.md): the typed spec
// read from a study file ([cam], [drive], [forces], [contact], [[schedule]], [[tray]]), the run
// (profile, pressure angles, schedules, forces, contact stress, drive) and its requirement checks.
// SI inside; the parser converts the study's mm, deg and r/min once.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tdk/cam/contact.hpp"
#include "tdk/cam/cylindrical_cam.hpp"
#include "tdk/cam/forces.hpp"
#include "tdk/cam/schedule.hpp"
#include "tdk/core/check.hpp"
#include "tdk/io/study.hpp"

namespace tdk::cam {

enum class ContactModel {
  kHertzPoint,  ///< a ball on the flat groove wall (Johnson 1985), at F = N
  kLegacyLine,  ///< the paper's Table 2 line contact, at F = (G/g_legacy)·a
};

/// Everything a cam study says. Each field's default is the paper's design.
struct CamSpec {
  CamGeometry geometry;
  double speed = 1.5707963267948966;   ///< cam speed, rad/s (seed 001: 15 r/min)
  double safety_factor = 2.0;          ///< of the drive torque, in [1, 100]
  std::optional<double> motor_torque;  ///< N·m; a requirement when given
  std::optional<double> start_ramp;    ///< s; the drive's start ramp (the velocity jump spreads over it)
  ForceInputs forces;
  SlopeAngle slope_mode = SlopeAngle::kArctan;
  bool inertia = true;                 ///< include (G/g)·a in seed 001, eq. (2)
  bool legacy_torque = false;          ///< the drive check uses the paper's 2TD
  std::optional<double> acceleration;  ///< m/s²; overrides the schedules' acceleration
  ContactModel contact = ContactModel::kHertzPoint;
  Material cam_material = seed001_resin();
  Material ball_material = seed001_steel();
  double legacy_g = 10.0;   ///< m/s²; the g of the paper's Table 2 (contact.legacy_g_m_per_s2)
  bool legacy_eq5 = false;  ///< the r_m pressure-angle check uses seed 001, eq. (5) as printed
  std::vector<ScheduleSpec> schedules;
  std::vector<std::string> schedule_origin;  ///< how each schedule's spacings were obtained
};

/// [cam]: the geometry, with the paper's values as defaults; cross-key problems recorded.
CamGeometry parse_geometry(io::Section s);
/// Reads the whole spec from the study (records every problem; the caller calls finish()).
CamSpec parse_spec(io::Study& st);

/// The file-name stem of schedule `k` (0-based) called `name`: its letters and digits joined by '_'
/// ("schedule_<k+1>" when it has none). Two schedules with one stem are refused by parse_spec.
std::string schedule_slug(const std::string& name, std::size_t k);

/// What a cam run computes.
struct CamRun {
  GrooveCurves curves;
  std::vector<PressureAnglePeak> alpha;  ///< at the mean, outer and inner radius
  std::vector<Schedule> schedules;
  double acceleration = 0.0;  ///< of the carried mass, used for inertia and contact, m/s²
  std::string acceleration_source;
  double slope = 0.0;  ///< max ds/dx at r_m
  ForceResult forces;
  double contact_force = 0.0;  ///< N (infinite when self-locking)
  double stress = 0.0;         ///< Pa, the chosen model (infinite when self-locking)
  HertzPoint hertz;
  double line_stress = 0.0;  ///< Pa, legacy line model (always computed, for comparison)
  DriveCheck drive;
  CheckList checks;
};

/// Runs the study: profile, schedules, forces at the steepest point, contact stress, drive and the
/// requirement checks. Pure.
CamRun run(const CamSpec& spec);

/// The run as JSON (geometry, pressure angles, schedules, checks; with `forces` also forces,
/// contact and drive), in the units of the field named in every key.
nlohmann::json to_json(const CamSpec& spec, const CamRun& r, bool forces);
/// The short human summary, ending with the requirement line that names every failure.
std::string summary_text(const CamSpec& spec, const CamRun& r, bool forces);

}  // namespace tdk::cam

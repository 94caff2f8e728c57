#pragma once
// Forces and torque in the cam groove (seed 001, §2.1.2; seed 001, eq. (2); seed 001, eq. (3); seed 001, eq. (4)), with
// the inertia of the carried mass that the paper leaves out, and the drive the cam needs.
#include <string>

namespace tdk::cam {

/// How the slope (pressure) angle γ of seed 001, eq. (3) is obtained from the profile's slope k = ds/dx.
enum class SlopeAngle {
  kArctan,        ///< γ = arctan k (correct: 32.01° for k = 0.625)
  kLegacyArcsin,  ///< γ = arcsin k, as the paper computed its 38.7° (seed 001, §2.1.2)
};

/// Inputs of seed 001, eq. (2); seed 001, eq. (3); seed 001, eq. (4), SI.
struct ForceInputs {
  double mu = 0.25;           ///< μ, groove–ball friction (seed: 0.25)
  double mu_rail = 0.05;      ///< μ′, linear-rail friction (seed: 0.05)
  double weight = 4.55;       ///< G, weight carried by one rail (slider, finger, seedling pot), N (seed: 4.55)
  double g = 9.80665;         ///< gravity, m/s² (the carried mass is G/g; the paper's Table 2 used 10)
  double acceleration = 0.0;  ///< follower acceleration for the inertia force m·a, m/s² (0: static, as the paper)
};

/// Forces at one contact and the torque on the cam.
struct ForceResult {
  double gamma = 0.0;          ///< slope angle used, rad
  double rail_friction = 0.0;  ///< μ′G, N
  double inertia = 0.0;        ///< m·a = (G/g)·a, N
  double Fk = 0.0;  ///< axial force the groove must apply, μ′G + m·a, N (seed 001, eq. (2): F_k = μ′G when a = 0)
  double N = 0.0;   ///< normal (support) force, N (seed 001, eq. (3))
  double f = 0.0;   ///< friction μN, N
  double T = 0.0;   ///< tangential force on the cam, N (seed 001, eq. (3))
  double torque = 0.0;             ///< grooves·T·r_m: the torque about the cam axis, N·m
  double torque_legacy_2TD = 0.0;  ///< 2·T·D as seed 001, eq. (4) (T times the outer DIAMETER: not a moment arm), N·m
  bool self_locking = false;       ///< cos γ − μ sin γ ≤ 0: the groove cannot drive the follower (N infinite)
};

/// γ from a slope k.
double slope_angle(double slope, SlopeAngle mode);

/// Eq. (3): N = F_k/(cos γ − μ sin γ), T = N(sin γ + μ cos γ), with F_k = μ′G + (G/g)·a.
/// `grooves` followers share the torque; r_m the mean radius and D the outer diameter (m).
ForceResult cam_forces(double gamma, const ForceInputs& in, int grooves, double r_m, double D);

/// The drive: torque and speed the motor must give, with a safety factor.
struct DriveCheck {
  double torque_required = 0.0;  ///< safety_factor × cam torque, N·m
  double speed = 0.0;            ///< rad/s
  double power = 0.0;            ///< torque_required × speed, W
  double safety_factor = 1.0;
};
DriveCheck drive_check(const ForceResult& f, double speed, double safety_factor);

}  // namespace tdk::cam

#pragma once
// The seven-gear noncircular planetary train of seed 002 (§1.1, Fig. 1): a fixed sun 1, the carrier
// (gearbox) turning uniformly about A, intermediate gears 2 and 3 on one shaft, the planet 4 carrying
// the arm and clamp. Its gears come from a total ratio I(α) = dα/dψ (eq. (9)) split by eq. (10),
// with pitch curves by eq. (11)–(14); forward kinematics then runs through the gears themselves.
//
// Angles: α is the carrier rotation since the start in the carrier's sense (clockwise for
// direction −1); ψ the planet's rotation relative to the carrier in the opposite sense. The
// carrier is at θ1 = θ10 + d·α, the arm at θ2 = θ20 + d·(α − ψ), the clamp at θ2 + clamp offset.
#include <vector>

#include "tdk/gears/noncircular.hpp"
#include "tdk/planetary/pose.hpp"

namespace tdk::planetary {

/// The seed's first-stage centre distance, m (seed 002, §4.3: 40 mm).
inline constexpr double kSeedA12 = 0.040;
/// The standard involute pressure angle, rad (20°).
inline constexpr double kStandardPressureAngle = 0.3490658503988659;

/// A design: carrier geometry and the relative-rotation law ψ′(α) = 1/I(α).
struct TrainDesign {
  Vec2 A{0.0, 0.0};                ///< fixed pivot (sun centre), m
  double L1 = 0.09;                ///< carrier length A→planet centre, m
  double L2 = 0.19;                ///< planet centre → clamp point, m
  double theta10 = 0.0;            ///< carrier direction at α = 0, rad
  double theta20 = 0.0;            ///< arm direction (planet centre → clamp point) at α = 0, rad
  double clamp_offset = 0.0;       ///< clamp angle − arm direction, rad
  int direction = -1;              ///< −1 carrier clockwise, +1 anticlockwise
  double a12 = kSeedA12;           ///< first-stage centre distance, m
  double a34 = 0.0;                ///< second-stage centre distance, m; ≤ 0: L1 − a12 (shafts collinear)
  std::vector<double> inv_ratio;   ///< ψ′ = 1/I at α_j = 2πj/M, M ≥ 8, all > 0, mean exactly 1
  std::vector<double> pose_alpha;  ///< α at which each key pose is reached (for metrics), rad

  double stage2_distance() const { return a34 > 0.0 ? a34 : L1 - a12; }
};

/// ψ(α_j) by cumulative trapezoid, size M + 1 (last: ψ after a full turn, 2π when closed).
std::vector<double> relative_rotation(const std::vector<double>& inv_ratio);

/// The gear set of a design (seed 002, eq. (10)–(14)).
struct TrainGears {
  double ks = 1.0;                ///< ratio split factor k_s of eq. (10)
  std::vector<double> I;          ///< total ratio at α_j
  std::vector<double> i12;        ///< stage-1 ratio at α_j (sun relative to carrier → gear 2)
  std::vector<double> i34_on_d2;  ///< stage-2 ratio resampled on a uniform grid of gear 3's own angle
  gears::PitchPair stage1;        ///< sun 1 (driver, relative to the carrier) and gear 2
  gears::PitchPair stage2;        ///< gear 3 (driver) and planet 4
  double gear2_turn_ks1 = 0.0;    ///< gear 2's turn per carrier turn had k_s been 1, rad
};

/// k_s closes gear 2 when it is the mean of I^(−1/2) (the notes' fix; k_s = 1 does not close).
/// `ks` ≤ 0 selects that value; a positive `ks` is used as given (the paper's k_s = 1 variant).
TrainGears build_gears(const TrainDesign& d, double ks = 0.0);
/// Gear 2 turns once per carrier turn and the planet once relative to it, within 1e-6 rad: teeth
/// can be put on the curves.
bool gears_close(const TrainGears& g);

/// Samples of the whole motion at α_j = 2πj/M (one carrier turn).
struct Trajectory {
  std::vector<double> alpha;                 ///< rad
  std::vector<double> psi;                   ///< planet rotation relative to the carrier, rad
  std::vector<double> dpsi;                  ///< dψ/dα
  std::vector<double> d2psi;                 ///< d²ψ/dα²
  std::vector<double> x, y;                  ///< clamp point, m
  std::vector<double> phi;                   ///< clamp angle, rad
  std::vector<double> bx, by;                ///< planet centre, m
  std::vector<double> vx, vy, ax, ay;        ///< clamp point velocity (m/s) and acceleration (m/s²) at ω
  std::vector<double> arm_omega, arm_alpha;  ///< absolute arm angular velocity (rad/s), acceleration (rad/s²)
  double omega = 0.0;                        ///< carrier speed, rad/s
};

/// Kinematics of the idealised train straight from ψ′ (no gears), at carrier speed ω (rad/s).
Trajectory trajectory_from_ratio(const TrainDesign& d, double omega);
/// The same into `out`, reusing its buffers (no allocation once they have the size): for loops.
void trajectory_from_ratio(const TrainDesign& d, double omega, Trajectory& out);
/// Kinematics through the gears: δ2 from rolling sun 1 on gear 2 (dδ2/dα = r1/r2), δ4 from rolling
/// gear 3 on planet 4 (dδ4/dδ2 = r3/r4), both by RK4 over the pitch curves; ψ = δ4. Optional
/// perturbations for tolerance studies: a constant planet lag (rad) and a carrier-length error (m).
Trajectory trajectory_from_gears(const TrainDesign& d, const TrainGears& g, double omega, double planet_lag = 0.0,
                                 double carrier_error = 0.0);

/// The same motion with a constant planet lag (rad) and a carrier-length error (m): a tolerance case.
Trajectory retrace(const TrainDesign& d, const Trajectory& base, double planet_lag, double carrier_error);
/// The same with a lag per sample (rad, size of base.alpha), added to ψ; velocities and
/// accelerations stay those of the base motion (the lag is piecewise constant).
Trajectory retrace(const TrainDesign& d, const Trajectory& base, const std::vector<double>& planet_lag,
                   double carrier_error);

/// The clamp pose at carrier rotation α (ψ given).
Pose clamp_pose(const TrainDesign& d, double alpha, double psi);

}  // namespace tdk::planetary

#pragma once
// The paper's method: multi-pose synthesis of the 2R open chain that idealises the planetary train
// (seed 002, §3, eq. (1)–(7)), its relative angles and ratio (eq. (8), (9)), and the defects that
// make the result unbuildable, detected pose by pose.
//
// Units: poses in m and rad; the objective of eq. (5) in m⁴ (multiply by 1e12 for mm⁴).
#include <array>
#include <string>
#include <vector>

#include "tdk/core/run.hpp"
#include "tdk/planetary/pose.hpp"

namespace tdk::planetary {

/// Moving pivot B_i = R_1i B_1 (seed 002, eq. (1)): B rides rigidly with the clamp.
Vec2 moving_pivot(const std::vector<Pose>& q, const Vec2& B1, std::size_t i);
/// The printed coefficients C_i1, C_i2, C_i3 of eq. (3), so that f_i = C_i1 x_A + C_i2 y_A + C_i3.
std::array<double, 3> eq3_coefficients(const std::vector<Pose>& q, const Vec2& B1, std::size_t i);
/// f_i = |B_i − A|² − |B_1 − A|² (eq. (2)), i = 1…N−1 (zero-based), m².
double eq2_residual(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1, std::size_t i);
/// F = Σ_{i≥2} f_i² (eq. (5)), m⁴.
double eq5_objective(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1);
/// The geometric forms: Σ(L1i − L11)² (m²) and the variance of L1i over all poses (m²).
double length_objective(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1);
double length_variance(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1);
/// Variable projection: the A minimising eq. (5) for a given B1 and the minimum; false if singular.
bool best_fixed_pivot(const std::vector<Pose>& q, const Vec2& B1, Vec2& A, double& F);

/// What a 2R solution looks like (eq. (6), (7) with B_i in place of the misprinted B_1).
struct ChainSummary {
  Vec2 A, B1;
  double F = 0.0;                                                  ///< eq. (5), m⁴
  double L11 = 0.0;                                                ///< |B_1 − A|, m
  double L1_mean = 0.0, L1_std = 0.0, L1_min = 0.0, L1_max = 0.0;  ///< over all poses, m
  double L2 = 0.0;                                                 ///< |q_i − B_i|, the same for every pose, m
  double theta11 = 0.0;                                            ///< initial carrier angle, rad (eq. (6))
  double theta21 = 0.0;                                            ///< initial arm angle, rad (eq. (6))
  double length_objective = 0.0, length_variance = 0.0;            ///< m², see above
};
ChainSummary summarize_chain(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1);

struct PaperSynthesisOptions {
  double bound = 0.3;     ///< search box for B1: |x|, |y| ≤ bound (m), as the notes' ±300 mm
  int grid = 41;          ///< grid points per axis of the 2-D projected search
  int polish_starts = 4;  ///< best grid-local minima polished by Levenberg–Marquardt
};

struct PaperSynthesis {
  ChainSummary chain;
  long evaluations = 0;  ///< projected-objective evaluations (each one linear solve)
  Summary summary;
};

/// Global minimum of eq. (5): grid over B1 with A projected out, then Levenberg–Marquardt on the
/// four unknowns from the best grid-local minima. Deterministic. Precondition: ≥ 3 poses. `run.cancel`
/// is polled at every grid row and every polish: a cancelled run returns Status::kCancelled.
PaperSynthesis synthesize_paper(const std::vector<Pose>& q, const PaperSynthesisOptions& o = {},
                                const RunOptions& run = {});

/// Relative angles of a 2R solution (eq. (6), (8)) with the carrier unwrapped to exactly one turn.
struct RelativeAngles {
  std::vector<double> theta1, theta2;  ///< absolute carrier and arm angles at each pose, rad (eq. 6)
  std::vector<double> alpha;           ///< carrier rotation since q1 in its turning sense, size N + 1 (last = 2π), rad
  std::vector<double> psi;             ///< arm rotation relative to the carrier, eq. (8), size N + 1 (last = 2π), rad
  std::vector<double> node_ratio;      ///< I = Δα/Δψ between consecutive poses (eq. (9)), size N
  int raw_winding = 0;                 ///< turns of the naively wrapped carrier steps (0 for Table 2)
  int direction = -1;                  ///< −1: carrier clockwise, +1 anticlockwise
};
/// `direction` 0 picks the sense with the larger carrier travel.
RelativeAngles relative_angles(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1, int direction = 0);

/// One defect of a paper-method design.
struct Defect {
  std::string kind;        ///< order, negative_ratio, reach, spline_ratio, closure
  int from = -1, to = -1;  ///< poses involved (zero-based), −1 when global
  double value = 0.0;      ///< the offending quantity in SI (rad, m, or a ratio)
  std::string message;     ///< in words, with the field's units
};

struct SplineRatio {
  std::vector<double> alpha, psi, ratio;  ///< samples of the parametric spline, rad, rad, −
  double negative_fraction = 0.0;         ///< share of the spline parameter where I < 0
  double max_abs_ratio = 0.0;
};
/// The paper's step after eq. (8): a cubic spline through (α_i, ψ_i) in pose order, parametrised by
/// chord length in the (α, ψ) plane (non-uniform), periodic over one turn, and I = dα/dψ along it.
SplineRatio spline_ratio(const RelativeAngles& ra, int samples = 3600);

/// Every defect of a 2R solution for the poses, pose by pose.
std::vector<Defect> detect_defects(const std::vector<Pose>& q, const ChainSummary& c, const RelativeAngles& ra,
                                   const SplineRatio& sr);

}  // namespace tdk::planetary

#pragma once
// Buildable synthesis: the unknowns a real noncircular planetary train has. A fixed carrier
// (A, L1), a fixed arm (L2, initial angles, clamp offset) and a positive periodic relative-rotation
// law ψ′(α) = exp(g(α)) / mean(exp g), g a Fourier series of K harmonics; closure ψ(2π) = 2π is
// built in, and gear 2 closes through k_s = mean(I^(−1/2)). The poses are visited in the given order
// at carrier angles found exactly on the sample grid by dynamic programming (minimax assignment).
// Objective: the largest pose error, max(position error, w·angle error), under penalties for the
// ratio bounds, pitch-curve slope, gearbox radius, path depth and the designer's caps.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tdk/core/error.hpp"
#include "tdk/core/run.hpp"
#include "tdk/planetary/metrics.hpp"
#include "tdk/planetary/pose.hpp"
#include "tdk/planetary/train.hpp"

namespace tdk::planetary {

struct BuildableOptions {
  int harmonics = 4;         ///< K, harmonics of log ψ′
  int samples = 360;         ///< M, carrier-angle samples in the search (the final design uses `final_samples`)
  int final_samples = 3600;  ///< samples of the reported design
  double ratio_min = 0.4;    ///< lower bound of I
  double ratio_max = 2.5;    ///< upper bound of I
  double max_slope = 0.5235987755982988;  ///< |ν| bound on all four pitch curves, rad (30°)
  double max_gearbox_radius = 0.150;      ///< L1 + max planet pitch radius + allowance < this, m
  double gearbox_allowance = 0.0;         ///< addendum + wall added to the planet's pitch radius, m
  double max_below_lowest = 0.005;        ///< path may dip this far below the lowest pose, m
  /// > 0: every pitch curve convex with its radius of curvature at least this, m (a rack cutter's
  /// limit m·h_a*/sin²α: `buildable.rack_cuttable`); 0: the curvature is free.
  double min_curvature_radius = 0.0;
  double angle_weight = 1e-3 / 0.017453292519943295;              ///< m per rad in the error (1 mm per degree)
  double position_cap = std::numeric_limits<double>::infinity();  ///< max position error allowed, m
  double angle_cap = std::numeric_limits<double>::infinity();     ///< max angle error allowed, rad
  double a12 = kSeedA12;                                          ///< first-stage centre distance, m
  double a34 = 0.0;                     ///< second-stage centre distance, m; ≤ 0: L1 − a12
  int direction = -1;                   ///< carrier sense
  double L1_min = 0.05, L1_max = 0.13;  ///< carrier length bounds, m
  double L2_min = 0.10, L2_max = 0.30;  ///< arm length bounds, m
  double pivot_box = 0.30;              ///< |A_x|, |A_y| bound, m
  int population = 0;                   ///< DE population; 0: 12 × variables
  int generations = 600;                ///< DE generations per start
  int starts = 3;                       ///< independent DE starts (seeds seed, seed+1, …); the best is polished
  std::uint64_t seed = 1;
  int threads = 1;
  /// Metric definitions and requirement bounds; the requirements whose bit is set in
  /// `requirements.enforce` are constraints of the search (penalties with a margin of 0.25° or
  /// 0.3 mm inside each bound, so that the reported design meets the true bound). Unset in
  /// `planting`, the tray edge is the target picking pose and the soil surface the mean target
  /// height of the hole poses.
  PlantingSpec planting;
  Requirements requirements;
};

/// Problems with the options, each naming its dotted study key (`buildable.ratio_min`, `gears.a12_mm`),
/// the value in the key's unit and the bound it breaks; empty when valid.
std::vector<Problem> validate(const BuildableOptions& o);

struct PoseResidual {
  double alpha = 0.0;           ///< carrier angle where the pose is taken, rad
  double position_error = 0.0;  ///< m
  double angle_error = 0.0;     ///< signed, design − target, rad
  Pose reached;
};

struct BuildableResult {
  TrainDesign design;
  std::vector<double> fourier;              ///< a1, b1, …, aK, bK of g(α)
  std::vector<PoseResidual> residuals;      ///< per key pose, in order
  double objective = 0.0;                   ///< minimax error, m (1 mm per degree folded in)
  double max_position_error = 0.0;          ///< m
  double max_angle_error = 0.0;             ///< rad
  double penalty = 0.0;                     ///< gear-train constraint violation left (0 when feasible)
  double requirement_penalty = 0.0;         ///< violation of the enforced requirements left, m-equivalent
  Metrics search_metrics;                   ///< the path metrics as the search sees them (ratio kinematics)
  double ratio_min = 0.0, ratio_max = 0.0;  ///< of the design's I
  double max_slope = 0.0;                   ///< largest |ν| over the four curves, rad
  /// Largest curvature over the four pitch curves times min_curvature_radius (≤ 1 meets the bound),
  /// and the smallest (< 0: a concave part); both 0 when the curvature is free.
  double curvature_ratio_max = 0.0, curvature_ratio_min = 0.0;
  double gearbox_radius = 0.0;  ///< m
  double lowest_path = 0.0;     ///< min y of the path, m
  long evaluations = 0;
  Summary summary;
};

/// The search. Deterministic for a given seed at any thread count. `run.cancel` is polled every DE
/// generation and Nelder–Mead iteration: a cancelled search returns Status::kCancelled and no design.
BuildableResult synthesize_buildable(const std::vector<Pose>& q, const BuildableOptions& o, const RunOptions& run = {});

/// The design's ψ′ samples from Fourier coefficients, normalised to mean 1 (closure), M samples.
std::vector<double> inv_ratio_from_fourier(const std::vector<double>& ab, int samples);

/// Evaluates a given design against the poses with the same objective (for tests and studies).
BuildableResult evaluate_design(const std::vector<Pose>& q, const TrainDesign& d, const std::vector<double>& fourier,
                                const BuildableOptions& o);

/// Local refinement of a given design (Levenberg–Marquardt on the pose residuals at the design's own
/// pose timing), kept when the minimax objective improves.
BuildableResult refine_design(const std::vector<Pose>& q, const TrainDesign& d, const std::vector<double>& fourier,
                              const BuildableOptions& o);

}  // namespace tdk::planetary

#pragma once
// The figures of a planetary study (seed 002, Fig. 5–13 in kind): the paper method's chain, relative
// angles and spline ratio; a design's static and dynamic paths, ratios, pitch curves, velocity,
// acceleration, arm rotation and the loaded flank. Axes in mm, degrees and seconds.
#include <vector>

#include "tdk/planetary/study_run.hpp"
#include "tdk/plot/figure.hpp"

namespace tdk::planetary {

/// The paper method's 2R chain at the key poses with its reach annulus L1 ± L2.
plot::Figure chain_figure(const std::vector<Pose>& q, const ChainSummary& c);
/// ψ(α) at the poses and along the spline (eq. (8)).
plot::Figure relative_angle_figure(const RelativeAngles& ra, const SplineRatio& sr);
/// The spline's ratio I = dα/dψ, clipped to ±5 (eq. (9)).
plot::Figure spline_ratio_figure(const SplineRatio& sr);

/// The figures of a simulated design, in report order: trajectory, dynamic trajectory, ratio,
/// stage-1 and stage-2 pitch curves, velocity, acceleration, arm rotation, flank load.
struct DesignFigures {
  plot::Figure trajectory, dynamic, ratio, pitch1, pitch2, velocity, acceleration, arm, flank;
};
DesignFigures design_figures(const StudySpec& s, const DesignRun& r);

/// i34 = I/i12 at the design's samples (stage 2 of the split, eq. (10)).
std::vector<double> stage2_ratio(const TrainGears& g);

}  // namespace tdk::planetary

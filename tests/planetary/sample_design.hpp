// The small train the planetary tests share: about the seed's size (L1 90 mm, L2 200 mm), with a
// ratio law from the given Fourier coefficients on m samples; optionally ten pose timings for the
// metrics (q1 at α = 0).
#pragma once

#include <vector>

#include "tdk/planetary/buildable.hpp"
#include "tdk/planetary/train.hpp"

namespace tdk::planetary::test_designs {

inline TrainDesign sample_design(const std::vector<double>& fourier, int m, bool with_pose_timing = false) {
  TrainDesign d;
  d.A = Vec2(-0.05, 0.02);
  d.L1 = 0.09;
  d.L2 = 0.2;
  d.theta10 = 0.3;
  d.theta20 = -1.1;
  d.clamp_offset = 0.5;
  d.inv_ratio = inv_ratio_from_fourier(fourier, m);
  if (with_pose_timing) d.pose_alpha = {0.0, 0.4, 0.8, 1.6, 2.4, 2.8, 3.2, 4.0, 5.0, 6.0};
  return d;
}

/// Seed 002, Table 2, as a study's [poses] section.
inline constexpr const char* kTable2Poses = R"(
[poses]
x_mm = [198.79, 186.00, 160.24, 140.31, 72.66, 54.77, 83.31, 47.72, 19.98, 181.62]
y_mm = [50.80, 62.30, 71.19, -70.31, -177.16, -196.98, -178.14, -130.50, -46.52, 32.14]
angle_deg = [2.39, 13.47, 25.14, -17.22, -56.66, -54.61, -51.43, -30.75, -17.56, -16.24]
)";

/// A given design near the seed's size, as a study's [design] section (for `simulate`).
inline constexpr const char* kGivenDesign = R"(
[design]
fixed_pivot_mm = [-124.6, -134.4]
L1_mm = 92.0
L2_mm = 271.7
carrier_angle_deg = 60
arm_angle_deg = 160
clamp_offset_deg = -150
fourier = [0.3, -0.2, 0.1, 0.05]
)";

}  // namespace tdk::planetary::test_designs

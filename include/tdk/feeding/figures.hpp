#pragma once
// The figures of the feeding verbs (SVG through the plot engine).
#include <string>
#include <vector>

#include "tdk/core/table.hpp"
#include "tdk/feeding/push.hpp"
#include "tdk/feeding/simulate.hpp"
#include "tdk/feeding/sweep.hpp"
#include "tdk/plot/figure.hpp"

namespace tdk::feeding {

/// Each block's distance to the pick point against time on line 0, one colour per row; crosses: picks.
plot::Figure timing_figure(const FeedSpec& spec, const std::vector<BlockEvent>& ev, const CycleTiming& ct);

/// The frame's lateral displacement over one frame of pushes.
plot::Figure lateral_push_figure(const FeedSpec& spec, const PushTrace& pt);
/// The same trace as a table: time_s, displacement_mm, speed_mm_per_s, acceleration_m_per_s2.
Table lateral_push_table(const PushTrace& pt);

/// Y1 and Y2 of each simulated load.
plot::Figure replicate_figure(const SimResult& r);

/// One-factor sweep: simulated Y1 and Y2 against the factor.
plot::Figure sweep_curve(const SweepSpec& w, const SweepResult& r);

/// The fitted surface of `model` (one of m's) over factors a and b, the others at coded 0;
/// `who` titles it ("simulated", "paper (Table 3)"); filled contours or lines.
plot::Figure sweep_surface(const SweepSpec& w, const doe::RegressionResult& model, const ResponseModel& m, int a, int b,
                           const std::string& who, bool filled);

}  // namespace tdk::feeding

#pragma once
// The limits of seed 003, eq. (1) to (8): the window of each design parameter, whether the
// study's design point lies inside it and by what margin, and the audit of the paper's printed
// figures. The mechanics functions are shared with the simulation, which checks the same
// conditions block by block with each block's own size, mass and friction.
#include "tdk/core/audit.hpp"
#include "tdk/core/check.hpp"
#include "tdk/core/table.hpp"
#include "tdk/feeding/spec.hpp"

namespace tdk::feeding {

// ---- Mechanics (SI in, SI out) ---------------------------------------------------------------

/// Largest frame-bottom height d before a pushed row tips, m: the moment balance of eq. (1)
/// solved for d, d = G·L/(m·a + μ1²·G·[sin α + (1 − μ1)·cos α]) − L (n cancels; derivation in
/// docs/feeding-derivation.md). m kg, edge L m, a m/s², α rad, g m/s². May be negative: the row
/// tips even at d = 0.
double tip_height_max(double m, double edge, double mu_tray, double a, double tilt, double g);

/// Eq. (2) as the paper prints it: d = n·G·L/(m·a + μ1²·G·[sin α − (1 + μ1)·cos α]) − L, m.
/// +infinity where the printed denominator is not positive (no bound). Named paper variant.
double tip_height_max_printed(int n, double m, double edge, double mu_tray, double a, double tilt, double g);

/// Lateral acceleration at which a row tips at d = 0 (eq. 1 re-derived), m/s².
double tip_acceleration_at_zero_height(double m, double edge, double mu_tray, double tilt, double g);

/// Forces on one block of a pushed row, per block (SI): the floor's support N = G·cos α, and the
/// lateral resistance R = m·a + μ1·N + μ1·S with S = max(0, G·(sin α − μ1·cos α)) the side plate's
/// share of the downslope weight. This is eq. (1) with f_n2 read as the floor's support (the
/// printed f_n2 = μ1·G·cos α puts μ1 into a support, and f_2 = n·μ1·f_n2 applies it again) and
/// the restoring moment taken from the weight's component normal to the tray, N·L/2 (the
/// downslope component is parallel to the tipping edge and has no moment about it).
struct PushBalance {
  double support = 0.0;     ///< N, N
  double resistance = 0.0;  ///< R, N
};
PushBalance push_balance(double m, double mu_tray, double a, double tilt, double g);

/// Height above the tray floor at which a partition (bottom at `d`, height `partition_height`)
/// pushes a block of edge L: the middle of the band of the block's face it covers,
/// (d + min(L, d + H))/2, i.e. eq. (1)'s (L + d)/2 for a partition taller than the block. NaN when
/// d ≥ L: the partition passes over the block and never engages it. m.
double push_height(double edge, double d, double partition_height);

/// Whether a block tips in the push instead of sliding: R·h > N·L/2 (eq. 1 per block, with
/// push_balance's forces and push_height's h). Precondition: h finite.
bool push_tips(const PushBalance& f, double edge, double h);

/// Largest frame-bottom height at which a block of edge L slides rather than tips, with
/// push_balance's forces and a partition taller than the block: d = L·N/R − L, m.
double push_tip_height(double m, double edge, double mu_tray, double a, double tilt, double g);

/// Blocks per row allowed by the yield force, eq. (3): (n − 1)·μ1·G·(sin α + μ1 cos α) ≤ F'.
double blocks_per_row_yield_max(double m, double mu_tray, double yield, double tilt, double g);

/// Largest tilt at which the belt holds a block, eq. (3): μ2 > tan α, rad.
double tilt_max(double mu_belt);

/// Acceleration of a block released on the belt, eq. (8): a1 = g·(μ2 cos α − sin α), m/s².
double belt_acceleration(double mu_belt, double tilt, double g);

/// Force the blocks queued behind press on the first one, eq. (7): (n' − 1)·G·(sin α + μ2 cos α), N.
double queue_force(int behind, double m, double mu_belt, double tilt, double g);

/// Blocks on one belt allowed by the yield force, eq. (7).
double conveyor_blocks_yield_max(double m, double mu_belt, double yield, double tilt, double g);

/// Distance the belt feeds a block from rest in time `dt`: accelerating at a1 up to v2, then
/// travelling at v2 (eq. 8 with dt = T/2), m.
double feed_distance(double dt, double a1, double v2);
/// Time for a block from rest to travel distance `x` (inverse of feed_distance), s.
double feed_time(double x, double a1, double v2);

/// Belt speeds for which the feed in half a pick-up cycle lies in [L, 1.5 L] (eq. 8), m/s.
/// `lo`/`hi` NaN when no speed reaches the bound (a1 too small).
struct SpeedWindow {
  double lo = 0, hi = 0;
};
SpeedWindow speed_window(double edge, double a1, double pick_period);

/// Push interval of eq. (8): t = n'·T − t2, t2 = L_k/v2 + v2/(2 a1), s.
double interval_from_timing(int conveyor_blocks, double pick_period, double conveyor_length, double v2, double a1);

/// Height of the highest corner of a block of edge L leaning forward by γ about its front bottom
/// edge, above the belt: √2·L·sin(45° + γ), m (γ ≥ 0 rad).
double lean_height(double edge, double lean);

/// Guide-rod height above which a block can rotate past its balance point on a belt tilted by
/// α (the rod no longer catches it): √2·L·cos α, m.
double rod_catch_height(double edge, double tilt);

/// Lower bound of L_s printed as eq. (6), in the paper's mixed units (L in mm in the moment, F in N),
/// returned as the paper would read it: mm. For the audit only.
double rod_height_eq6_paper_mm(int conveyor_blocks, double m, double edge, double mu_belt, double mu_rod, double yield,
                               double tilt, double lean, double g);

// ---- The limits of a study -------------------------------------------------------------------

struct LimitsResult {
  CheckList checks;  ///< the design point against each window (units in the check's unit)
  Audit audit;       ///< the paper's printed figures against the equations
  Table derived;     ///< quantity, unit, value: intermediate values (a1, t2, feed, ...)
};

/// Evaluates eq. (1)–(8) at the study's design point. Preconditions: spec validated.
LimitsResult evaluate_limits(const FeedSpec& spec);

}  // namespace tdk::feeding

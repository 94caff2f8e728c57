#pragma once
// A whole thinning job (the cam end-effector paper, Cui et al. 2022: 128 → 72 and 72 → 50 cells):
// the trays and rules, the plan, the trip order, the time of every trip, the time per tray,
// plants per minute, and which limit binds.
//
//   thin::JobSpec spec = …;                      // trays, rules, machine (drive composed by the caller)
//   if (auto p = thin::validate(spec); !p.empty()) …  // every problem, each naming its key
//   thin::JobResult r = thin::run(spec, {});
//   r.timing.plants_per_min, r.route.gap(), r.binding
#include <string>
#include <vector>

#include "tdk/core/run.hpp"
#include "tdk/thin/cycle.hpp"
#include "tdk/thin/plan.hpp"
#include "tdk/thin/route.hpp"

namespace tdk::thin {

struct JobSpec {
  PlacedTray source, target;
  CellRule pick;  ///< source cells taken (exclude: cells without a seedling)
  CellRule fill;  ///< target cells filled (exclude: cells already filled)
  PlanOptions plan;
  Machine machine;
  int route_passes = 200;  ///< local-search passes at most
};

/// A problem with a spec: the study key it belongs to (as the study file spells it), what is
/// wrong, and a hint.
struct SpecProblem {
  std::string key, message, hint;
};
/// Every problem at once: a spacing (stride × pitch) of either tray outside the drive's range, more
/// fingers than followers, limits that are not positive, rules that select no cell, a recorded
/// table that is not ascending.
std::vector<SpecProblem> validate(const JobSpec& s);

/// The job's time from a plan and an order.
struct JobTiming {
  std::vector<TripTiming> trips;  ///< in route order
  double return_home = 0.0;       ///< s
  double total = 0.0;             ///< time per tray (the whole job), s
  double plants_per_min = 0.0;
  double wait_for_spacing = 0.0;                            ///< total time the arm waits for the spacing drive, s
  double gantry_xy = 0.0, gantry_z = 0.0, cylinders = 0.0;  ///< their time on the critical path, s
  std::size_t typical_trip = 0;  ///< index (route order) of the trip with the median duration
};
JobTiming time_job(const JobSpec& s, const Plan& p, const std::vector<int>& order);

/// A limit of the machine that can be scaled.
enum class Limit {
  kXySpeed,
  kXyAcceleration,
  kZSpeed,
  kZAcceleration,
  kDriveSpeed,
  kDriveAcceleration,
  kCylinderSpeed
};
const char* to_string(Limit l);
/// "gantry", "spacing drive" or "cylinders".
const char* resource(Limit l);
/// The machine with one limit multiplied by `factor` (a recorded axis's times divided by it for a
/// speed; unchanged for an acceleration). An infinite limit stays infinite.
Machine scaled(const Machine& m, Limit l, double factor);

/// −d ln(time per tray)/d ln(limit), by a central difference of ±1 %: how much of a change of the
/// limit reaches the throughput (1: all of it, 0: none; the limit does not bind).
struct Elasticity {
  Limit limit;
  double value = 0.0;
};

struct JobResult {
  Plan plan;
  RouteResult route;  ///< order of plan.trips (route node k = trip k − 1)
  JobTiming timing;
  std::vector<Elasticity> elasticities;
  std::string binding;                    ///< "gantry", "spacing drive" or "cylinders": the largest summed elasticity
  Limit binding_limit = Limit::kXySpeed;  ///< the single limit with the largest elasticity
  int pairing_rounds = 0;  ///< rounds of target swaps (each followed by a route search) that improved the job
  Summary summary;
};

/// Plans, orders, times. Precondition: validate(s) is empty (else InputError naming the keys).
JobResult run(const JobSpec& s, const RunOptions& o = {});

/// The factor k on the XY speed and acceleration together (a gantry k times as fast) that gives
/// `plants_per_min` for the same plan and order, by bisection on [1e-3, 1e3]; NaN when even
/// k = 1e3 is too slow (the Z moves, the cylinders and the spacing drive alone take longer).
double xy_scale_for(const JobSpec& s, const JobResult& r, double plants_per_min);
/// Plants per minute with the XY moves scaled by `k` (speed and acceleration), same plan and order.
double plants_per_min_at_xy_scale(const JobSpec& s, const JobResult& r, double k);

}  // namespace tdk::thin

namespace tdk::thin {

/// Where the tool is at one time of the job, for drawings and animations.
struct ToolFrame {
  double t = 0.0;        ///< s from the job's start
  Point xy{0.0, 0.0};    ///< tool centre, m
  double z = 0.0;        ///< height above the pick/place height, m
  double spacing = 0.0;  ///< finger spacing, m (linear in time during a change: a drawing aid)
  int trip = -1;         ///< route position of the trip under way (−1: the return home)
};
/// The tool at time t (clamped to [0, total]). Each axis follows its own move profile.
ToolFrame tool_at(const JobSpec& s, const JobResult& r, double t);

}  // namespace tdk::thin

#pragma once
// The pick-and-place plan of a thinning job: source cells grouped into the runs the fingers take
// at one spacing, target cells grouped the same way, groups of equal size paired into trips, and
// the pairing chosen for the least transfer time.
//
// A group is up to `fingers` cells of one line along the finger axis, `stride` cells apart, all
// selected and consecutive at that stride: the fingers stand `stride × pitch` apart. Finger k
// (k = 0 … fingers−1) takes cell k of a group, so the tool's centre is the first cell's centre
// plus (fingers − 1)/2 spacings along the axis. A group shorter than `fingers` (the odd remainder
// of a line) leaves the last fingers empty.
#include <functional>
#include <string>
#include <vector>

#include "tdk/thin/layout.hpp"

namespace tdk::thin {

struct Group {
  std::vector<CellRef> cells;  ///< in finger order
  double spacing = 0.0;        ///< finger spacing, m (stride × pitch)
  Point tool{0.0, 0.0};        ///< tool centre over the group, m
};

struct Trip {
  Group pick, place;  ///< same number of cells
};

struct PlanOptions {
  int fingers = 2;
  FingerAxis axis = FingerAxis::kLong;
  int source_stride = 1;  ///< cells between the fingers at the source
  int target_stride = 1;
  int plants = 0;  ///< plants to move; 0: as many as the trays allow
};

struct Plan {
  std::vector<Trip> trips;  ///< in the order they were formed (the route orders them)
  int plants = 0;
  int source_selected = 0;  ///< cells the pick rule selects
  int target_selected = 0;  ///< cells the fill rule selects
  int source_left = 0;      ///< selected source cells not moved
  int target_left = 0;      ///< selected target cells left empty (a partly filled tray)
  int full_trips = 0;       ///< trips with every finger used
};

/// The groups of one tray: each line along the axis, walked in ascending order, greedily.
std::vector<Group> make_groups(const PlacedTray& t, const std::vector<CellRef>& cells, const PlanOptions& o,
                               int stride);

/// Transfer time between two tool positions, s (the route and the pairing minimise it).
using LegTime = std::function<double(Point, Point)>;

/// Forms the trips: the largest source and target groups are paired first; a longer group gives a
/// prefix of the size of the shorter, its rest stays a group. Among trips of one size, the target
/// groups are then re-assigned to the source groups for the least total transfer time (exact
/// assignment). Deterministic.
Plan make_plan(const PlacedTray& source, const std::vector<CellRef>& picks, const PlacedTray& target,
               const std::vector<CellRef>& fills, const PlanOptions& o, const LegTime& leg);

/// Every problem with a plan, in words (empty: valid): targets filled more than once or outside
/// the fill rule, sources used twice or outside the pick rule, groups not on one line, spacing not
/// stride × pitch, sizes that differ or exceed the fingers.
std::vector<std::string> plan_problems(const Plan& p, const PlacedTray& source, const std::vector<CellRef>& picks,
                                       const PlacedTray& target, const std::vector<CellRef>& fills,
                                       const PlanOptions& o);

}  // namespace tdk::thin

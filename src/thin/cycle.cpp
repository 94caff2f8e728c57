// The time of one trip of the cam end-effector paper's six-step cycle (Cui et al. 2022, §1.2).
#include "tdk/thin/cycle.hpp"

#include <algorithm>
#include <cmath>

#include "tdk/core/error.hpp"

namespace tdk::thin {

double Axis::time(double d) const {
  d = std::abs(d);
  if (d == 0.0) return 0.0;
  if (!recorded()) return kinematics::move_time(d, limits);
  const auto& D = table_distance;
  const auto& T = table_time;
  if (D.size() == 1) return T[0] * d / D[0];
  // Below the first entry: from rest (0, 0) to the first point.
  if (d <= D[0]) return T[0] * d / D[0];
  std::size_t k = 1;
  while (k + 1 < D.size() && D[k] < d) ++k;
  const double f = (d - D[k - 1]) / (D[k] - D[k - 1]);
  return T[k - 1] + f * (T[k] - T[k - 1]);
}

double Axis::progress(double d, double f) const {
  d = std::abs(d);
  f = std::clamp(f, 0.0, 1.0);
  if (d == 0.0) return 1.0;
  if (!recorded()) {
    const auto p = kinematics::plan_move(d, limits);
    return p.at(f * p.duration).s / d;
  }
  // A triangle of speed: s/d = 2f² up to half time, then the mirror.
  return f < 0.5 ? 2.0 * f * f : 1.0 - 2.0 * (1.0 - f) * (1.0 - f);
}

double SpacingDrive::time(double a, double b) const {
  if (a == b) return 0.0;
  TDK_ASSERT(angle);
  return kinematics::move_time(angle(b) - angle(a), motor);
}

double xy_time(const Gantry& g, Point a, Point b, char* which) {
  const double tx = g.x.time(b[0] - a[0]), ty = g.y.time(b[1] - a[1]);
  if (which) *which = tx >= ty ? 'x' : 'y';
  return std::max(tx, ty);
}

TripTiming time_trip(const Machine& m, Point from, double spacing_from, Point pick, double s_pick, Point place,
                     double s_place) {
  TripTiming t;
  const Gantry& g = m.gantry;
  t.move_to_source = xy_time(g, from, pick, &t.source_axis);
  t.spacing_to_source = m.drive.time(spacing_from, s_pick);
  t.descend_pick = g.z.time(g.travel_height + g.pick_depth);
  t.extend = m.cylinder.extend_time();
  t.rise_pick = t.descend_pick;
  t.move_to_target = xy_time(g, pick, place, &t.target_axis);
  t.spacing_to_target = m.drive.time(s_pick, s_place);
  t.descend_place = g.z.time(g.travel_height + g.place_depth);
  t.retract = m.cylinder.retract_time();
  t.rise_place = t.descend_place;

  // Steps 1–4: the descent starts when both the move and the spacing change are done.
  std::vector<Activity>& a = t.activities;
  const double d1 = std::max(t.move_to_source, t.spacing_to_source);
  t.wait_source = d1 - t.move_to_source;
  a.push_back({"move to source", "gantry XY", 1, 0.0, t.move_to_source, t.move_to_source >= t.spacing_to_source});
  a.push_back(
      {"spacing to source", "spacing drive", 1, 0.0, t.spacing_to_source, t.spacing_to_source > t.move_to_source});
  double c = d1;
  a.push_back({"descend", "gantry Z", 2, c, c + t.descend_pick, true});
  c += t.descend_pick;
  a.push_back({"needles in", "cylinders", 3, c, c + t.extend, true});
  c += t.extend;
  const double rise_start = c;
  a.push_back({"rise, pots out", "gantry Z", 4, c, c + t.rise_pick, true});
  c += t.rise_pick;

  // Step 5: the transfer, with the spacing change after the rise (or with it).
  const double s0 = m.spacing_start == SpacingStart::kAfterRise ? c : rise_start;
  const double move_end = c + t.move_to_target, spacing_end = s0 + t.spacing_to_target;
  const double d5 = std::max(move_end, spacing_end);
  t.wait_target = d5 - move_end;
  a.push_back({"move to target", "gantry XY", 5, c, move_end, move_end >= spacing_end});
  a.push_back({"spacing to target", "spacing drive", 5, s0, spacing_end, spacing_end > move_end});
  c = d5;

  // Step 6: descend, needles out, rise.
  a.push_back({"descend", "gantry Z", 6, c, c + t.descend_place, true});
  c += t.descend_place;
  a.push_back({"needles out", "cylinders", 6, c, c + t.retract, true});
  c += t.retract;
  a.push_back({"rise", "gantry Z", 6, c, c + t.rise_place, true});
  c += t.rise_place;
  t.duration = c;
  return t;
}

}  // namespace tdk::thin

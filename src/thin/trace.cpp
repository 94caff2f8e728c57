// The tool's position over a job, for drawings and animations.
#include <algorithm>
#include <cmath>

#include "tdk/thin/job.hpp"

namespace tdk::thin {

namespace {

// Position on an XY move started at time 0 from a to b, at time t.
Point xy_at(const Gantry& g, Point a, Point b, double t) {
  Point p = a;
  const Axis* ax[2] = {&g.x, &g.y};
  for (int i = 0; i < 2; ++i) {
    const double d = b[static_cast<std::size_t>(i)] - a[static_cast<std::size_t>(i)];
    const double T = ax[i]->time(d);
    const double f = T > 0.0 ? ax[i]->progress(d, t / T) : 1.0;
    p[static_cast<std::size_t>(i)] += d * f;
  }
  return p;
}

// Height on a vertical move of height h over [t0, t0 + T]: down (descend) or up.
// Height above the pick/place height during a dip that starts at t0: down over `down` from the
// travel height `h` to `depth` below, `hold` there (the cylinders), up over `up`.
double dip(const Axis& z, double h, double depth, double t0, double down, double hold, double up, double t) {
  const double H = h + depth;
  auto f = [&](double a, double T) { return T > 0.0 ? z.progress(H, (t - a) / T) : 1.0; };
  if (t < t0 + down) return H * (1.0 - f(t0, down)) - depth;
  if (t < t0 + down + hold) return -depth;
  return H * f(t0 + down + hold, up) - depth;
}

double lerp_time(double a, double b, double t0, double T, double t) {
  if (T <= 0.0 || t >= t0 + T) return b;
  if (t <= t0) return a;
  return a + (b - a) * (t - t0) / T;
}

}  // namespace

ToolFrame tool_at(const JobSpec& s, const JobResult& r, double t) {
  const Gantry& g = s.machine.gantry;
  ToolFrame f;
  t = std::clamp(t, 0.0, r.timing.total);
  f.t = t;
  Point from = g.home;
  const auto& order = r.route.order;
  double spacing = order.empty() ? 0.0 : r.plan.trips[static_cast<std::size_t>(order.front() - 1)].pick.spacing;
  double start = 0.0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Trip& trip = r.plan.trips[static_cast<std::size_t>(order[k] - 1)];
    const TripTiming& tt = r.timing.trips[k];
    if (t < start + tt.duration || (k + 1 == order.size() && !g.return_home)) {
      const double u = t - start;
      f.trip = static_cast<int>(k);
      // Steps 1–4 at the source.
      const double d1 = std::max(tt.move_to_source, tt.spacing_to_source);
      const double rise_end = d1 + tt.descend_pick + tt.extend + tt.rise_pick;
      const double move_end = rise_end + tt.move_to_target;
      const double d5 = move_end + tt.wait_target;
      const double s5 = s.machine.spacing_start == SpacingStart::kAfterRise ? rise_end : rise_end - tt.rise_pick;
      f.spacing = u < rise_end - tt.rise_pick
                      ? lerp_time(spacing, trip.pick.spacing, 0.0, tt.spacing_to_source, u)
                      : lerp_time(trip.pick.spacing, trip.place.spacing, s5, tt.spacing_to_target, u);
      if (u < d1) {
        f.xy = xy_at(g, from, trip.pick.tool, u);
        f.z = g.travel_height;
      } else if (u < rise_end) {
        f.xy = trip.pick.tool;
        f.z = dip(g.z, g.travel_height, g.pick_depth, d1, tt.descend_pick, tt.extend, tt.rise_pick, u);
      } else if (u < d5) {
        f.xy = xy_at(g, trip.pick.tool, trip.place.tool, u - rise_end);
        f.z = g.travel_height;
      } else {
        f.xy = trip.place.tool;
        f.z = dip(g.z, g.travel_height, g.place_depth, d5, tt.descend_place, tt.retract, tt.rise_place, u);
      }
      return f;
    }
    start += tt.duration;
    from = trip.place.tool;
    spacing = trip.place.spacing;
  }
  // The return home.
  f.trip = -1;
  f.xy = xy_at(g, from, g.home, t - start);
  f.z = g.travel_height;
  f.spacing = spacing;
  return f;
}

}  // namespace tdk::thin

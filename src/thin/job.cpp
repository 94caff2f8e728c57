// A whole thinning job: plan, route, timing, elasticities.
#include "tdk/thin/job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "tdk/core/error.hpp"

namespace tdk::thin {

namespace {

void check_axis(const Axis& a, const std::string& key, std::vector<SpecProblem>& out) {
  if (a.recorded()) {
    if (a.table_distance.size() != a.table_time.size())
      out.push_back({key + ".time_table_s",
                     fmt::format("{} times for {} distances", a.table_time.size(), a.table_distance.size()),
                     "one time per distance"});
    for (std::size_t i = 0; i < a.table_distance.size(); ++i) {
      const bool bad_d = !(a.table_distance[i] > (i ? a.table_distance[i - 1] : 0.0));
      const bool bad_t = i < a.table_time.size() && !(a.table_time[i] > (i ? a.table_time[i - 1] : 0.0));
      if (bad_d || bad_t) {
        out.push_back({key + (bad_d ? ".time_table_distance_mm" : ".time_table_s"),
                       fmt::format("entry {} does not increase (distances and times must rise from > 0)", i + 1),
                       "a recorded table: move distance and its time, ascending"});
        break;
      }
    }
    return;
  }
  if (!(a.limits.speed > 0.0) || std::isinf(a.limits.speed))
    out.push_back({key + ".speed_mm_per_s", "must be finite and > 0", ""});
  if (!(a.limits.acceleration > 0.0))
    out.push_back({key + ".acceleration_mm_per_s2", "must be > 0 (an axis without acceleration never moves)",
                   "give the axis's acceleration limit, or a recorded time table"});
  if (!(a.limits.jerk > 0.0)) out.push_back({key + ".jerk_mm_per_s3", "must be > 0", ""});
}

}  // namespace

std::vector<SpecProblem> validate(const JobSpec& s) {
  std::vector<SpecProblem> out;
  const Machine& m = s.machine;
  const SpacingDrive& d = m.drive;
  if (m.fingers < 1) out.push_back({"end_effector.fingers", "must be at least 1", ""});
  if (m.fingers > d.followers)
    out.push_back({"end_effector.fingers",
                   fmt::format("{} fingers, but the {} has {} followers", m.fingers, d.name, d.followers),
                   "one finger per follower: fewer fingers, or a drive with more followers (cam.grooves)"});
  if (s.plan.fingers != m.fingers)
    out.push_back({"end_effector.fingers", "the plan and the machine disagree on the finger count", ""});
  if (!d.angle) out.push_back({"cam", "no spacing drive angle given", ""});
  // Each tray's spacing must be one the drive can set (fingers > 1: a single finger needs none).
  for (auto [t, stride, key] :
       {std::tuple{&s.source, s.plan.source_stride, "source"}, std::tuple{&s.target, s.plan.target_stride, "target"}}) {
    if (stride < 1) out.push_back({fmt::format("{}.stride", key), "must be at least 1", ""});
    const double sp = stride * axis_pitch(t->tray, s.plan.axis);
    if (m.fingers > 1 && (sp < d.min_spacing - 1e-12 || sp > d.max_spacing + 1e-12))
      out.push_back(
          {fmt::format("{}.tray", key),
           fmt::format("tray '{}': pitch {:.2f} mm along the {} side × stride {} = {:.2f} mm is outside the {}'s "
                       "spacing range {:.2f}–{:.2f} mm",
                       t->tray.name, axis_pitch(t->tray, s.plan.axis) * 1e3, to_string(s.plan.axis), stride, sp * 1e3,
                       d.name, d.min_spacing * 1e3, d.max_spacing * 1e3),
           "another tray, stride or finger axis, or a drive sized for these trays (`tdk tray steps`)"});
  }
  if (select_cells(s.source.tray, s.pick).empty())
    out.push_back(
        {"source.pick",
         fmt::format("the pick rule ({}) selects no cell of tray '{}'", to_string(s.pick.pattern), s.source.tray.name),
         "check pick, phase, rows, columns and empty_cells"});
  if (select_cells(s.target.tray, s.fill).empty())
    out.push_back(
        {"target.fill",
         fmt::format("the fill rule ({}) selects no cell of tray '{}'", to_string(s.fill.pattern), s.target.tray.name),
         "check fill, phase, rows, columns and filled_cells"});
  check_axis(m.gantry.x, "gantry.x", out);
  check_axis(m.gantry.y, "gantry.y", out);
  check_axis(m.gantry.z, "gantry.z", out);
  if (!(d.motor.speed > 0.0) || std::isinf(d.motor.speed))
    out.push_back({"cam_drive.speed_r_per_min", "must be finite and > 0", ""});
  if (!(d.motor.acceleration > 0.0)) out.push_back({"cam_drive.acceleration_rad_per_s2", "must be > 0", ""});
  if (!(m.cylinder.extend_speed > 0.0)) out.push_back({"cylinder.extend_speed_mm_per_s", "must be > 0", ""});
  if (!(m.cylinder.retract_speed > 0.0)) out.push_back({"cylinder.retract_speed_mm_per_s", "must be > 0", ""});
  return out;
}

JobTiming time_job(const JobSpec& s, const Plan& p, const std::vector<int>& order) {
  JobTiming jt;
  const Machine& m = s.machine;
  Point at = m.gantry.home;
  // The fingers start at the first trip's source spacing (set while the machine waits at home).
  double spacing = order.empty() ? 0.0 : p.trips[static_cast<std::size_t>(order.front() - 1)].pick.spacing;
  for (int node : order) {
    const Trip& t = p.trips[static_cast<std::size_t>(node - 1)];
    TripTiming tt = time_trip(m, at, spacing, t.pick.tool, t.pick.spacing, t.place.tool, t.place.spacing);
    jt.total += tt.duration;
    jt.wait_for_spacing += tt.wait_source + tt.wait_target;
    jt.gantry_xy += tt.move_to_source + tt.move_to_target;
    jt.gantry_z += tt.descend_pick + tt.rise_pick + tt.descend_place + tt.rise_place;
    jt.cylinders += tt.extend + tt.retract;
    jt.trips.push_back(std::move(tt));
    at = t.place.tool;
    spacing = t.place.spacing;
  }
  if (m.gantry.return_home && !order.empty()) {
    jt.return_home = xy_time(m.gantry, at, m.gantry.home);
    jt.total += jt.return_home;
    jt.gantry_xy += jt.return_home;
  }
  jt.plants_per_min = jt.total > 0.0 ? 60.0 * p.plants / jt.total : 0.0;
  // The trip of median duration (ties: the first), the one a Gantt chart shows.
  std::vector<std::size_t> idx(jt.trips.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return jt.trips[a].duration < jt.trips[b].duration; });
  if (!idx.empty()) jt.typical_trip = idx[(idx.size() - 1) / 2];
  return jt;
}

const char* to_string(Limit l) {
  switch (l) {
    case Limit::kXySpeed: return "gantry XY speed";
    case Limit::kXyAcceleration: return "gantry XY acceleration";
    case Limit::kZSpeed: return "gantry Z speed";
    case Limit::kZAcceleration: return "gantry Z acceleration";
    case Limit::kDriveSpeed: return "spacing drive speed";
    case Limit::kDriveAcceleration: return "spacing drive acceleration";
    case Limit::kCylinderSpeed: return "cylinder speed";
  }
  return "?";
}

const char* resource(Limit l) {
  switch (l) {
    case Limit::kDriveSpeed:
    case Limit::kDriveAcceleration: return "spacing drive";
    case Limit::kCylinderSpeed: return "cylinders";
    default: return "gantry";
  }
}

Machine scaled(const Machine& m0, Limit l, double f) {
  Machine m = m0;
  auto speed = [f](Axis& a) {
    if (a.recorded())
      for (double& t : a.table_time) t /= f;
    else
      a.limits.speed *= f;
  };
  auto accel = [f](Axis& a) {
    if (!a.recorded()) a.limits.acceleration *= f;  // ∞ · f stays ∞
  };
  switch (l) {
    case Limit::kXySpeed: speed(m.gantry.x), speed(m.gantry.y); break;
    case Limit::kXyAcceleration: accel(m.gantry.x), accel(m.gantry.y); break;
    case Limit::kZSpeed: speed(m.gantry.z); break;
    case Limit::kZAcceleration: accel(m.gantry.z); break;
    case Limit::kDriveSpeed: m.drive.motor.speed *= f; break;
    case Limit::kDriveAcceleration: m.drive.motor.acceleration *= f; break;
    case Limit::kCylinderSpeed:
      m.cylinder.extend_speed *= f;
      m.cylinder.retract_speed *= f;
      break;
  }
  return m;
}

namespace {

// The leg from a trip's place point (or home, `from` null) to the next trip's pick point (or home,
// `to` null): the XY move or the spacing change, whichever is longer.
double out_leg(const JobSpec& s, const Trip* from, const Trip* to, double start_spacing) {
  const Machine& m = s.machine;
  const Point a = from ? from->place.tool : m.gantry.home;
  if (!to) return m.gantry.return_home ? xy_time(m.gantry, a, m.gantry.home) : 0.0;
  const double sp = from ? from->place.spacing : start_spacing;
  return std::max(xy_time(m.gantry, a, to->pick.tool), m.drive.time(sp, to->pick.spacing));
}

// The transfer of a trip (step 5), as time_trip takes it.
double transfer(const JobSpec& s, const Trip& t) {
  return std::max(xy_time(s.machine.gantry, t.pick.tool, t.place.tool),
                  s.machine.drive.time(t.pick.spacing, t.place.spacing));
}

// Node 0 home, node k trip k − 1.
CostMatrix route_costs(const JobSpec& s, const Plan& p) {
  const int n = static_cast<int>(p.trips.size()) + 1;
  CostMatrix c(n);
  const double s0 = p.trips.empty() ? 0.0 : p.trips.front().pick.spacing;
  auto trip = [&](int k) { return k == 0 ? nullptr : &p.trips[static_cast<std::size_t>(k - 1)]; };
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      if (a != b) c(a, b) = out_leg(s, trip(a), trip(b), s0);
  return c;
}

// One pass over every pair of trips of one size in route order: swap their target groups where it
// shortens the job (transfers of both, legs leaving both). Returns the swaps made.
int swap_pass(const JobSpec& s, Plan& p, const std::vector<int>& order) {
  const std::size_t n = order.size();
  const double s0 = p.trips.empty() ? 0.0 : p.trips.front().pick.spacing;
  auto at = [&](std::size_t k) -> Trip* { return k < n ? &p.trips[static_cast<std::size_t>(order[k] - 1)] : nullptr; };
  auto local = [&](std::size_t i, std::size_t j) {
    return transfer(s, *at(i)) + transfer(s, *at(j)) + out_leg(s, at(i), at(i + 1), s0) +
           out_leg(s, at(j), at(j + 1), s0);
  };
  int swaps = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (at(i)->place.cells.size() != at(j)->place.cells.size()) continue;
      const double before = local(i, j);
      std::swap(at(i)->place, at(j)->place);
      if (local(i, j) < before - 1e-12 * (1.0 + before)) {
        ++swaps;
      } else {
        std::swap(at(i)->place, at(j)->place);
      }
    }
  return swaps;
}

}  // namespace

JobResult run(const JobSpec& s, const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (auto probs = validate(s); !probs.empty()) {
    std::vector<Problem> ps;
    for (const auto& p : probs) ps.push_back(Problem{"", 0, 0, p.key, p.message, p.hint});
    throw InputError(ps);
  }
  JobResult r;
  const Machine& m = s.machine;
  const auto picks = select_cells(s.source.tray, s.pick), fills = select_cells(s.target.tray, s.fill);
  opt.report(0.0, "plan");
  // Pairing: the least transfer time; exact ties (one axis decides many legs) broken by the
  // straight-line distance, so equal-time pairings come out tidy.
  r.plan = make_plan(s.source, picks, s.target, fills, s.plan, [&](Point a, Point b) {
    return xy_time(m.gantry, a, b) + 1e-9 * std::hypot(b[0] - a[0], b[1] - a[1]);
  });

  // The route, then pairing and route improved together: swapping the target groups of two trips
  // of one size changes their transfers and the legs leaving them; a swap that shortens the job is
  // kept, and the route is searched again, until neither improves.
  opt.report(0.2, "route");
  if (opt.cancelled()) throw Cancelled();
  const int n = static_cast<int>(r.plan.trips.size()) + 1;
  r.route = n > 1 ? solve_route(route_costs(s, r.plan), s.route_passes) : RouteResult{};
  const double nn = r.route.nn_cost;
  int passes = r.route.passes;
  for (int round = 0; round < 20 && n > 2; ++round) {
    if (opt.cancelled()) throw Cancelled();
    if (swap_pass(s, r.plan, r.route.order) == 0) break;
    r.route = improve_route(route_costs(s, r.plan), r.route.order, s.route_passes);
    passes += r.route.passes;
    ++r.pairing_rounds;
  }
  r.route.nn_cost = nn;
  if (!r.route.converged)
    r.summary.warn(fmt::format("route search stopped at {} passes before it converged", r.route.passes));
  r.summary.iterations = passes;

  opt.report(0.6, "timing");
  r.timing = time_job(s, r.plan, r.route.order);

  // Which limit binds: the elasticity of the time per tray to each finite limit.
  const double h = 1.01;
  for (Limit l : {Limit::kXySpeed, Limit::kXyAcceleration, Limit::kZSpeed, Limit::kZAcceleration, Limit::kDriveSpeed,
                  Limit::kDriveAcceleration, Limit::kCylinderSpeed}) {
    if (l == Limit::kDriveAcceleration && std::isinf(m.drive.motor.acceleration)) continue;
    JobSpec up = s, dn = s;
    up.machine = scaled(m, l, h);
    dn.machine = scaled(m, l, 1.0 / h);
    const double tu = time_job(up, r.plan, r.route.order).total, td = time_job(dn, r.plan, r.route.order).total;
    r.elasticities.push_back({l, 0.0 - (std::log(tu) - std::log(td)) / (2.0 * std::log(h))});  // 0 − x: no −0
  }
  double best = -1.0, best_group = -1.0;
  for (const char* g : {"gantry", "spacing drive", "cylinders"}) {
    double sum = 0.0;
    for (const auto& e : r.elasticities)
      if (std::string(resource(e.limit)) == g) sum += e.value;
    if (sum > best_group) {
      best_group = sum;
      r.binding = g;
    }
  }
  for (const auto& e : r.elasticities)
    if (e.value > best) {
      best = e.value;
      r.binding_limit = e.limit;
    }
  if (r.plan.target_left > 0)
    r.summary.warn(fmt::format("{} target cells stay empty: the source has too few plants", r.plan.target_left));
  r.summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.summary.message =
      fmt::format("{} plants in {} trips, {:.1f} s per tray", r.plan.plants, r.plan.trips.size(), r.timing.total);
  opt.report(1.0, "done");
  return r;
}

double plants_per_min_at_xy_scale(const JobSpec& s, const JobResult& r, double k) {
  JobSpec q = s;
  q.machine = scaled(scaled(s.machine, Limit::kXySpeed, k), Limit::kXyAcceleration, k);
  return time_job(q, r.plan, r.route.order).plants_per_min;
}

double xy_scale_for(const JobSpec& s, const JobResult& r, double ppm) {
  if (!(ppm > 0.0)) return NAN;
  double lo = 1e-3, hi = 1e3;
  if (plants_per_min_at_xy_scale(s, r, hi) < ppm || plants_per_min_at_xy_scale(s, r, lo) > ppm) return NAN;
  for (int i = 0; i < 200 && hi / lo > 1.0 + 1e-12; ++i) {
    const double mid = std::sqrt(lo * hi);
    (plants_per_min_at_xy_scale(s, r, mid) < ppm ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

}  // namespace tdk::thin

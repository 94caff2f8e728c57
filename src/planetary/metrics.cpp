#include "tdk/planetary/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "tdk/core/units.hpp"
#include "tdk/optim/random.hpp"

namespace tdk::planetary {

namespace {
using tdk::units::kTwoPi;

std::size_t sample_of(const Trajectory& t, double alpha) {
  const std::size_t m = t.alpha.size();
  const double h = kTwoPi / static_cast<double>(m);
  return static_cast<std::size_t>(std::lround(alpha / h)) % m;
}
}  // namespace

std::vector<double> dynamic_x(const Trajectory& t, double v) {
  std::vector<double> x(t.x.size());
  for (std::size_t j = 0; j < x.size(); ++j) x[j] = t.x[j] + v * t.alpha[j] / t.omega;
  return x;
}

namespace {
// Tray frame: u = (cu, su) along the face (upward from the lower edge), n = (−su, cu) out of the face
// (the clamp's side).
double tray_distance_cs(double cu, double su, double ex, double ey, double px, double py) {
  const double dx = px - ex, dy = py - ey;
  const double along = dx * cu + dy * su, out = -dx * su + dy * cu;
  // The box {along ≥ 0, out ≤ 0}: a quarter plane, so the distance has four cases.
  if (along >= 0.0 && out <= 0.0) return -std::min(along, -out);
  if (along < 0.0 && out > 0.0) return std::hypot(along, out);
  return along < 0.0 ? -along : out;
}
}  // namespace

double tray_distance(const PlantingSpec& s, const Vec2& edge, const Vec2& p) {
  return tray_distance_cs(std::cos(s.tray_angle), std::sin(s.tray_angle), edge.x(), edge.y(), p.x(), p.y());
}

void path_metrics(const double* x, const double* y, const double* phi, std::size_t n, const PoseSamples& js,
                  const PlantingSpec& s, double omega, Metrics& m) {
  auto wrap = [](double a) { return a - kTwoPi * std::nearbyint(a / kTwoPi); };
  // Picking: the clamp angle at q1 and the chord q1–q3.
  m.picking_angle = wrap(phi[js.pick]);
  double xe = x[js.pick_end], ye = y[js.pick_end];
  if (js.pick_end_offset != 0.0) {
    const double u = std::clamp(js.pick_end_offset, -0.5, 0.5);
    const std::size_t jn = u > 0.0 ? (js.pick_end + 1) % n : (js.pick_end + n - 1) % n;
    xe += std::abs(u) * (x[jn] - xe);
    ye += std::abs(u) * (y[jn] - ye);
  }
  m.picking_depth = std::hypot(xe - x[js.pick], ye - y[js.pick]);
  // Lowest point: the planting moment; the pushing angle is the clamp's there.
  std::size_t jl = 0;
  for (std::size_t j = 1; j < n; ++j)
    if (y[j] < y[jl]) jl = j;
  // The lowest point between samples: the parabola through the lowest sample and its neighbours, the
  // clamp angle interpolated linearly to it (so the metrics do not depend on the grid to first order).
  const std::size_t jm = (jl + n - 1) % n, jp = (jl + 1) % n;
  const double curv = y[jm] - 2.0 * y[jl] + y[jp];
  const double off = curv > 0.0 ? std::clamp(0.5 * (y[jm] - y[jp]) / curv, -0.5, 0.5) : 0.0;  // in samples
  m.lowest_y = y[jl] - 0.25 * (y[jm] - y[jp]) * off;
  const double phil = phi[jl] + off * wrap(off > 0.0 ? phi[jp] - phi[jl] : phi[jl] - phi[jm]);
  m.pushing_angle = std::abs(wrap(phil));
  m.angle_difference = m.pushing_angle - m.picking_angle;
  // Uprightness: the seedling leaves the box along its normal (seed 002, §1.2.1 (2)), rides rigidly
  // in the clamp from q1 to the planting moment; its axis's angle to the ground, folded into [0, π/2].
  const double axis = (s.tray_angle - 0.5 * std::numbers::pi) + (phil - phi[js.pick]);
  double b = std::fmod(axis, std::numbers::pi);
  if (b < 0.0) b += std::numbers::pi;
  m.uprightness = std::min(b, std::numbers::pi - b);
  // Soil surface: given, or the mean height of the clamp at the two hole poses.
  m.surface_y = s.surface_y ? *s.surface_y : 0.5 * (y[js.hole_a] + y[js.hole_b]);
  m.planting_depth = m.surface_y - m.lowest_y;
  // Hole width: the excursion below the surface around the lowest point, on the dynamic path (time
  // runs on across the wrap); the surface crossings are interpolated linearly between samples.
  const double h = kTwoPi / static_cast<double>(n);
  const double vt = s.forward_speed * h / omega;  // dynamic x drift per sample
  const auto ln = static_cast<long>(n);
  auto at = [&](long k, double& xd, double& yd) {
    const auto j = static_cast<std::size_t>(((static_cast<long>(jl) + k) % ln + ln) % ln);
    xd = x[j] + vt * (static_cast<double>(jl) + static_cast<double>(k));
    yd = y[j];
  };
  double ends[2] = {0.0, 0.0};
  for (int side = 0; side < 2; ++side) {
    const long dir = side == 0 ? 1 : -1;
    double xp, yp;
    at(0, xp, yp);
    ends[side] = xp;
    for (long k = dir; std::abs(k) < ln; k += dir) {
      double xk, yk;
      at(k, xk, yk);
      if (yk >= m.surface_y) {
        const double f = (m.surface_y - yp) / (yk - yp);
        ends[side] = xp + f * (xk - xp);
        break;
      }
      ends[side] = xk;
      xp = xk;
      yp = yk;
    }
  }
  m.hole_width = m.planting_depth > 0.0 ? std::abs(ends[0] - ends[1]) : 0.0;
  // Seedling box: the clamp point from q3 on through q10 (sending, planting, return) stays out of it.
  const Vec2 edge = s.tray_edge ? *s.tray_edge : Vec2(x[js.pick], y[js.pick]);
  const double cu = std::cos(s.tray_angle), su = std::sin(s.tray_angle);
  m.tray_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t j = js.pick_end;; j = (j + 1) % n) {
    m.tray_clearance = std::min(m.tray_clearance, tray_distance_cs(cu, su, edge.x(), edge.y(), x[j], y[j]));
    if (j == js.pick_start) break;
  }
}

Metrics compute_metrics(const TrainDesign& d, const TrainGears& g, const Trajectory& t, const PlantingSpec& s) {
  Metrics m;
  const auto& pa = d.pose_alpha;
  auto at = [&](int pose) { return sample_of(t, pa[static_cast<std::size_t>(pose)]); };
  const PoseSamples js{at(s.picking_pose), at(s.picking_end_pose), at(s.hole_pose_a), at(s.hole_pose_b),
                       at(s.picking_start_pose)};
  path_metrics(t.x.data(), t.y.data(), t.phi.data(), t.x.size(), js, s, t.omega, m);
  const auto jl = static_cast<std::size_t>(std::min_element(t.y.begin(), t.y.end()) - t.y.begin());
  // Gearbox: carrier plus the planet's largest pitch radius and the allowance.
  m.gearbox_radius = d.L1 + *std::max_element(g.stage2.driven.r.begin(), g.stage2.driven.r.end()) + s.gearbox_allowance;
  // Quick return: working stroke q10 → q6 against the return q6 → q10.
  const double a10 = pa[static_cast<std::size_t>(s.picking_start_pose)];
  const double a6 = pa[static_cast<std::size_t>(s.planting_pose)];
  double work = std::fmod(a6 - a10 + 2 * kTwoPi, kTwoPi);
  m.quick_return = work / (kTwoPi - work);
  m.peak_down_speed = *std::min_element(t.vy.begin(), t.vy.end());
  m.speed_at_lowest = std::hypot(t.vx[jl] + s.forward_speed, t.vy[jl]);
  m.spacing = s.forward_speed * (kTwoPi / t.omega) / 2.0;
  return m;
}

const std::vector<std::string>& requirement_names() {
  static const std::vector<std::string> names = {"picking_angle", "pushing_angle",  "angle_difference",
                                                 "picking_depth", "gearbox_radius", "planting_depth",
                                                 "hole_width",    "uprightness",    "tray_clearance"};
  return names;
}

double requirement_violation(const Metrics& m, const Requirements& r, double w, double ma, double ml) {
  if (r.enforce == 0) return 0.0;
  auto on = [&](RequirementId id) { return (r.enforce >> id) & 1u; };
  auto below = [](double v, double lo, double mg) { return std::max(0.0, lo + mg - v); };
  auto above = [](double v, double hi, double mg) { return std::max(0.0, v - (hi - mg)); };
  double v = 0.0;
  if (on(kPickingAngle))
    v += w * (below(m.picking_angle, r.picking_angle_min, ma) + above(m.picking_angle, r.picking_angle_max, ma));
  if (on(kPushingAngle)) v += w * below(m.pushing_angle, r.pushing_angle_min, ma);
  if (on(kAngleDifference))
    v += w * (below(m.angle_difference, r.difference_min, ma) + above(m.angle_difference, r.difference_max, ma));
  // The chord q1–q3 is read at q3's timing between samples (PoseSamples::pick_end_offset), so it
  // keeps the plain length margin (three times it while q3 sat on the grid: 17.38 against 17.31 mm).
  if (on(kPickingDepth)) v += below(m.picking_depth, r.picking_depth_min, ml);
  if (on(kGearboxRadius)) v += above(m.gearbox_radius, r.gearbox_radius_max, ml);
  if (on(kPlantingDepth))
    v += below(m.planting_depth, r.planting_depth_min, ml) + above(m.planting_depth, r.planting_depth_max, ml);
  if (on(kHoleWidth)) v += above(m.hole_width, r.hole_width_max, ml);
  if (on(kUprightness)) v += w * below(m.uprightness, r.uprightness_min, ma);
  if (on(kTrayClearance)) v += below(m.tray_clearance, r.tray_clearance_min, ml);
  return v;
}

std::array<std::pair<const char*, int>, 6> metric_poses(const PlantingSpec& s) {
  return {{{"picking_pose", s.picking_pose},
           {"picking_end_pose", s.picking_end_pose},
           {"planting_pose", s.planting_pose},
           {"hole_pose_a", s.hole_pose_a},
           {"hole_pose_b", s.hole_pose_b},
           {"picking_start_pose", s.picking_start_pose}}};
}

CheckList requirement_checks(const Metrics& m, const Requirements& r) {
  using units::to_deg;
  using units::to_mm;
  const double inf = std::numeric_limits<double>::infinity();
  CheckList c;
  c.add(make_check("planetary.picking_angle", "picking angle (clamp at q1)", "deg", to_deg(m.picking_angle),
                   to_deg(r.picking_angle_min), to_deg(r.picking_angle_max), "Chen et al. 2026, §1.2.1 (1)"));
  c.add(make_check("planetary.pushing_angle", "pushing angle (clamp at the lowest point)", "deg",
                   to_deg(m.pushing_angle), to_deg(r.pushing_angle_min), inf, "Chen et al. 2026, §1.2.1 (5)"));
  c.add(make_check("planetary.angle_difference", "pushing − picking angle", "deg", to_deg(m.angle_difference),
                   to_deg(r.difference_min), to_deg(r.difference_max), "Chen et al. 2026, §1.2.1 (9)"));
  c.add(make_check("planetary.picking_depth", "picking depth (chord q1–q3)", "mm", to_mm(m.picking_depth),
                   to_mm(r.picking_depth_min), inf, "Chen et al. 2026, §1.2.1 (3)"));
  c.add(make_check("planetary.gearbox_radius", "gearbox rotation radius", "mm", to_mm(m.gearbox_radius), -inf,
                   to_mm(r.gearbox_radius_max), "Chen et al. 2026, §1.2.1 (10)"));
  c.add(make_check("planetary.planting_depth", "planting depth below the surface", "mm", to_mm(m.planting_depth),
                   to_mm(r.planting_depth_min), to_mm(r.planting_depth_max), "Chen et al. 2026, §1.2.1 (7)"));
  c.add(make_check("planetary.hole_width", "hole width (dynamic path below the surface)", "mm", to_mm(m.hole_width),
                   -inf, to_mm(r.hole_width_max), "Chen et al. 2026, §1.2.1 (6)"));
  c.add(make_check("planetary.uprightness", "uprightness (seedling axis to the ground at planting)", "deg",
                   to_deg(m.uprightness), to_deg(r.uprightness_min), 90.0, "Chen et al. 2026, §1.2.1 (8)"));
  c.add(make_check("planetary.tray_clearance", "clamp clear of the seedling box, q3 → q10", "mm",
                   to_mm(m.tray_clearance), to_mm(r.tray_clearance_min), inf,
                   "Chen et al. 2026, §1.2.1 (4) and Table 1 (q4)"));
  // Say which requirements the search enforced.
  for (auto& k : c.checks)
    for (unsigned i = 0; i < kRequirementCount; ++i)
      if (((r.enforce >> i) & 1u) && k.id == "planetary." + requirement_names()[i])
        k.note += k.note.empty() ? "enforced in the search" : "; enforced in the search";
  return c;
}

FlankLoad flank_load(const TrainDesign& d, const Trajectory& t, const ToleranceSpec& ts) {
  const std::size_t n = t.alpha.size();
  FlankLoad f;
  f.torque.resize(n);
  f.flank.resize(n);
  const double w = t.omega;
  const double f_cg = ts.arm_cg_fraction;
  const double k = ts.arm_gyration_radius > 0.0 ? ts.arm_gyration_radius : d.L2 / std::sqrt(12.0);
  const double m = ts.arm_mass;
  for (std::size_t j = 0; j < n; ++j) {
    // Centre of mass from the planet centre; the planet centre turns on the carrier at uniform speed.
    const double rx = f_cg * (t.x[j] - t.bx[j]), ry = f_cg * (t.y[j] - t.by[j]);
    const double apx = -w * w * (t.bx[j] - d.A.x()), apy = -w * w * (t.by[j] - d.A.y());
    const double ip = m * (k * k + rx * rx + ry * ry);
    // M_P = I_P φ̈ + m (r_G × a_P)_z − m (r_G × g)_z, g = (0, −g).
    f.torque[j] = ip * t.arm_alpha[j] + m * (rx * apy - ry * apx) + m * rx * ts.gravity;
    // The planet turns relative to the carrier at −direction·ψ′·ω: the drive flank carries the load
    // when the mesh torque points that way.
    const double w_rel = -static_cast<double>(d.direction) * t.dpsi[j] * w;
    f.flank[j] = f.torque[j] * w_rel >= 0.0 ? 1 : -1;
  }
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t jn = (j + 1) % n;
    if (f.flank[jn] == f.flank[j]) continue;
    // The zero of the torque between the two samples (linear), as a carrier angle.
    const double t0 = f.torque[j], t1 = f.torque[jn];
    const double u = t0 != t1 ? t0 / (t0 - t1) : 0.5;
    const double h = jn == 0 ? 2.0 * std::numbers::pi - t.alpha[j] : t.alpha[jn] - t.alpha[j];
    f.change_alpha.push_back(std::fmod(t.alpha[j] + u * h, 2.0 * std::numbers::pi));
  }
  std::sort(f.change_alpha.begin(), f.change_alpha.end());
  return f;
}

ToleranceResult tolerance_study(const TrainDesign& d, const TrainGears& g, const Trajectory& base,
                                const PlantingSpec& s, const ToleranceSpec& ts, const RunOptions& run) {
  ToleranceResult r;
  r.runs = ts.runs;
  auto mean_of = [](const std::vector<double>& v) {
    double a = 0.0;
    for (double x : v) a += x / static_cast<double>(v.size());
    return a;
  };
  const double r2 = mean_of(g.stage1.driven.r), r4 = mean_of(g.stage2.driven.r);
  r.load = flank_load(d, base, ts);
  r.nominal_gap = ts.backlash / r2 + ts.backlash / r4;  // 2δ at the design backlash
  const double tan_a = std::tan(ts.pressure_angle);
  const std::size_t n = base.alpha.size();
  std::vector<double> lag(n);
  std::vector<double> depth, hole, push, pick, upright, low;
  for (int k = 0; k < ts.runs; ++k) {
    if (run.cancelled()) {
      r.cancelled = true;
      return r;
    }
    // Two draws per run from the counter-based stream (slots 0 and 1 of four): the centre distances.
    const auto uk = static_cast<std::uint64_t>(k) * 4;
    auto u = [&](std::uint64_t i) { return 2.0 * optim::counter_uniform(ts.seed, 77, uk + i) - 1.0; };
    const double e12 = ts.center_distance_error * u(0), e34 = ts.center_distance_error * u(1);
    // A longer centre distance opens the backlash by 2 Δa tan α (involute teeth).
    const double j12 = std::max(0.0, ts.backlash + 2.0 * e12 * tan_a);
    const double j34 = std::max(0.0, ts.backlash + 2.0 * e34 * tan_a);
    // Half the gap of each mesh reaches the planet (gear 2's through gear 3, ratio about 1 on average).
    const double delta = 0.5 * (j12 / r2 + j34 / r4);
    for (std::size_t j = 0; j < n; ++j) lag[j] = -static_cast<double>(r.load.flank[j]) * delta;
    const Trajectory t = retrace(d, base, lag, e12 + e34);
    const Metrics m = compute_metrics(d, g, t, s);
    depth.push_back(m.planting_depth);
    hole.push_back(m.hole_width);
    push.push_back(m.pushing_angle);
    pick.push_back(m.picking_angle);
    upright.push_back(m.uprightness);
    low.push_back(m.lowest_y);
  }
  auto spread = [](const std::vector<double>& v) {
    // Two passes (mean, then squared deviations): no cancellation when the runs barely differ.
    Spread s;
    const double n = static_cast<double>(v.size());
    double a = 0.0;
    for (double x : v) a += x;
    s.mean = a / n;
    double a2 = 0.0;
    for (double x : v) a2 += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(a2 / n);
    s.min = *std::min_element(v.begin(), v.end());
    s.max = *std::max_element(v.begin(), v.end());
    return s;
  };
  r.planting_depth = spread(depth);
  r.hole_width = spread(hole);
  r.pushing_angle = spread(push);
  r.picking_angle = spread(pick);
  r.uprightness = spread(upright);
  r.lowest_y = spread(low);
  return r;
}

}  // namespace tdk::planetary

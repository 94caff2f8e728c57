#include "tdk/planetary/buildable.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"
#include "tdk/optim/minimize.hpp"

namespace tdk::planetary {

namespace {
using tdk::units::kTwoPi;

void add(std::vector<Problem>& p, std::string key, std::string message, std::string hint = {}) {
  p.push_back(Problem{"", 0, 0, std::move(key), std::move(message), std::move(hint)});
}
constexpr double kPenalty = 100.0;   // objective metres per metre-equivalent of violation
constexpr double kCapPenalty = 1e4;  // the designer's caps are hard: 0.01 mm over a cap costs 100 mm
// The requirements' margins in the search, for the difference between the search grid (ratio
// kinematics) and the reported design (through the gears, 3,600 samples); the picking depth has the
// same length margin, its chord read at q3's timing between samples (PoseSamples::pick_end_offset).
constexpr double kReqMarginAngle = 0.25 * 0.017453292519943295;
constexpr double kReqMarginLength = 0.3e-3;
constexpr int kGeom = 7;  // A_x, A_y, L1, L2, θ10, θ20, clamp offset

// Precomputed harmonics on the grid, and the evaluation of one candidate.
// The mechanism's geometry from the first kGeom entries of a search vector, in that order.
TrainDesign geometry_of(const std::vector<double>& x, const BuildableOptions& o) {
  TrainDesign d;
  d.A = Vec2(x[0], x[1]);
  d.L1 = x[2];
  d.L2 = x[3];
  d.theta10 = x[4];
  d.theta20 = x[5];
  d.clamp_offset = x[6];
  d.direction = o.direction;
  return d;
}

// The largest and smallest curvature (1/m) of the four pitch curves, each a polar curve R(θ) in its
// own gear's angle θ (Litvin et al. 2009, the chapter on centrodes: κ = (R² + 2R_θ² − R R_θθ) /
// (R² + R_θ²)^(3/2), > 0 convex). On the carrier-angle grid, g = e^s with s the harmonic series
// (dg = s′, d2g = s″ exact), I = mean/g, i12 = ks √I, i34 = √I / ks (seed 002, eq. (10)): both
// stages' ratios have (log i)′ = −s′/2. A driver's radius is a/(1 + i), its driven's a·i/(1 + i);
// d/dθ = c d/dα with c = 1 (sun 1), i12 (gear 2 and gear 3, one shaft), I (planet 4).
void curvature_on_grid(const std::vector<double>& g, const std::vector<double>& dg, const std::vector<double>& d2g,
                       double mean, double ks, double a12, double a34, double& kmax, double& kmin) {
  kmax = -std::numeric_limits<double>::infinity();
  kmin = std::numeric_limits<double>::infinity();
  auto kappa = [](double r, double r1, double r2) {
    return (r * r + 2.0 * r1 * r1 - r * r2) / std::pow(r * r + r1 * r1, 1.5);
  };
  for (std::size_t j = 0; j < g.size(); ++j) {
    const double I = mean / g[j], dI = -I * dg[j];       // (log I)′ = −s′
    const double u1 = -0.5 * dg[j], u2 = -0.5 * d2g[j];  // (log i)′, (log i)″ of both stages
    const double i12 = ks * std::sqrt(I), i34 = std::sqrt(I) / ks;
    // One stage at centre distance a: driver R, R′, R″ in α (the driven's are a − R, −R′, −R″).
    auto stage = [&](double i, double a, double* rd) {
      const double di = i * u1, d2i = i * (u2 + u1 * u1), q = 1.0 + i;
      rd[0] = a / q;
      rd[1] = -a * di / (q * q);
      rd[2] = -a * (d2i * q - 2.0 * di * di) / (q * q * q);
    };
    double s1[3], s2[3];
    stage(i12, a12, s1);
    stage(i34, a34, s2);
    // Radius R(α) on a gear whose own angle has d/dθ = c d/dα: R_θ = c R′, R_θθ = c (c′ R′ + c R″).
    auto on = [&](double r, double r1, double r2, double c, double dc) {
      const double k = kappa(r, c * r1, c * (dc * r1 + c * r2));
      kmax = std::max(kmax, k);
      kmin = std::min(kmin, k);
    };
    const double di12 = i12 * u1;
    on(s1[0], s1[1], s1[2], 1.0, 0.0);           // sun 1 (driver, angle α relative to the carrier)
    on(a12 - s1[0], -s1[1], -s1[2], i12, di12);  // gear 2
    on(s2[0], s2[1], s2[2], i12, di12);          // gear 3, on gear 2's shaft
    on(a34 - s2[0], -s2[1], -s2[2], I, dI);      // planet 4
  }
}

struct Evaluator {
  const std::vector<Pose>& q;
  const BuildableOptions& o;
  int m, k;
  std::vector<double> cosk, sink;  // [j * k + h]
  double lowest_pose;
  std::vector<double> qphi_;  // pose angles wrapped to [−π, π]
  double margin_;             // 1: 1 % of the ratio, 0.2° of slope, 0.2 mm of radius and depth; 0: none
  PlantingSpec planting_;     // the metric definitions; tray edge and soil surface default to the target poses

  Evaluator(const std::vector<Pose>& poses, const BuildableOptions& opt, int samples, double margin)
      : q(poses), o(opt), m(samples), k(opt.harmonics), margin_(margin) {
    cosk.resize(static_cast<std::size_t>(m * k));
    sink.resize(static_cast<std::size_t>(m * k));
    for (int j = 0; j < m; ++j)
      for (int h = 0; h < k; ++h) {
        const double a = kTwoPi * j / m * (h + 1);
        cosk[static_cast<std::size_t>(j * k + h)] = std::cos(a);
        sink[static_cast<std::size_t>(j * k + h)] = std::sin(a);
      }
    lowest_pose = q[0].y;
    for (const auto& p : q) {
      lowest_pose = std::min(lowest_pose, p.y);
      qphi_.push_back(p.phi - kTwoPi * std::nearbyint(p.phi / kTwoPi));
    }
    planting_ = o.planting;
    // The metric poses must exist: the defaults name q1…q10 of the seed's ten poses, so a study with
    // fewer poses has to say which of its poses play those roles (the capability does).
    for (const auto& [key, pose] : metric_poses(planting_))
      if (pose < 0 || static_cast<std::size_t>(pose) >= q.size())
        throw InputError(
            Problem{"", 0, 0, std::string("planting.") + key,
                    fmt::format("pose {} (zero-based {}) does not exist: there are {} poses", pose + 1, pose, q.size()),
                    "name which key pose plays this role"});
    if (!planting_.tray_edge) planting_.tray_edge = q[static_cast<std::size_t>(planting_.picking_pose)].p();
    if (!planting_.surface_y)
      planting_.surface_y = 0.5 * (q[static_cast<std::size_t>(planting_.hole_pose_a)].y +
                                   q[static_cast<std::size_t>(planting_.hole_pose_b)].y);
  }

  // ψ at a continuous carrier angle: ψ′ linear within each cell, so ψ is C¹ (needed by the polish).
  static double psi_at(const std::vector<double>& psi, const std::vector<double>& ip, double a) {
    const auto m = ip.size();
    const double h = kTwoPi / static_cast<double>(m);
    const double turns = std::floor(a / kTwoPi);
    const double u = a - turns * kTwoPi;
    const auto j = std::min(m - 1, static_cast<std::size_t>(u / h));
    const double t = u - h * static_cast<double>(j);
    return psi[j] + t * ip[j] + 0.5 * t * t / h * (ip[(j + 1) % m] - ip[j]) + turns * kTwoPi;
  }

  // Residuals (x, y, w·φ errors) of every pose; the design is z[0 … kGeom+2K), followed by the
  // carrier angles of poses 2…N (pose 1 at α = 0).
  void residuals(const std::vector<double>& z, std::vector<double>& r) const {
    const auto um = static_cast<std::size_t>(m);
    const auto nx = static_cast<std::size_t>(kGeom + 2 * k);
    std::vector<double> ip =
        inv_ratio_from_fourier(std::vector<double>(z.begin() + kGeom, z.begin() + static_cast<long>(nx)), m);
    std::vector<double> psi(um + 1, 0.0);
    const double hstep = kTwoPi / m;
    for (std::size_t j = 0; j < um; ++j) psi[j + 1] = psi[j] + 0.5 * hstep * (ip[j] + ip[(j + 1) % um]);
    TrainDesign d = geometry_of(z, o);
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double a = i == 0 ? 0.0 : z[nx + i - 1];
      const Pose p = clamp_pose(d, a, psi_at(psi, ip, a));
      r[3 * i] = p.x - q[i].x;
      r[3 * i + 1] = p.y - q[i].y;
      const double da = p.phi - q[i].phi;
      r[3 * i + 2] = o.angle_weight * (da - kTwoPi * std::nearbyint(da / kTwoPi));
    }
  }

  struct Detail {
    std::vector<int> assign;
    double obj = 0, pos = 0, ang = 0, penalty = 0, req = 0, rmin = 0, rmax = 0, slope = 0, gearbox = 0, lowest = 0;
    double kmax = 0, kmin = 0;  // curvature × min_curvature_radius, largest and smallest over the four curves
    Metrics metrics;
  };

  // Scratch of one evaluation, one per thread: sized on first use, reused afterwards, so the hot
  // loop allocates nothing (DE calls this hundreds of thousands of times).
  struct Work {
    std::vector<double> g, dg, d2g, ip, psi, px, py, ph, f, fn, fs, fsn;
    std::vector<int> arg, assign;
  };
  static Work& work() {
    thread_local Work w;
    return w;
  }

  // The objective; when `det` is given, also the assignment and the constraint values. With `viol`
  // the minimax pose error is returned and the weighted constraint violation goes to *viol (for the
  // ε-constrained search); without it the two are summed with the penalty weight.
  double operator()(const std::vector<double>& x, Detail* det = nullptr, double* viol = nullptr) const {
    const auto um = static_cast<std::size_t>(m);
    Work& w = work();
    w.g.resize(um);
    w.dg.resize(um);
    const bool curv = o.min_curvature_radius > 0.0;
    if (curv) w.d2g.resize(um);
    w.ip.resize(um);
    w.psi.resize(um + 1);
    w.px.resize(um);
    w.py.resize(um);
    w.ph.resize(um);
    w.f.resize(um);
    w.fn.resize(um);
    auto& g = w.g;
    auto& dg = w.dg;
    auto& ip = w.ip;
    auto& psi = w.psi;
    // 1. log ψ′ = g − log mean(e^g): closure by construction.
    double mean = 0.0;
    for (std::size_t j = 0; j < um; ++j) {
      double s = 0.0, ds = 0.0, d2s = 0.0;
      for (int h = 0; h < k; ++h) {
        const double a = x[static_cast<std::size_t>(kGeom + 2 * h)], b = x[static_cast<std::size_t>(kGeom + 2 * h + 1)];
        const double c = cosk[j * static_cast<std::size_t>(k) + static_cast<std::size_t>(h)];
        const double sn = sink[j * static_cast<std::size_t>(k) + static_cast<std::size_t>(h)];
        s += a * c + b * sn;
        ds += (h + 1) * (b * c - a * sn);
        if (curv) d2s -= (h + 1) * (h + 1) * (a * c + b * sn);
      }
      g[j] = std::exp(s);
      dg[j] = ds;
      if (curv) w.d2g[j] = d2s;
      mean += g[j];
    }
    mean /= static_cast<double>(m);
    const double hstep = kTwoPi / m;
    double ks = 0.0;
    for (std::size_t j = 0; j < um; ++j) {
      ip[j] = g[j] / mean;                              // ψ′
      ks += std::sqrt(ip[j]) / static_cast<double>(m);  // mean of I^(−1/2)
    }
    psi[0] = 0.0;
    for (std::size_t j = 0; j < um; ++j) psi[j + 1] = psi[j] + 0.5 * hstep * (ip[j] + ip[(j + 1) % um]);
    // 2. Constraints: ratio bounds, pitch-curve slope (tan ν = r′/r), gearbox radius.
    const double L1 = x[2], L2 = x[3];
    const double a34 = o.a34 > 0.0 ? o.a34 : L1 - o.a12;
    double v_ratio = 0.0, v_slope = 0.0, rmin = 1e300, rmax = 0.0, tmax = 0.0, r4max = 0.0;
    for (std::size_t j = 0; j < um; ++j) {
      const double I = 1.0 / ip[j];
      const double i12 = ks * std::sqrt(I), i34 = I / i12;
      rmin = std::min(rmin, I);
      rmax = std::max(rmax, I);
      // tan ν = r′/r: |g′| i12 / (2(1 + i12)) on gears 1, 2 and |g′| I / (2(1 + i34)) on gears 3, 4.
      const double t12 = std::abs(dg[j]) * i12 / (2.0 * (1.0 + i12));
      const double t34 = std::abs(dg[j]) * I / (2.0 * (1.0 + i34));
      tmax = std::max({tmax, t12, t34});
      r4max = std::max(r4max, a34 * i34 / (1.0 + i34));  // seed 002, eq. (12) for the planet
    }
    const double smax = std::atan(tmax);
    // Convex pitch curves of radius of curvature ≥ ρ_lim (a rack cutter's limit), from the harmonics'
    // exact derivatives: curvature_on_grid below.
    double kmax = 0.0, kmin = 0.0, v_curv = 0.0;
    if (curv) {
      curvature_on_grid(g, dg, w.d2g, mean, ks, o.a12, a34, kmax, kmin);
      kmax *= o.min_curvature_radius;
      kmin *= o.min_curvature_radius;
      v_curv = std::max(0.0, kmax - 1.0 + 0.01 * margin_) + std::max(0.0, 1e-3 * margin_ - kmin);
    }
    v_ratio = std::max(0.0, std::log(rmax / o.ratio_max) + 0.01 * margin_) +
              std::max(0.0, std::log(o.ratio_min / rmin) + 0.01 * margin_);
    v_slope = std::max(0.0, smax - o.max_slope + 0.0035 * margin_);
    const double gearbox = L1 + r4max + o.gearbox_allowance;
    const double v_gear = std::max(0.0, gearbox - o.max_gearbox_radius + 2e-4 * margin_) + std::max(0.0, -a34);
    // 3. The clamp over one turn and the cost of each pose at each sample.
    const double d = o.direction;
    const double Ax = x[0], Ay = x[1], th10 = x[4], th20 = x[5], off = x[6];
    const std::size_t n = q.size();
    auto& px = w.px;
    auto& py = w.py;
    auto& ph = w.ph;
    double ymin = 1e300;
    const double c10 = std::cos(th10), s10 = std::sin(th10);
    for (std::size_t j = 0; j < um; ++j) {
      const double a = hstep * static_cast<double>(j);
      const double t2 = th20 + d * (a - psi[j]);
      // cos/sin(θ10 + d·α) from the tabulated first harmonic.
      const double ca = cosk[j * static_cast<std::size_t>(k)], sa = d * sink[j * static_cast<std::size_t>(k)];
      px[j] = Ax + L1 * (c10 * ca - s10 * sa) + L2 * std::cos(t2);
      py[j] = Ay + L1 * (s10 * ca + c10 * sa) + L2 * std::sin(t2);
      ph[j] = t2 + off;
      ymin = std::min(ymin, py[j]);
    }
    const double v_depth = std::max(0.0, (lowest_pose - o.max_below_lowest) - ymin + 2e-4 * margin_);
    // Clamp angles wrapped once per sample, so a pose's angle error is one conditional turn away.
    for (std::size_t j = 0; j < um; ++j) ph[j] -= kTwoPi * std::nearbyint(ph[j] / kTwoPi);
    const bool capped = std::isfinite(o.position_cap) || std::isfinite(o.angle_cap);
    const double w2 = o.angle_weight * o.angle_weight;
    // Squared cost max(dp², w²·da²) (minimax is the same on squares; the root is taken at the end).
    auto cost = [&](std::size_t i, std::size_t j, double* pe = nullptr, double* ae = nullptr) {
      const double ex = px[j] - q[i].x, ey = py[j] - q[i].y;
      const double dp2 = ex * ex + ey * ey;
      double da = std::abs(ph[j] - qphi_[i]);
      if (da > std::numbers::pi) da = kTwoPi - da;
      double e = std::max(dp2, w2 * da * da);
      if (pe) *pe = std::sqrt(dp2);
      if (ae) *ae = da;
      if (capped) {
        const double dp = std::sqrt(dp2);
        if (dp > o.position_cap) e = std::max(e, std::pow(kCapPenalty * (dp - o.position_cap), 2));
        if (da > o.angle_cap) e = std::max(e, std::pow(kCapPenalty * o.angle_weight * (da - o.angle_cap), 2));
      }
      return e;
    };
    // 4. Minimax assignment of the poses, in order, to increasing samples (pose 1 at α = 0); the
    // back-pointers are kept when the assignment is needed (details, enforced requirements).
    // Ties of the minimax (every pose but the binding one is free within the bound) are broken by
    // the smallest sum of costs, so the timing of the other poses, which the requirement metrics
    // read, is each pose's own best and does not depend on the grid.
    auto& f = w.f;
    auto& fn = w.fn;
    auto& fs = w.fs;
    auto& fsn = w.fsn;
    fs.resize(um);
    fsn.resize(um);
    const bool need_assign = det != nullptr || o.requirements.enforce != 0;
    if (need_assign) w.arg.resize(n * um);
    const double inf = 1e300;
    std::fill(f.begin(), f.end(), inf);
    std::fill(fs.begin(), fs.end(), inf);
    f[0] = fs[0] = cost(0, 0);
    for (std::size_t i = 1; i < n; ++i) {
      double best = inf, bsum = inf;
      int bj = -1;
      for (std::size_t j = 0; j < um; ++j) {
        if (best < inf) {
          const double c = cost(i, j);
          fn[j] = std::max(best, c);
          fsn[j] = bsum + c;
        } else {
          fn[j] = fsn[j] = inf;
        }
        if (need_assign) w.arg[i * um + j] = bj;
        if (f[j] < best || (f[j] == best && fs[j] < bsum)) {
          best = f[j];
          bsum = fs[j];
          bj = static_cast<int>(j);
        }
      }
      f.swap(fn);
      fs.swap(fsn);
    }
    std::size_t last = 0;
    for (std::size_t j = 1; j < um; ++j)
      if (f[j] < f[last] || (f[j] == f[last] && fs[j] < fs[last])) last = j;
    const double minimax = std::sqrt(f[last]);
    const double penalty = 0.1 * v_ratio + 0.1 * v_slope + v_gear + v_depth + 0.1 * v_curv;
    double v_req = 0.0;
    Metrics met;
    if (need_assign) {
      w.assign.resize(n);
      std::size_t j = last;
      for (std::size_t i = n; i-- > 0;) {
        w.assign[i] = static_cast<int>(j);
        if (i > 0) j = static_cast<std::size_t>(w.arg[i * um + j]);
      }
      // 5. The path metrics of Table 4 on the search grid (the requirements the designer enforces).
      if (o.requirements.enforce != 0 || det) {
        auto js = [&](int pose) { return static_cast<std::size_t>(w.assign[static_cast<std::size_t>(pose)]); };
        const auto& s = planting_;
        PoseSamples ps{js(s.picking_pose), js(s.picking_end_pose), js(s.hole_pose_a), js(s.hole_pose_b),
                       js(s.picking_start_pose)};
        // q3 between samples: the vertex of the parabola through its cost at the assigned sample and
        // its neighbours, so the chord q1–q3 does not jump with the grid (the report reads it on a
        // ten times finer one).
        {
          const auto i3 = static_cast<std::size_t>(s.picking_end_pose);
          const std::size_t j3 = ps.pick_end;
          const double cm = cost(i3, (j3 + um - 1) % um), c0 = cost(i3, j3), cp = cost(i3, (j3 + 1) % um);
          const double curv = cm - 2.0 * c0 + cp;
          if (curv > 0.0) ps.pick_end_offset = std::clamp(0.5 * (cm - cp) / curv, -0.5, 0.5);
        }
        path_metrics(px.data(), py.data(), ph.data(), um, ps, s, s.omega, met);
        met.gearbox_radius = gearbox;
        const double wa = o.angle_weight > 0.0 ? o.angle_weight : 1e-3 / units::deg.to_si;
        v_req = requirement_violation(met, o.requirements, wa, kReqMarginAngle * margin_, kReqMarginLength * margin_);
      }
    }
    if (det) {
      det->assign = w.assign;
      det->pos = det->ang = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        double pe, ae;
        cost(i, static_cast<std::size_t>(det->assign[i]), &pe, &ae);
        det->pos = std::max(det->pos, pe);
        det->ang = std::max(det->ang, ae);
      }
      det->obj = minimax;
      det->penalty = penalty;
      det->req = v_req;
      det->metrics = met;
      det->rmin = rmin;
      det->rmax = rmax;
      det->slope = smax;
      det->kmax = kmax;
      det->kmin = kmin;
      det->gearbox = gearbox;
      det->lowest = ymin;
    }
    if (viol) {
      *viol = penalty + v_req;
      return minimax;
    }
    return minimax + kPenalty * (penalty + v_req);
  }
};

TrainDesign design_of(const std::vector<double>& x, const BuildableOptions& o, int samples) {
  TrainDesign d = geometry_of(x, o);
  d.a12 = o.a12;
  d.a34 = o.a34;
  d.inv_ratio = inv_ratio_from_fourier(std::vector<double>(x.begin() + kGeom, x.end()), samples);
  return d;
}

BuildableResult result_of(const std::vector<Pose>& q, const std::vector<double>& x, const BuildableOptions& o,
                          const std::vector<double>& alphas = {}) {
  BuildableResult r;
  const Evaluator ev(q, o, o.final_samples, 0.0);
  Evaluator::Detail det;
  ev(x, &det);
  r.design = design_of(x, o, o.final_samples);
  r.fourier.assign(x.begin() + kGeom, x.end());
  const auto psi = relative_rotation(r.design.inv_ratio);
  const double h = kTwoPi / o.final_samples;
  for (std::size_t i = 0; i < q.size(); ++i) {
    PoseResidual pr;
    const auto j = static_cast<std::size_t>(det.assign[i]);
    pr.alpha = alphas.empty() ? h * static_cast<double>(j) : alphas[i];
    pr.reached =
        clamp_pose(r.design, pr.alpha, alphas.empty() ? psi[j] : Evaluator::psi_at(psi, r.design.inv_ratio, pr.alpha));
    pr.position_error = std::hypot(pr.reached.x - q[i].x, pr.reached.y - q[i].y);
    pr.angle_error = kinematics::wrap_pi(pr.reached.phi - q[i].phi);
    r.design.pose_alpha.push_back(pr.alpha);
    r.residuals.push_back(pr);
  }
  r.objective = det.obj;
  r.max_position_error = det.pos;
  r.max_angle_error = det.ang;
  if (!alphas.empty()) {  // continuous pose timing (after the least-squares polish)
    r.objective = r.max_position_error = r.max_angle_error = 0.0;
    for (const auto& p : r.residuals) {
      r.max_position_error = std::max(r.max_position_error, p.position_error);
      r.max_angle_error = std::max(r.max_angle_error, std::abs(p.angle_error));
      r.objective = std::max(r.objective, std::max(p.position_error, o.angle_weight * std::abs(p.angle_error)));
    }
  }
  r.penalty = det.penalty;
  r.requirement_penalty = det.req;
  r.search_metrics = det.metrics;
  r.ratio_min = det.rmin;
  r.ratio_max = det.rmax;
  r.max_slope = det.slope;
  r.curvature_ratio_max = det.kmax;
  r.curvature_ratio_min = det.kmin;
  r.gearbox_radius = det.gearbox;
  r.lowest_path = det.lowest;
  return r;
}
// Least-squares polish at the final grid's pose timing: kept only when the minimax objective (with
// its penalties) improves. Reaches machine precision when the poses come from such a mechanism.
// Least-squares polish with continuous pose timing (the carrier angles of poses 2…N join the
// unknowns), started from the grid solution; kept only when the minimax objective (with its
// penalties) improves. Reaches machine precision when the poses come from such a mechanism.
void lm_polish(const std::vector<Pose>& q, const BuildableOptions& o, const optim::Box& box, std::vector<double>& best,
               std::vector<double>& alphas, long& evals) {
  const Evaluator fine(q, o, o.final_samples, 0.0);
  Evaluator::Detail det;
  const double f0 = fine(best, &det);
  const double h = kTwoPi / o.final_samples;
  std::vector<double> z = best;
  for (std::size_t i = 1; i < q.size(); ++i) z.push_back(h * det.assign[i]);
  optim::Residuals res = [&](const std::vector<double>& x, std::vector<double>& r) { fine.residuals(x, r); };
  optim::LmOptions lo;
  lo.max_iterations = 100;
  const optim::Result lm = optim::levenberg_marquardt(res, z, 3 * q.size(), lo);
  evals += lm.evaluations;
  std::vector<double> xl(lm.x.begin(), lm.x.begin() + static_cast<long>(best.size()));
  std::vector<double> al = {0.0};
  al.insert(al.end(), lm.x.begin() + static_cast<long>(best.size()), lm.x.end());
  bool ordered = true;
  for (std::size_t i = 1; i < al.size(); ++i) ordered = ordered && al[i] > al[i - 1] && al[i] < kTwoPi;
  std::vector<double> xc = xl;
  box.clamp(xc);
  if (!ordered || xc != xl) return;
  // The minimax objective at continuous timing, with the penalties of the grid evaluation.
  Evaluator::Detail d1;
  const double grid_obj = fine(xl, &d1);
  std::vector<double> r(3 * q.size());
  fine.residuals(lm.x, r);
  double mm = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i)
    mm = std::max({mm, std::hypot(r[3 * i], r[3 * i + 1]), std::abs(r[3 * i + 2])});
  const double f1 = mm + (grid_obj - d1.obj);
  // Enforced requirements keep the search's margin through the polish (the reported design is then
  // re-simulated through its gears, which moves the metrics by a few hundredths).
  bool keeps = true;
  if (o.requirements.enforce != 0) {
    const Evaluator guard(q, o, o.final_samples, 0.5);
    Evaluator::Detail dg;
    guard(xl, &dg);
    keeps = dg.req <= 0.0;
  }
  if (keeps && f1 < f0) {
    best = xl;
    alphas = al;
  }
}

optim::Box search_box(const BuildableOptions& o) {
  optim::Box box;
  box.lo = {-o.pivot_box, -o.pivot_box, o.L1_min, o.L2_min, -std::numbers::pi, -std::numbers::pi, -std::numbers::pi};
  box.hi = {o.pivot_box, o.pivot_box, o.L1_max, o.L2_max, std::numbers::pi, std::numbers::pi, std::numbers::pi};
  for (int h = 0; h < o.harmonics; ++h) {
    const double amp = 1.0 / (h + 1);  // smooth ratios: higher harmonics smaller
    box.lo.push_back(-amp);
    box.lo.push_back(-amp);
    box.hi.push_back(amp);
    box.hi.push_back(amp);
  }
  return box;
}
}  // namespace

std::vector<double> inv_ratio_from_fourier(const std::vector<double>& ab, int samples) {
  std::vector<double> ip(static_cast<std::size_t>(samples));
  double mean = 0.0;
  for (int j = 0; j < samples; ++j) {
    const double a = kTwoPi * j / samples;
    double s = 0.0;
    for (std::size_t h = 0; 2 * h + 1 < ab.size(); ++h)
      s += ab[2 * h] * std::cos((h + 1) * a) + ab[2 * h + 1] * std::sin((h + 1) * a);
    ip[static_cast<std::size_t>(j)] = std::exp(s);
    mean += std::exp(s) / samples;
  }
  for (double& v : ip) v /= mean;  // mean(ψ′) = 1: ψ(2π) = 2π
  return ip;
}

std::vector<Problem> validate(const BuildableOptions& o) {
  using units::to_deg;
  using units::to_mm;
  std::vector<Problem> p;
  if (!(std::isfinite(o.min_curvature_radius) && o.min_curvature_radius >= 0.0))
    add(p, "buildable.rack_cuttable",
        fmt::format("the radius-of-curvature limit {} mm must be finite and ≥ 0", to_mm(o.min_curvature_radius)));
  if (o.harmonics < 1 || o.harmonics > 12)
    add(p, "buildable.harmonics", fmt::format("harmonics = {} must be in [1, 12]", o.harmonics));
  if (o.samples < 36) add(p, "buildable.samples", fmt::format("samples = {} must be at least 36", o.samples));
  if (o.final_samples < 8)
    add(p, "buildable.final_samples", fmt::format("final_samples = {} must be at least 8", o.final_samples));
  if (!(o.ratio_min > 0.0 && o.ratio_min < 1.0))
    add(p, "buildable.ratio_min",
        fmt::format("ratio_min = {:g} must lie in (0, 1): a closing gear needs mean(1/I) = 1, so I < 1 somewhere "
                    "unless I ≡ 1",
                    o.ratio_min));
  if (!(o.ratio_max > 1.0))
    add(p, "buildable.ratio_max",
        fmt::format("ratio_max = {:g} must exceed 1: a closing gear needs I > 1 somewhere unless I ≡ 1", o.ratio_max));
  if (!(o.max_slope > 0.0 && o.max_slope < units::to_rad(86.0)))
    add(p, "buildable.max_slope_deg", fmt::format("max_slope_deg = {:g} must lie in (0, 86)", to_deg(o.max_slope)));
  if (!(o.a12 > 0.0)) add(p, "gears.a12_mm", fmt::format("a12_mm = {:g} must be positive", to_mm(o.a12)));
  if (!(o.L1_min > o.a12))
    add(p, "buildable.L1_min_mm",
        fmt::format("L1_min_mm = {:g} must exceed a12 = {:g} mm (the second stage needs room)", to_mm(o.L1_min),
                    to_mm(o.a12)));
  if (!(o.L1_max > o.L1_min))
    add(p, "buildable.L1_max_mm",
        fmt::format("L1_max_mm = {:g} must exceed L1_min_mm = {:g}: the bounds are empty", to_mm(o.L1_max),
                    to_mm(o.L1_min)));
  if (!(o.L2_min > 0.0))
    add(p, "buildable.L2_min_mm", fmt::format("L2_min_mm = {:g} must be positive", to_mm(o.L2_min)));
  if (!(o.L2_max > o.L2_min))
    add(p, "buildable.L2_max_mm",
        fmt::format("L2_max_mm = {:g} must exceed L2_min_mm = {:g}: the bounds are empty", to_mm(o.L2_max),
                    to_mm(o.L2_min)));
  if (!(o.max_gearbox_radius > o.L1_min))
    add(p, "buildable.max_gearbox_radius_mm",
        fmt::format("max_gearbox_radius_mm = {:g} must exceed the smallest carrier length L1_min_mm = {:g}",
                    to_mm(o.max_gearbox_radius), to_mm(o.L1_min)));
  if (!(o.pivot_box > 0.0))
    add(p, "buildable.pivot_box_mm", fmt::format("pivot_box_mm = {:g} must be positive", to_mm(o.pivot_box)));
  if (o.starts < 1) add(p, "buildable.starts", fmt::format("starts = {} must be at least 1", o.starts));
  if (o.generations < 1)
    add(p, "buildable.generations", fmt::format("generations = {} must be at least 1", o.generations));
  if (o.population != 0 && o.population < 4)
    add(p, "buildable.population",
        fmt::format("population = {}: so few individuals cannot evolve (each trial mixes three others)", o.population),
        "give at least 4, or 0 for 12 x the unknowns");
  return p;
}

BuildableResult evaluate_design(const std::vector<Pose>& q, const TrainDesign& d, const std::vector<double>& fourier,
                                const BuildableOptions& o) {
  std::vector<double> x = {d.A.x(), d.A.y(), d.L1, d.L2, d.theta10, d.theta20, d.clamp_offset};
  x.insert(x.end(), fourier.begin(), fourier.end());
  BuildableOptions oo = o;
  oo.harmonics = static_cast<int>(fourier.size() / 2);
  return result_of(q, x, oo);
}

BuildableResult refine_design(const std::vector<Pose>& q, const TrainDesign& d, const std::vector<double>& fourier,
                              const BuildableOptions& o) {
  BuildableOptions oo = o;
  oo.harmonics = static_cast<int>(fourier.size() / 2);
  std::vector<double> x = {d.A.x(), d.A.y(), d.L1, d.L2, d.theta10, d.theta20, d.clamp_offset};
  x.insert(x.end(), fourier.begin(), fourier.end());
  long evals = 0;
  std::vector<double> alphas;
  lm_polish(q, oo, search_box(oo), x, alphas, evals);
  BuildableResult r = result_of(q, x, oo, alphas);
  r.evaluations = evals;
  r.summary.message = "least-squares refinement of a given design";
  return r;
}

BuildableResult synthesize_buildable(const std::vector<Pose>& q, const BuildableOptions& o, const RunOptions& run) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t nv = static_cast<std::size_t>(kGeom + 2 * o.harmonics);
  const optim::Box box = search_box(o);
  const Evaluator ev(q, o, o.samples, 1.0);
  const optim::Objective f = [&ev](const std::vector<double>& x) { return ev(x); };
  // Global: several seeded DE starts; each start's best is polished by Nelder–Mead.
  std::vector<double> best;
  double fbest = 1e300;
  long evals = 0;
  for (int s = 0; s < o.starts && !run.cancelled(); ++s) {
    run.report(static_cast<double>(s) / o.starts, fmt::format("buildable search, start {}/{}", s + 1, o.starts));
    optim::DeOptions de;
    de.population = o.population > 0 ? o.population : static_cast<int>(12 * nv);
    de.generations = o.generations;
    de.seed = o.seed + static_cast<std::uint64_t>(s);
    de.threads = std::max(o.threads, run.threads);
    de.tol = 1e-9;
    de.cancel = run.cancel;
    // Enforced design requirements carve the feasible set into pockets; a fixed penalty leaves the
    // population in the first one it reaches (seed 002 with three of them enforced: 34 mm where the
    // nine together allow 17.4 mm). The ε-constrained DE compares by pose error while the violation
    // is within a level that shrinks to zero, so it crosses between pockets early and settles late.
    // Without requirements the gear-train penalties are mild and the plain DE is kept (on Table 2 it
    // finds 16.55 mm; the ε form 16.70 mm, and alternating the two per start still 16.55 mm). Both
    // use DE/current-to-best/1: DE/rand/1 with ε reaches only 66 mm in the same 600 generations.
    const optim::Result r = o.requirements.enforce != 0 ? static_cast<optim::Result>(optim::differential_evolution_eps(
                                                              [&ev](const std::vector<double>& x) {
                                                                double v = 0.0;
                                                                const double m = ev(x, nullptr, &v);
                                                                return std::pair<double, double>{m, v};
                                                              },
                                                              box, de))
                                                        : optim::differential_evolution(f, box, de);
    evals += r.evaluations;
    optim::NelderMeadOptions nm;
    nm.max_evaluations = 4000;
    nm.initial_step = 0.01;
    nm.cancel = run.cancel;
    const optim::Result p = optim::nelder_mead(f, r.x, box, nm);
    evals += p.evaluations;
    if (p.f < fbest) {
      fbest = p.f;
      best = p.x;
    }
  }
  if (run.cancelled()) {  // no design: the search was cut short
    BuildableResult res;
    res.evaluations = evals;
    res.summary.status = Status::kCancelled;
    res.summary.message = "interrupted";
    return res;
  }
  // The least-squares polish moves the pose timing off the grid; with enforced requirements the
  // timing the metrics were checked at is kept instead (the grid design is reported).
  std::vector<double> alphas;
  if (o.requirements.enforce == 0) lm_polish(q, o, box, best, alphas, evals);
  BuildableResult res = result_of(q, best, o, alphas);
  res.evaluations = evals;
  res.summary.iterations = o.starts;
  res.summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool feasible = res.penalty <= 1e-6, meets = res.requirement_penalty <= 1e-9;
  res.summary.status = feasible && meets ? Status::kConverged : Status::kNotConverged;
  res.summary.message =
      !feasible ? fmt::format("best design still violates a gear-train constraint (penalty {:.3g})", res.penalty)
      : !meets  ? fmt::format("best design still misses an enforced requirement ({:.3g} mm-equivalent)",
                              res.requirement_penalty * 1e3)
                : fmt::format("{} DE starts + Nelder–Mead, {} evaluations", o.starts, evals);
  return res;
}

}  // namespace tdk::planetary

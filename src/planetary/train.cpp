#include "tdk/planetary/train.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tdk/core/error.hpp"
#include "tdk/core/periodic_spline.hpp"
#include "tdk/core/units.hpp"

namespace tdk::planetary {

namespace {
using tdk::units::kTwoPi;

// A periodic interpolant of samples f_k at increasing body angles θ_k over one turn of length `turn`.
PeriodicSpline periodic_of(const std::vector<double>& theta, const std::vector<double>& f, double turn) {
  return PeriodicSpline(theta, f, turn, 0.0);
}
}  // namespace

std::vector<double> relative_rotation(const std::vector<double>& inv_ratio) {
  const std::size_t m = inv_ratio.size();
  const double h = kTwoPi / static_cast<double>(m);
  std::vector<double> psi(m + 1, 0.0);
  for (std::size_t j = 0; j < m; ++j) psi[j + 1] = psi[j] + 0.5 * h * (inv_ratio[j] + inv_ratio[(j + 1) % m]);
  return psi;
}

Pose clamp_pose(const TrainDesign& d, double alpha, double psi) {
  const double th1 = d.theta10 + d.direction * alpha;
  const double th2 = d.theta20 + d.direction * (alpha - psi);
  const Vec2 p = d.A + d.L1 * kinematics::unit(th1) + d.L2 * kinematics::unit(th2);
  return {p.x(), p.y(), th2 + d.clamp_offset};
}

TrainGears build_gears(const TrainDesign& d, double ks) {
  const std::size_t m = d.inv_ratio.size();
  TDK_ASSERT(m >= 8);
  TrainGears g;
  g.I.resize(m);
  double mean_rsqrt = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    g.I[j] = 1.0 / d.inv_ratio[j];  // seed 002, eq. (9)
    mean_rsqrt += 1.0 / std::sqrt(g.I[j]) / static_cast<double>(m);
  }
  // k_s so that gear 2 turns exactly once: (1/2π)∫ I^(−1/2) dα (trapezoid = mean on the periodic grid).
  g.ks = ks > 0.0 ? ks : mean_rsqrt;
  g.gear2_turn_ks1 = kTwoPi * mean_rsqrt;
  g.i12.resize(m);
  std::vector<double> i34(m);
  for (std::size_t j = 0; j < m; ++j) {
    g.i12[j] = g.ks * std::sqrt(g.I[j]);  // seed 002, eq. (10)
    i34[j] = g.I[j] / g.i12[j];
  }
  // Stage 1: eq. (11)–(14) with the sun as driver (its angle relative to the carrier is α).
  g.stage1 = gears::pitch_pair(g.i12, d.a12);
  // Stage 2 is driven by gear 3, whose own angle is δ2(α): resample i34 on a uniform δ2 grid.
  const std::vector<double>& d2 = g.stage1.driven.theta;
  const double turn2 = g.stage1.driven.turn;
  const PeriodicSpline s(d2, i34, turn2, 0.0);
  g.i34_on_d2.resize(m);
  for (std::size_t j = 0; j < m; ++j) g.i34_on_d2[j] = s.value(turn2 * static_cast<double>(j) / static_cast<double>(m));
  // The resampling moves mean(1/i34) off 1 by the spline's error (~1e-8); rescale so that the planet
  // closes exactly on the new grid (the closure the gear must have, not an interpolation artefact).
  if (ks <= 0.0) {
    double mean_inv = 0.0;
    for (double v : g.i34_on_d2) mean_inv += 1.0 / v / static_cast<double>(m);
    for (double& v : g.i34_on_d2) v *= mean_inv;
  }
  g.stage2 = gears::pitch_pair(g.i34_on_d2, d.stage2_distance());
  return g;
}

namespace {
// Fills positions, velocities and accelerations from ψ, ψ′, ψ″ samples.
void finish(const TrainDesign& d, double carrier_error, Trajectory& t) {
  const std::size_t m = t.alpha.size();
  const double w = t.omega, s = d.direction, L1 = d.L1 + carrier_error;
  t.x.resize(m);
  t.y.resize(m);
  t.phi.resize(m);
  t.bx.resize(m);
  t.by.resize(m);
  t.vx.resize(m);
  t.vy.resize(m);
  t.ax.resize(m);
  t.ay.resize(m);
  t.arm_omega.resize(m);
  t.arm_alpha.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    const double th1 = d.theta10 + s * t.alpha[j];
    const double th2 = d.theta20 + s * (t.alpha[j] - t.psi[j]);
    const double w1 = s * w, w2 = s * (1.0 - t.dpsi[j]) * w, a2 = -s * t.d2psi[j] * w * w;
    const double c1 = std::cos(th1), s1 = std::sin(th1), c2 = std::cos(th2), s2 = std::sin(th2);
    const double bx = d.A.x() + L1 * c1, by = d.A.y() + L1 * s1;
    t.bx[j] = bx;
    t.by[j] = by;
    t.x[j] = bx + d.L2 * c2;
    t.y[j] = by + d.L2 * s2;
    t.phi[j] = th2 + d.clamp_offset;
    // v = L1 ω1 n1 + L2 ω2 n2, n = (−sin, cos).
    t.vx[j] = -L1 * w1 * s1 - d.L2 * w2 * s2;
    t.vy[j] = L1 * w1 * c1 + d.L2 * w2 * c2;
    // a = −L1 ω1² u1 + L2 (α2 n2 − ω2² u2) (uniform carrier speed).
    t.ax[j] = -L1 * w1 * w1 * c1 + d.L2 * (-a2 * s2 - w2 * w2 * c2);
    t.ay[j] = -L1 * w1 * w1 * s1 + d.L2 * (a2 * c2 - w2 * w2 * s2);
    t.arm_omega[j] = w2;
    t.arm_alpha[j] = a2;
  }
}
}  // namespace

void trajectory_from_ratio(const TrainDesign& d, double omega, Trajectory& t) {
  const std::size_t m = d.inv_ratio.size();
  const double h = kTwoPi / static_cast<double>(m);
  const auto& ip = d.inv_ratio;
  t.omega = omega;
  t.alpha.resize(m);
  t.psi.resize(m);
  t.dpsi.resize(m);
  t.d2psi.resize(m);
  // ψ by the cumulative trapezoid (as relative_rotation), ψ″ by the fourth-order periodic central
  // difference (as gears::periodic_derivative), both into the reused buffers.
  double psi = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    t.alpha[j] = h * static_cast<double>(j);
    t.psi[j] = psi;
    psi += 0.5 * h * (ip[j] + ip[(j + 1) % m]);
    t.dpsi[j] = ip[j];
    const double fm2 = ip[(j + m - 2) % m], fm1 = ip[(j + m - 1) % m], fp1 = ip[(j + 1) % m], fp2 = ip[(j + 2) % m];
    t.d2psi[j] = (fm2 - 8.0 * fm1 + 8.0 * fp1 - fp2) / (12.0 * h);
  }
  finish(d, 0.0, t);
}

Trajectory trajectory_from_ratio(const TrainDesign& d, double omega) {
  Trajectory t;
  trajectory_from_ratio(d, omega, t);
  return t;
}

Trajectory trajectory_from_gears(const TrainDesign& d, const TrainGears& g, double omega, double planet_lag,
                                 double carrier_error) {
  const std::size_t m = d.inv_ratio.size();
  const double h = kTwoPi / static_cast<double>(m);
  // Pitch radii as periodic functions of each body's own angle.
  const auto& c1 = g.stage1.driver;
  const auto& c2 = g.stage1.driven;
  const auto& c3 = g.stage2.driver;
  const auto& c4 = g.stage2.driven;
  const PeriodicSpline r1 = periodic_of(c1.theta, c1.r, c1.turn), r2 = periodic_of(c2.theta, c2.r, c2.turn);
  const PeriodicSpline r3 = periodic_of(c3.theta, c3.r, c3.turn), r4 = periodic_of(c4.theta, c4.r, c4.turn);
  // Gear 3's angle is gear 2's; its pitch curve was sampled over gear 2's full turn (c2.turn), so
  // its body angle is δ2 scaled to that turn.
  const double s3 = c3.turn > 0.0 ? kTwoPi / c2.turn : 1.0;
  auto rhs = [&](double a, double d2, double d4, double& f2, double& f4) {
    f2 = r1.value(a) / r2.value(d2);             // rolling, stage 1
    f4 = f2 * r3.value(d2 * s3) / r4.value(d4);  // rolling, stage 2 (over gear 3's own angle)
  };
  Trajectory t;
  t.omega = omega;
  t.alpha.resize(m);
  t.psi.resize(m);
  t.dpsi.resize(m);
  double d2 = 0.0, d4 = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    const double a = h * static_cast<double>(j);
    t.alpha[j] = a;
    t.psi[j] = d4 + planet_lag;
    double k2[4], k4[4];
    rhs(a, d2, d4, k2[0], k4[0]);
    t.dpsi[j] = k4[0];
    rhs(a + 0.5 * h, d2 + 0.5 * h * k2[0], d4 + 0.5 * h * k4[0], k2[1], k4[1]);
    rhs(a + 0.5 * h, d2 + 0.5 * h * k2[1], d4 + 0.5 * h * k4[1], k2[2], k4[2]);
    rhs(a + h, d2 + h * k2[2], d4 + h * k4[2], k2[3], k4[3]);
    d2 += h / 6.0 * (k2[0] + 2 * k2[1] + 2 * k2[2] + k2[3]);
    d4 += h / 6.0 * (k4[0] + 2 * k4[1] + 2 * k4[2] + k4[3]);
  }
  t.d2psi = gears::periodic_derivative(t.dpsi, h);
  finish(d, carrier_error, t);
  return t;
}

Trajectory retrace(const TrainDesign& d, const Trajectory& base, double planet_lag, double carrier_error) {
  return retrace(d, base, std::vector<double>(base.alpha.size(), planet_lag), carrier_error);
}

Trajectory retrace(const TrainDesign& d, const Trajectory& base, const std::vector<double>& planet_lag,
                   double carrier_error) {
  TDK_ASSERT(planet_lag.size() == base.alpha.size());
  Trajectory t;
  t.omega = base.omega;
  t.alpha = base.alpha;
  t.psi = base.psi;
  for (std::size_t j = 0; j < t.psi.size(); ++j) t.psi[j] += planet_lag[j];
  t.dpsi = base.dpsi;
  t.d2psi = base.d2psi;
  finish(d, carrier_error, t);
  return t;
}

bool gears_close(const TrainGears& g) {
  return std::abs(g.stage1.driven.turn - 2 * std::numbers::pi) <= 1e-6 &&
         std::abs(g.stage2.driven.turn - 2 * std::numbers::pi) <= 1e-6;
}

}  // namespace tdk::planetary

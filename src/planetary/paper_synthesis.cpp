#include "tdk/planetary/paper_synthesis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "tdk/core/periodic_spline.hpp"
#include "tdk/core/units.hpp"
#include "tdk/optim/minimize.hpp"
#include "tdk/optim/varpro.hpp"

namespace tdk::planetary {

using kinematics::angle_of;
using kinematics::rotate;
using kinematics::wrap_pi;
using tdk::units::kTwoPi;

Vec2 moving_pivot(const std::vector<Pose>& q, const Vec2& B1, std::size_t i) {
  // seed 002, eq. (1): B_i = R_1i B_1, R_1i the planar displacement from pose 1 to pose i.
  const double phi1i = q[i].phi - q[0].phi;
  return q[i].p() + rotate(B1 - q[0].p(), phi1i);
}

std::array<double, 3> eq3_coefficients(const std::vector<Pose>& q, const Vec2& B1, std::size_t i) {
  // seed 002, eq. (3), as printed.
  const double c = std::cos(q[i].phi - q[0].phi), s = std::sin(q[i].phi - q[0].phi);
  const double xb = B1.x(), yb = B1.y(), x1 = q[0].x, y1 = q[0].y, xi = q[i].x, yi = q[i].y;
  const double c1 = 2.0 * (xb * (1 - c) + yb * s + x1 * c - y1 * s - xi);
  const double c2 = 2.0 * (yb * (1 - c) - xb * s + y1 * c + x1 * s - yi);
  const double c3 = 2.0 * (yi * xb - xi * yb + xi * y1 - yi * x1) * s +
                    2.0 * (xi * xb + yi * yb - xi * x1 - yi * y1) * c - 2.0 * yb * y1 - 2.0 * xb * x1 + yi * yi +
                    xi * xi + y1 * y1 + x1 * x1;
  return {c1, c2, c3};
}

double eq2_residual(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1, std::size_t i) {
  // seed 002, eq. (2): f_i = |B_i − A|² − |B_1 − A|².
  return (moving_pivot(q, B1, i) - A).squaredNorm() - (B1 - A).squaredNorm();
}

double eq5_objective(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1) {
  double F = 0.0;  // seed 002, eq. (5)
  for (std::size_t i = 1; i < q.size(); ++i) {
    const double f = eq2_residual(q, A, B1, i);
    F += f * f;
  }
  return F;
}

double length_objective(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1) {
  const double L11 = (B1 - A).norm();
  double s = 0.0;
  for (std::size_t i = 1; i < q.size(); ++i) {
    const double d = (moving_pivot(q, B1, i) - A).norm() - L11;
    s += d * d;
  }
  return s;
}

double length_variance(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1) {
  double m = 0.0, m2 = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double L = (moving_pivot(q, B1, i) - A).norm();
    m += L;
    m2 += L * L;
  }
  const double n = static_cast<double>(q.size());
  m /= n;
  return std::max(0.0, m2 / n - m * m);
}

bool best_fixed_pivot(const std::vector<Pose>& q, const Vec2& B1, Vec2& A, double& F) {
  // Eq. (2) is affine in A: f_i = −2 (B_i − B_1)·A + |B_i|² − |B_1|² (variable projection).
  optim::LinearLs<2> ls;
  const double b1 = B1.squaredNorm();
  for (std::size_t i = 1; i < q.size(); ++i) {
    const Vec2 Bi = moving_pivot(q, B1, i);
    ls.add(-2.0 * (Bi - B1), Bi.squaredNorm() - b1);
  }
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  const bool ok = ls.solve(a, F);
  A = a;
  return ok;
}

ChainSummary summarize_chain(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1) {
  ChainSummary c;
  c.A = A;
  c.B1 = B1;
  c.F = eq5_objective(q, A, B1);
  c.L11 = (B1 - A).norm();  // seed 002, eq. (7)
  c.L2 = (q[0].p() - B1).norm();
  c.L1_min = c.L1_max = c.L11;
  double m = 0.0, m2 = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double L = (moving_pivot(q, B1, i) - A).norm();
    m += L;
    m2 += L * L;
    c.L1_min = std::min(c.L1_min, L);
    c.L1_max = std::max(c.L1_max, L);
  }
  const double n = static_cast<double>(q.size());
  c.L1_mean = m / n;
  c.L1_std = std::sqrt(std::max(0.0, m2 / n - c.L1_mean * c.L1_mean));
  c.theta11 = angle_of(B1 - A);  // seed 002, eq. (6)
  c.theta21 = angle_of(q[0].p() - B1);
  c.length_objective = length_objective(q, A, B1);
  c.length_variance = length_variance(q, A, B1);
  return c;
}

PaperSynthesis synthesize_paper(const std::vector<Pose>& q, const PaperSynthesisOptions& o, const RunOptions& run) {
  const auto t0 = std::chrono::steady_clock::now();
  PaperSynthesis out;
  const int g = std::max(3, o.grid);
  const auto ug = static_cast<std::size_t>(g);
  const double step = 2.0 * o.bound / (g - 1);
  // 1. The projected objective F(B1) = min_A F(A, B1) on a grid over the box.
  std::vector<double> F(ug * ug);
  const auto cancelled = [&] {
    if (!run.cancelled()) return false;
    out.summary.status = Status::kCancelled;
    out.summary.message = "interrupted";
    return true;
  };
  for (std::size_t j = 0; j < ug; ++j) {
    if (cancelled()) return out;
    run.report(0.9 * static_cast<double>(j) / static_cast<double>(ug), "paper method: eq. (5) grid");
    for (std::size_t i = 0; i < ug; ++i) {
      const Vec2 B1(-o.bound + step * static_cast<double>(i), -o.bound + step * static_cast<double>(j));
      Vec2 A = Vec2::Zero();
      double f;
      F[j * ug + i] = best_fixed_pivot(q, B1, A, f) ? f : std::numeric_limits<double>::infinity();
    }
  }
  out.evaluations = static_cast<long>(ug * ug);
  // 2. Grid-local minima (no smaller 8-neighbour), best first.
  std::vector<std::size_t> minima;
  for (std::size_t j = 0; j < ug; ++j)
    for (std::size_t i = 0; i < ug; ++i) {
      const double v = F[j * ug + i];
      bool is_min = std::isfinite(v);
      for (int dj = -1; dj <= 1 && is_min; ++dj)
        for (int di = -1; di <= 1 && is_min; ++di) {
          const long ii = static_cast<long>(i) + di, jj = static_cast<long>(j) + dj;
          if ((di || dj) && ii >= 0 && jj >= 0 && ii < g && jj < g &&
              F[static_cast<std::size_t>(jj) * ug + static_cast<std::size_t>(ii)] < v)
            is_min = false;
        }
      if (is_min) minima.push_back(j * ug + i);
    }
  std::sort(minima.begin(), minima.end(), [&](std::size_t a, std::size_t b) { return F[a] < F[b]; });
  if (minima.size() > static_cast<std::size_t>(o.polish_starts))
    minima.resize(static_cast<std::size_t>(o.polish_starts));
  // 3. Levenberg–Marquardt on the N − 1 residuals of eq. (2) in the 4 unknowns, in mm (well scaled).
  const std::size_t m = q.size() - 1;
  optim::Residuals res = [&q](const std::vector<double>& x, std::vector<double>& r) {
    const Vec2 A(x[0] * 1e-3, x[1] * 1e-3), B1(x[2] * 1e-3, x[3] * 1e-3);
    for (std::size_t i = 1; i < q.size(); ++i) r[i - 1] = eq2_residual(q, A, B1, i) * 1e6;
  };
  double best = std::numeric_limits<double>::infinity();
  Vec2 bA = Vec2::Zero(), bB = Vec2::Zero();
  long lm_ev = 0;
  for (std::size_t k : minima) {
    if (cancelled()) return out;
    const Vec2 B1(-o.bound + step * static_cast<double>(k % ug), -o.bound + step * static_cast<double>(k / ug));
    Vec2 A = Vec2::Zero();
    double f;
    best_fixed_pivot(q, B1, A, f);
    const optim::Result r = optim::levenberg_marquardt(res, {A.x() * 1e3, A.y() * 1e3, B1.x() * 1e3, B1.y() * 1e3}, m);
    lm_ev += r.evaluations;
    const double Fm4 = r.f * 1e-12;
    if (Fm4 < best) {
      best = Fm4;
      bA = Vec2(r.x[0] * 1e-3, r.x[1] * 1e-3);
      bB = Vec2(r.x[2] * 1e-3, r.x[3] * 1e-3);
    }
  }
  out.evaluations += lm_ev;
  if (!std::isfinite(best)) {
    out.summary.status = Status::kFailed;
    out.summary.message = "eq. (5) is singular everywhere on the grid (too few distinct poses)";
    return out;
  }
  out.chain = summarize_chain(q, bA, bB);
  out.summary.status = Status::kConverged;
  out.summary.iterations = static_cast<long>(minima.size());
  out.summary.message = fmt::format("{}×{} projected grid, {} local polishes", g, g, minima.size());
  out.summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

RelativeAngles relative_angles(const std::vector<Pose>& q, const Vec2& A, const Vec2& B1, int direction) {
  RelativeAngles ra;
  const std::size_t n = q.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 Bi = moving_pivot(q, B1, i);
    ra.theta1.push_back(angle_of(Bi - A));  // seed 002, eq. (6), with B_i
    ra.theta2.push_back(angle_of(q[i].p() - Bi));
  }
  // Wrapped carrier steps, closing back to q1; their sum is the naive winding.
  std::vector<double> st(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    st[i] = wrap_pi(ra.theta1[(i + 1) % n] - ra.theta1[i]);
    total += st[i];
  }
  ra.raw_winding = static_cast<int>(std::lround(total / kTwoPi));
  double pos = 0.0, neg = 0.0;
  for (double s : st) (s > 0 ? pos : neg) += std::abs(s);
  ra.direction = direction != 0 ? (direction > 0 ? 1 : -1) : (neg >= pos ? -1 : 1);
  // Force exactly one turn in `direction`: move the most ambiguous steps (nearest ±π against the
  // sense) by a full turn until the winding is right.
  int w = ra.raw_winding;
  while (w != ra.direction) {
    const bool need_neg = w > ra.direction;
    std::size_t pick = 0;
    double bestv = need_neg ? -1e300 : 1e300;
    for (std::size_t i = 0; i < n; ++i)
      if (need_neg ? st[i] > bestv : st[i] < bestv) {
        bestv = st[i];
        pick = i;
      }
    st[pick] += need_neg ? -kTwoPi : kTwoPi;
    w += need_neg ? -1 : 1;
  }
  // α: carrier rotation in its own sense; ψ = Δθ2 (eq. (8)) = φ_1i − Δθ1i in the same sense.
  ra.alpha.assign(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) ra.alpha[i + 1] = ra.alpha[i] + ra.direction * st[i];
  const double d = ra.direction;
  ra.psi.resize(n + 1);
  for (std::size_t i = 0; i < n; ++i) ra.psi[i] = -d * (q[i].phi - q[0].phi) + ra.alpha[i];
  ra.psi[n] = kTwoPi;
  // Node ratios, eq. (9): I = dΔθ1/dΔθ2 between consecutive poses.
  for (std::size_t i = 0; i < n; ++i)
    ra.node_ratio.push_back((ra.alpha[i + 1] - ra.alpha[i]) / (ra.psi[i + 1] - ra.psi[i]));
  return ra;
}

SplineRatio spline_ratio(const RelativeAngles& ra, int samples) {
  SplineRatio sr;
  const std::size_t n = ra.alpha.size() - 1;
  // Chord-length parameter in the (α, ψ) plane (a non-uniform spline, as the seed says).
  std::vector<double> t(n), a(n), p(n);
  double acc = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = acc;
    a[i] = ra.alpha[i];
    p[i] = ra.psi[i];
    acc += std::hypot(ra.alpha[i + 1] - ra.alpha[i], ra.psi[i + 1] - ra.psi[i]);
  }
  const PeriodicSpline sa(t, a, acc, kTwoPi), sp(t, p, acc, kTwoPi);
  int neg = 0;
  for (int k = 0; k < samples; ++k) {
    const double u = acc * k / samples;
    const double da = sa.derivative(u), dp = sp.derivative(u);
    const double I = da / dp;
    sr.alpha.push_back(sa.value(u));
    sr.psi.push_back(sp.value(u));
    sr.ratio.push_back(I);
    if (!(I > 0.0)) ++neg;
    sr.max_abs_ratio = std::max(sr.max_abs_ratio, std::abs(I));
  }
  sr.negative_fraction = static_cast<double>(neg) / samples;
  return sr;
}

std::vector<Defect> detect_defects(const std::vector<Pose>& q, const ChainSummary& c, const RelativeAngles& ra,
                                   const SplineRatio& sr) {
  std::vector<Defect> d;
  const std::size_t n = q.size();
  auto next = [n](std::size_t i) { return static_cast<int>((i + 1) % n); };
  // Order defect: the carrier must advance between consecutive poses.
  if (ra.raw_winding == 0)
    d.push_back(
        {"winding", -1, -1, 0.0, "the wrapped carrier steps sum to 0 turns: the carrier angle was forced to one turn"});
  for (std::size_t i = 0; i < n; ++i) {
    const double da = ra.alpha[i + 1] - ra.alpha[i];
    if (da <= 0.0)
      d.push_back({"order", static_cast<int>(i), next(i), da,
                   fmt::format("carrier turns back by {:.2f}° from {} to {} (order defect)", units::to_deg(-da),
                               pose_name(i), pose_name(static_cast<std::size_t>(next(i))))});
  }
  // Relative angle not monotone: a negative ratio, which gears cannot give.
  for (std::size_t i = 0; i < n; ++i) {
    const double I = ra.node_ratio[i];
    if (!(I > 0.0))
      d.push_back({"negative_ratio", static_cast<int>(i), next(i), I,
                   fmt::format("ratio I = {:.3f} from {} to {}: ψ {} by {:.2f}° while the carrier turns {:.2f}°", I,
                               pose_name(i), pose_name(static_cast<std::size_t>(next(i))),
                               ra.psi[i + 1] < ra.psi[i] ? "falls" : "rises",
                               units::to_deg(std::abs(ra.psi[i + 1] - ra.psi[i])),
                               units::to_deg(ra.alpha[i + 1] - ra.alpha[i]))});
  }
  // Reach: with the fixed carrier length L11, |q − A| must lie in [|L11 − L2|, L11 + L2].
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (q[i].p() - c.A).norm();
    const double lo = std::abs(c.L11 - c.L2), hi = c.L11 + c.L2;
    if (r > hi || r < lo)
      d.push_back({"reach", static_cast<int>(i), static_cast<int>(i), r,
                   fmt::format("{} is {:.1f} mm from A, outside the reach {:.1f}–{:.1f} mm of L1 = {:.2f}, L2 = {:.2f}",
                               pose_name(i), units::to_mm(r), units::to_mm(lo), units::to_mm(hi), units::to_mm(c.L11),
                               units::to_mm(c.L2))});
  }
  // The spline of the relative angles: negative or extreme ratios.
  if (sr.negative_fraction > 0.0 || sr.max_abs_ratio > 10.0)
    d.push_back({"spline_ratio", -1, -1, sr.negative_fraction,
                 fmt::format("the cubic spline of ψ(α) gives I < 0 on {:.1f}% of its parameter, |I| up to {:.3g}",
                             100.0 * sr.negative_fraction, sr.max_abs_ratio)});
  // Closure with k_s = 1 (eq. (10)): gear 2 turns ∫ dα/√I, which is below 2π unless I is constant.
  if (sr.negative_fraction > 0.0) {
    d.push_back({"closure", -1, -1, std::numeric_limits<double>::quiet_NaN(),
                 "i12 = k_s√I is undefined where I < 0: no pitch curves, no closure"});
  } else {
    double turn = 0.0;
    const std::size_t m = sr.alpha.size();
    for (std::size_t k = 0; k < m; ++k) {
      const double da = (k + 1 < m ? sr.alpha[k + 1] : sr.alpha[0] + kTwoPi) - sr.alpha[k];
      turn += da / std::sqrt(sr.ratio[k]);
    }
    if (std::abs(turn - kTwoPi) > 1e-6)
      d.push_back({"closure", -1, -1, turn - kTwoPi,
                   fmt::format("with k_s = 1 gear 2 turns {:.2f}° per carrier turn, not 360° ({:+.2f}°)",
                               units::to_deg(turn), units::to_deg(turn - kTwoPi))});
  }
  return d;
}

}  // namespace tdk::planetary

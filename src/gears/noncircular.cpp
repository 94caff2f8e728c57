#include "tdk/gears/noncircular.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"

namespace tdk::gears {

namespace {
using tdk::units::kTwoPi;
}

std::vector<double> periodic_derivative(const std::vector<double>& f, double h) {
  const std::size_t n = f.size();
  std::vector<double> d(n);
  // Fourth-order central difference on the periodic grid.
  for (std::size_t j = 0; j < n; ++j) {
    const double fm2 = f[(j + n - 2) % n], fm1 = f[(j + n - 1) % n], fp1 = f[(j + 1) % n], fp2 = f[(j + 2) % n];
    d[j] = (fm2 - 8.0 * fm1 + 8.0 * fp1 - fp2) / (12.0 * h);
  }
  return d;
}

std::vector<double> driven_angle(const std::vector<double>& ratio) {
  const std::size_t m = ratio.size();
  const double h = kTwoPi / static_cast<double>(m);
  std::vector<double> d(m + 1, 0.0);
  for (std::size_t j = 0; j < m; ++j) d[j + 1] = d[j] + 0.5 * h * (1.0 / ratio[j] + 1.0 / ratio[(j + 1) % m]);
  return d;
}

std::vector<double> PitchCurve::curvature() const {
  std::vector<double> k(r.size());
  for (std::size_t j = 0; j < r.size(); ++j) {
    const double a = r[j] * r[j] + dr[j] * dr[j];
    k[j] = (a + dr[j] * dr[j] - r[j] * d2r[j]) / (a * std::sqrt(a));
  }
  return k;
}

std::vector<double> PitchCurve::slope_angle() const {
  std::vector<double> v(r.size());
  for (std::size_t j = 0; j < r.size(); ++j) v[j] = std::atan2(dr[j], r[j]);
  return v;
}

double PitchCurve::perimeter() const {
  // Trapezoid over the (non-uniform) body angles, closing the turn.
  double s = 0.0;
  const std::size_t n = r.size();
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t k = (j + 1) % n;
    const double dth = (k == 0 ? turn : theta[k]) - theta[j];
    s += 0.5 * dth * (std::hypot(r[j], dr[j]) + std::hypot(r[k], dr[k]));
  }
  return s;
}

void PitchCurve::points(std::vector<double>& x, std::vector<double>& y) const {
  x.resize(r.size());
  y.resize(r.size());
  for (std::size_t j = 0; j < r.size(); ++j) {
    x[j] = r[j] * std::cos(theta[j]);
    y[j] = r[j] * std::sin(theta[j]);
  }
}

PitchPair pitch_pair(const std::vector<double>& ratio, double a) {
  const std::size_t m = ratio.size();
  TDK_ASSERT(m >= 8 && a > 0.0);
  const double h = kTwoPi / static_cast<double>(m);
  PitchPair p;
  p.center_distance = a;
  const std::vector<double> di = periodic_derivative(ratio, h);  // di/dδ1
  const std::vector<double> d2 = driven_angle(ratio);
  auto& c1 = p.driver;
  auto& c2 = p.driven;
  c1.theta.resize(m);
  c1.r.resize(m);
  c2.theta.resize(m);
  c2.r.resize(m);
  std::vector<double> dr1(m), dr2_d1(m);
  for (std::size_t j = 0; j < m; ++j) {
    const double i = ratio[j];
    c1.theta[j] = h * static_cast<double>(j);
    c2.theta[j] = d2[j];
    c1.r[j] = a / (1.0 + i);      // Litvin: r1 = a/(1 + i)
    c2.r[j] = a * i / (1.0 + i);  // r2 = a − r1
    dr1[j] = -a * di[j] / ((1.0 + i) * (1.0 + i));
  }
  c1.turn = kTwoPi;
  c2.turn = d2[m];
  // Derivatives in each body's own angle: d/dδ2 = i · d/dδ1 (chain rule).
  c1.dr = dr1;
  c1.d2r = periodic_derivative(dr1, h);
  c2.dr.resize(m);
  for (std::size_t j = 0; j < m; ++j) c2.dr[j] = -dr1[j] * ratio[j];
  const std::vector<double> ddr2 = periodic_derivative(c2.dr, h);
  c2.d2r.resize(m);
  for (std::size_t j = 0; j < m; ++j) c2.d2r[j] = ddr2[j] * ratio[j];
  // Rolled arc lengths (they must agree sample by sample).
  p.driver_arc.assign(m + 1, 0.0);
  p.driven_arc.assign(m + 1, 0.0);
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t k = (j + 1) % m;
    p.driver_arc[j + 1] = p.driver_arc[j] + 0.5 * h * (std::hypot(c1.r[j], c1.dr[j]) + std::hypot(c1.r[k], c1.dr[k]));
    const double dth = d2[j + 1] - d2[j];
    p.driven_arc[j + 1] = p.driven_arc[j] + 0.5 * dth * (std::hypot(c2.r[j], c2.dr[j]) + std::hypot(c2.r[k], c2.dr[k]));
  }
  return p;
}

CuttingCheck cutting_check(const PitchCurve& c, double module, double pressure_angle_rad) {
  CuttingCheck k;
  k.module = module;
  const double perim = c.perimeter();
  k.teeth = std::max(1, static_cast<int>(std::lround(perim / (std::numbers::pi * module))));
  k.perimeter_error = perim - std::numbers::pi * module * k.teeth;
  const double s = std::sin(pressure_angle_rad);
  const double z_min = 2.0 / (s * s);
  k.undercut_limit = module * z_min / 2.0;
  const std::vector<double> kap = c.curvature();
  double min_cvx = std::numeric_limits<double>::infinity(), min_ccv = std::numeric_limits<double>::infinity();
  bool in = false;
  double start = 0.0;
  for (std::size_t j = 0; j < kap.size(); ++j) {
    if (kap[j] > 0) min_cvx = std::min(min_cvx, 1.0 / kap[j]);
    if (kap[j] < 0) min_ccv = std::min(min_ccv, -1.0 / kap[j]);
    if (kap[j] < 0 && !in) {
      in = true;
      start = c.theta[j];
    }
    if (kap[j] >= 0 && in) {
      in = false;
      k.concave_ranges.emplace_back(start, c.theta[j]);
    }
  }
  if (in) k.concave_ranges.emplace_back(start, c.turn);
  k.min_convex_radius = std::isfinite(min_cvx) ? min_cvx : 0.0;
  k.min_concave_radius = std::isfinite(min_ccv) ? min_ccv : 0.0;
  k.undercut = k.min_convex_radius < k.undercut_limit;
  return k;
}

double ellipse_ratio(double e, double d1) { return (1.0 + e * e - 2.0 * e * std::cos(d1)) / (1.0 - e * e); }

double ellipse_driver_radius(double semi_major, double e, double d1) {
  return semi_major * (1.0 - e * e) / (1.0 - e * std::cos(d1));
}

double ellipse_driven_angle(double e, double d1) {
  // Continuous branch of 2 atan(k tan(δ1/2)) over [0, 2π].
  const double k = (1.0 + e) / (1.0 - e);
  const double turns = std::floor((d1 + std::numbers::pi) / kTwoPi);
  const double u = d1 - turns * kTwoPi;  // in [−π, π)
  return 2.0 * std::atan(k * std::tan(0.5 * u)) + turns * kTwoPi;
}

}  // namespace tdk::gears

#include "tdk/core/periodic_spline.hpp"

#include <algorithm>
#include <cmath>

#include "tdk/core/error.hpp"

namespace tdk {

PeriodicSpline::PeriodicSpline(std::vector<double> t, std::vector<double> y, double period, double increment)
    : t_(std::move(t)), y_(std::move(y)), period_(period), increment_(increment) {
  TDK_ASSERT(t_.size() == y_.size() && t_.size() >= 3);
  const std::size_t n = t_.size();
  // Remove the linear trend so that the remainder is periodic.
  const double slope = increment_ / period_;
  for (std::size_t k = 0; k < n; ++k) y_[k] -= slope * t_[k];
  // Cyclic tridiagonal system for the second derivatives m_k, solved in O(n) by the Thomas
  // algorithm with a Sherman–Morrison correction for the two corner entries.
  auto h = [&](std::size_t k) {  // width of interval k (from node k to node k+1, cyclic)
    return k + 1 < n ? t_[k + 1] - t_[k] : t_[0] + period_ - t_[n - 1];
  };
  std::vector<double> a(n), b(n), c(n), r(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t km = (k + n - 1) % n, kp = (k + 1) % n;
    const double hl = h(km), hr = h(k);
    a[k] = hl / 6.0;
    b[k] = (hl + hr) / 3.0;
    c[k] = hr / 6.0;
    r[k] = (y_[kp] - y_[k]) / hr - (y_[k] - y_[km]) / hl;
  }
  const double alpha = c[n - 1], beta = a[0];  // corners A(n−1, 0) and A(0, n−1)
  const double gamma = -b[0];
  std::vector<double> bb = b;
  bb[0] -= gamma;
  bb[n - 1] -= alpha * beta / gamma;
  auto thomas = [&](std::vector<double> d) {
    std::vector<double> cp(n), x(n);
    cp[0] = c[0] / bb[0];
    d[0] /= bb[0];
    for (std::size_t k = 1; k < n; ++k) {
      const double den = bb[k] - a[k] * cp[k - 1];
      cp[k] = c[k] / den;
      d[k] = (d[k] - a[k] * d[k - 1]) / den;
    }
    x[n - 1] = d[n - 1];
    for (std::size_t k = n - 1; k-- > 0;) x[k] = d[k] - cp[k] * x[k + 1];
    return x;
  };
  const std::vector<double> x = thomas(r);
  std::vector<double> u(n, 0.0);
  u[0] = gamma;
  u[n - 1] = alpha;
  const std::vector<double> z = thomas(u);
  const double fact = (x[0] + beta * x[n - 1] / gamma) / (1.0 + z[0] + beta * z[n - 1] / gamma);
  m_.resize(n);
  for (std::size_t k = 0; k < n; ++k) m_[k] = x[k] - fact * z[k];
}

void PeriodicSpline::locate(double t, std::size_t& k, double& h, double& turns) const {
  turns = std::floor((t - t_[0]) / period_);
  const double u = t - turns * period_;
  // Binary search: the last node not after u.
  const auto it = std::upper_bound(t_.begin(), t_.end(), u);
  k = it == t_.begin() ? 0 : static_cast<std::size_t>(it - t_.begin()) - 1;
  h = u - t_[k];
}

PeriodicSpline::Interval PeriodicSpline::interval(double t) const {
  Interval i{};
  locate(t, i.k, i.x, i.turns);
  const std::size_t n = t_.size();
  i.kp = (i.k + 1) % n;
  i.w = i.k + 1 < n ? t_[i.k + 1] - t_[i.k] : t_[0] + period_ - t_[i.k];
  i.a = (i.w - i.x) / i.w;
  i.b = i.x / i.w;
  return i;
}

double PeriodicSpline::value(double t) const {
  const Interval i = interval(t);
  const double a = i.a, b = i.b, w = i.w;
  const double v = a * y_[i.k] + b * y_[i.kp] + ((a * a * a - a) * m_[i.k] + (b * b * b - b) * m_[i.kp]) * w * w / 6.0;
  return v + increment_ / period_ * (t_[i.k] + i.x) + i.turns * increment_;
}

double PeriodicSpline::derivative(double t) const {
  const Interval i = interval(t);
  const double a = i.a, b = i.b, w = i.w;
  const double d =
      (y_[i.kp] - y_[i.k]) / w + ((1.0 - 3.0 * a * a) * m_[i.k] + (3.0 * b * b - 1.0) * m_[i.kp]) * w / 6.0;
  return d + increment_ / period_;
}

}  // namespace tdk

#pragma once
// A periodic cubic interpolating spline (C², de Boor 1978, ch. IV) through nodes (t_k, y_k),
// k = 0..n−1, with period T in t and an increment D in y per period: y(t + T) = y(t) + D. Used for
// the relative-angle curves of a planetary train, whose angles grow by a full turn per cycle.
#include <vector>

namespace tdk {

class PeriodicSpline {
 public:
  /// Preconditions: n ≥ 3, t strictly increasing, t.back() < t.front() + period.
  PeriodicSpline(std::vector<double> t, std::vector<double> y, double period, double increment);
  double value(double t) const;
  double derivative(double t) const;

 private:
  // Locates t's interval k and the local coordinate h within it.
  void locate(double t, std::size_t& k, double& h, double& turns) const;
  // The interval of t: its nodes k and kp (wrapping), width w, the weights a = (w − x)/w and
  // b = x/w of the offset x into it, and the whole periods before it.
  struct Interval {
    std::size_t k, kp;
    double x, w, a, b, turns;
  };
  Interval interval(double t) const;
  std::vector<double> t_, y_, m_;  // nodes, values (trend removed), second derivatives
  double period_, increment_;
};

}  // namespace tdk

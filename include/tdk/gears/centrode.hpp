#pragma once
// A closed pitch curve (centrode) parametrised by arc length, the parameter a tool rolls along
// without slip (Litvin et al. 2009, "Noncircular Gears: Design and Generation", ch. 2: centrodes;
// the rolled arc lengths of two mating centrodes are equal). r(θ) is a C¹ cubic Hermite
// interpolant of the samples (r, dr/dθ) of a PitchCurve; the arc length is integrated per interval
// by 5-point Gauss–Legendre and inverted by Newton's method.
#include <vector>

#include "tdk/gears/noncircular.hpp"

namespace tdk::gears {

/// A point of the plane, m.
struct P2 {
  double x = 0.0, y = 0.0;
};

class Centrode {
 public:
  /// Precondition: the curve is closed (turn = 2π within 1e-9), at least 4 samples, r > 0.
  /// `scale` multiplies every radius (a scaled copy of the curve).
  explicit Centrode(const PitchCurve& c, double scale = 1.0);
  /// A circle of radius r (m), exact.
  static Centrode circle(double r);

  /// The local frame at arc length s (wrapped into [0, length)).
  struct Frame {
    P2 p;                    ///< point, m
    P2 t;                    ///< unit tangent, direction of increasing θ
    P2 n;                    ///< unit outward normal (t turned clockwise)
    double theta = 0.0;      ///< body angle, rad, in [0, 2π)
    double r = 0.0;          ///< radius, m
    double curvature = 0.0;  ///< 1/m, > 0 convex
  };
  Frame at(double s) const;
  double length() const { return s_.back(); }
  /// Body angle (rad, in [0, 2π)) at arc length s, and arc length at a body angle.
  double theta_at(double s) const;
  double s_at_theta(double theta) const;
  /// Radius r(θ), m.
  double radius(double theta) const;

 private:
  void eval(double theta, std::size_t k, double& r, double& dr, double& d2r) const;
  std::size_t interval(double theta) const;
  double arc(std::size_t k, double theta) const;  // arc length from node k to θ
  std::vector<double> th_, r_, dr_, s_;           // nodes (wrapped: size n + 1), cumulative arc
};

}  // namespace tdk::gears

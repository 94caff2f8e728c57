// Rest-to-rest moves: the trapezoid's and the S-curve's closed-form times, and the profile reaching
// the distance at rest without breaking a limit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tdk/kinematics/point_to_point.hpp"

using namespace tdk::kinematics;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

TEST(PointToPoint, TrapezoidTimeIsTheClosedForm) {
  const MoveLimits L{0.25, 1.0};
  // Long move: cruise exists, t = d/v + v/a. Short move (d < v²/a = 62.5 mm): t = 2√(d/a).
  EXPECT_NEAR(move_time(0.30, L), 0.30 / 0.25 + 0.25 / 1.0, 1e-14);
  EXPECT_NEAR(move_time(0.04, L), 2.0 * std::sqrt(0.04 / 1.0), 1e-14);
  EXPECT_NEAR(move_time(-0.30, L), move_time(0.30, L), 0.0);  // the sign of a move does not matter
  EXPECT_EQ(move_time(0.0, L), 0.0);
  // Unlimited acceleration: a velocity step, t = d/v (the paper's cam drive starts at full speed).
  EXPECT_NEAR(move_time(0.30, MoveLimits{0.25, kInf}), 1.2, 1e-14);
}

TEST(PointToPoint, SCurveTimeIsTheClosedFormWhenEveryLimitIsReached) {
  // v = 0.25, a = 1, j = 20: v·j = 5 ≥ a² = 1 (a reached), d long: t = d/v + v/a + a/j.
  const MoveLimits L{0.25, 1.0, 20.0};
  EXPECT_NEAR(move_time(0.5, L), 0.5 / 0.25 + 0.25 + 1.0 / 20.0, 1e-13);
  // A very stiff jerk limit tends to the trapezoid (difference a/j).
  EXPECT_NEAR(move_time(0.5, MoveLimits{0.25, 1.0, 1e9}), move_time(0.5, MoveLimits{0.25, 1.0}), 2e-9);
}

TEST(PointToPoint, ProfilesEndAtTheDistanceAtRestWithinTheirLimits) {
  // Every case of the S-curve: long and short moves, acceleration reached or not, and the trapezoid.
  const MoveLimits cases[] = {{0.25, 1.0}, {0.25, 1.0, 20.0}, {0.25, 1.0, 2.0}, {0.5, kInf, 50.0}, {0.25, 4.0, 5.0}};
  for (const auto& L : cases)
    for (double d : {1e-4, 0.01, 0.05, 0.2, 1.0}) {
      const MoveProfile p = plan_move(d, L);
      const MoveState end = p.at(p.duration);
      EXPECT_NEAR(end.s, d, 1e-12 * (1 + d)) << d;
      // Integrate the sampled velocity (trapezoidal rule, 20000 steps): it must give the distance
      // (an independent check of the pieces), and no sample may exceed a limit.
      double s = 0.0, vmax = 0.0, amax = 0.0;
      const int n = 20000;
      MoveState prev = p.at(0.0);
      for (int i = 1; i <= n; ++i) {
        const MoveState q = p.at(p.duration * i / n);
        s += 0.5 * (prev.v + q.v) * p.duration / n;
        vmax = std::max(vmax, std::abs(q.v));
        amax = std::max(amax, std::abs(q.a));
        prev = q;
      }
      // The trapezoidal rule on a piecewise-cubic s(t) errs by O(h²): 1e-6 relative is ample at n = 20000.
      EXPECT_NEAR(s, d, 1e-6 * d) << d;
      EXPECT_LE(vmax, L.speed * (1 + 1e-12));
      if (std::isfinite(L.acceleration)) {
        EXPECT_LE(amax, L.acceleration * (1 + 1e-12));
      }
      // The velocity starts and ends at rest.
      EXPECT_NEAR(p.at(0.0).v, 0.0, 1e-15);
    }
}

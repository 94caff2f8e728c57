// One trip of the six-step cycle against its closed form: trapezoidal moves on each axis, the
// cylinder's stroke over its speed, and a fixed rotation of the spacing drive at constant speed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "closed_forms.hpp"
#include "tdk/thin/cycle.hpp"

using namespace tdk::thin;

namespace {

using thin_test::trapezoid;

Machine test_machine(double drive_speed) {
  Machine m;
  m.fingers = 2;
  m.gantry.x.limits = {0.25, 1.0};
  m.gantry.y.limits = {0.25, 1.0};
  m.gantry.z.limits = {0.15, 1.0};
  m.gantry.travel_height = 0.06;
  m.cylinder = {0.05, 0.1, 0.125, 0.05};
  m.drive.followers = 2;
  m.drive.min_spacing = 0.02;
  m.drive.max_spacing = 0.06;
  m.drive.angle = [](double s) { return s / 0.01; };  // 1 rad per 10 mm of spacing
  m.drive.motor = {drive_speed, std::numeric_limits<double>::infinity()};
  return m;
}

}  // namespace

TEST(TripTiming, SingleTripMatchesTheClosedForm) {
  for (double omega : {2.0, 0.5}) {  // a fast drive (no wait) and a slow one (the arm waits)
    const Machine m = test_machine(omega);
    const Point from{0.0, 0.0}, pick{0.3, 0.1}, place{0.3, 0.45};
    const TripTiming t = time_trip(m, from, 0.030, pick, 0.035, place, 0.045);
    const double xy1 = std::max(trapezoid(0.3, 0.25, 1.0), trapezoid(0.1, 0.25, 1.0));  // 1.45 s (x decides)
    const double xy2 = trapezoid(0.35, 0.25, 1.0);                                      // 1.65 s (y)
    const double cam1 = 0.5 / omega, cam2 = 1.0 / omega;                                // 5 mm and 10 mm of spacing
    const double z = trapezoid(0.06, 0.15, 1.0);                                        // 0.55 s
    const double ext = 0.05 + 0.05 / 0.1, ret = 0.05 + 0.05 / 0.125;
    const double expect = std::max(xy1, cam1) + z + ext + z + std::max(xy2, cam2) + z + ret + z;
    EXPECT_NEAR(t.duration, expect, 1e-12) << omega;
    EXPECT_NEAR(t.wait_target, std::max(0.0, cam2 - xy2), 1e-12);
    EXPECT_EQ(t.source_axis, 'x');
    EXPECT_EQ(t.target_axis, 'y');
    // The critical activities tile the cycle without gaps: their durations add up to it.
    double crit = 0.0;
    for (const auto& a : t.activities)
      if (a.critical) crit += a.end - a.start;
    EXPECT_NEAR(crit, t.duration, 1e-12);
  }
}

TEST(TripTiming, SpacingChangeWithTheRiseHidesPartOfTheWait) {
  Machine m = test_machine(0.5);
  const TripTiming after = time_trip(m, {0, 0}, 0.030, {0.3, 0.1}, 0.035, {0.3, 0.45}, 0.045);
  m.spacing_start = SpacingStart::kWithRise;
  const TripTiming with = time_trip(m, {0, 0}, 0.030, {0.3, 0.1}, 0.035, {0.3, 0.45}, 0.045);
  // Starting the 2 s change 0.55 s earlier (the rise) shortens the 0.35 s wait to none.
  EXPECT_NEAR(after.wait_target, 2.0 - 1.65, 1e-12);
  EXPECT_NEAR(with.wait_target, 0.0, 1e-12);
  EXPECT_NEAR(after.duration - with.duration, 0.35, 1e-12);
}

TEST(Axis, RecordedTableInterpolatesAndExtrapolates) {
  Axis a;
  a.table_distance = {0.1, 0.2, 0.4};
  a.table_time = {0.5, 0.8, 1.2};
  EXPECT_NEAR(a.time(0.05), 0.25, 1e-15);  // from rest to the first entry
  EXPECT_NEAR(a.time(0.3), 1.0, 1e-15);
  EXPECT_NEAR(a.time(0.6), 1.6, 1e-15);  // the last slope, 2 s/m
  EXPECT_EQ(a.time(0.0), 0.0);
}

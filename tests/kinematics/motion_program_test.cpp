// Motion programmes: positions, scaling of the derivatives, joint continuity and jump sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tdk/kinematics/motion_program.hpp"

namespace tdk::kinematics {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(MotionProgram, RiseDwellFallReturnsToStart) {
  MotionProgram p(0.001);
  p.rise(0.0125, kPi, MotionLaw::kCycloidal).dwell(0.5).fall(0.0125, kPi, MotionLaw::kCycloidal);
  EXPECT_DOUBLE_EQ(p.length(), 2 * kPi + 0.5);
  EXPECT_NEAR(p.at(kPi).s, 0.0135, 1e-15);
  EXPECT_NEAR(p.at(kPi + 0.25).s, 0.0135, 1e-15);
  EXPECT_NEAR(p.at(p.length()).s, 0.001, 1e-15);
  // Peak velocity of a cycloidal rise: C_v·h/T = 2·0.0125/π.
  EXPECT_NEAR(p.peaks().v, 2 * 0.0125 / kPi, 1e-15);
  // Cycloidal segments join dwells with continuous acceleration everywhere.
  for (const Joint& j : p.joints(Boundary::kCyclic)) EXPECT_EQ(j.continuity, 2) << j.text();
}

TEST(MotionProgram, HarmonicAgainstDwellsReportsAccelerationJumps) {
  // Seed 001's cam: a harmonic rise of 12.5 mm over π and a harmonic return over π (eq. 1).
  const double h = 0.0125;
  MotionProgram p;
  p.rise(h, kPi, MotionLaw::kHarmonic).dwell(1.0).fall(h, kPi, MotionLaw::kHarmonic);
  const auto js = p.joints(Boundary::kRest);
  ASSERT_EQ(js.size(), 4u);
  // At every joint the acceleration jumps by π²/2 · h/T² = h/2 (T = π), velocity is continuous.
  for (const Joint& j : js) {
    EXPECT_EQ(j.continuity, 1) << j.text();
    EXPECT_NEAR(std::abs(j.da), h / 2.0, 1e-15);
    EXPECT_NEAR(j.dv, 0.0, 1e-15);
  }
  EXPECT_GT(js[0].da, 0.0);  // the rise starts with positive acceleration
}

TEST(MotionProgram, WindowStartingMidLawIsAVelocityJump) {
  // 128 → 72 on seed 001: the cam turns from s = 2.5 mm to s = 7.5 mm of the harmonic rise at once.
  const double h = 0.0125;
  const double u0 = std::acos(1 - 2.5 / 6.25) / kPi, u1 = std::acos(1 - 7.5 / 6.25) / kPi;
  const double omega = kPi / 2;  // 15 r/min, rad/s
  Segment g{SegmentKind::kRise, MotionLaw::kHarmonic, h, (u1 - u0) * kPi / omega, u0, u1, "128 → 72"};
  MotionProgram p(0.0025);
  p.add(g);
  EXPECT_NEAR(p.at(p.length()).s, 0.0075, 1e-15);
  EXPECT_NEAR(p.length(), 0.538, 5e-4);  // design-equations.md part 1 row 2: 0.538 s
  const auto js = p.joints(Boundary::kRest);
  ASSERT_EQ(js.size(), 2u);
  EXPECT_EQ(js[0].continuity, 0);
  // v = h/2·sin φ·ω at φ = 53.13°: 7.85 mm/s (row 4); at 101.54°: 9.62 mm/s.
  EXPECT_NEAR(js[0].dv * 1e3, 7.85, 5e-3);
  EXPECT_NEAR(-js[1].dv * 1e3, 9.62, 5e-3);
}

TEST(MotionProgram, DerivativesMatchFiniteDifferences) {
  MotionProgram p(0.0);
  p.rise(0.01, 0.7, MotionLaw::kPoly345).dwell(0.2).fall(0.004, 0.5, MotionLaw::kModifiedSine);
  p.rise(0.002, 0.3, MotionLaw::kHarmonic);
  const double h = 1e-6;
  // Central differences: truncation ~h²·s''''/6 < 1e-9 relative, rounding ~1e-16·s/h; 1e-6 of each
  // derivative's peak is ample.
  const ProgramPoint pk = p.peaks();
  for (double x : {0.05, 0.33, 0.61, 0.8, 1.0, 1.2, 1.37, 1.55, 1.65}) {
    const ProgramPoint m = p.at(x - h), q = p.at(x + h), c = p.at(x);
    EXPECT_NEAR((q.s - m.s) / (2 * h), c.v, 1e-6 * pk.v) << x;
    EXPECT_NEAR((q.v - m.v) / (2 * h), c.a, 1e-6 * pk.a) << x;
  }
}

TEST(MotionProgram, SamplesIncludeBothEnds) {
  MotionProgram p;
  p.rise(1.0, 2.0, MotionLaw::kUniform);
  const ProgramSamples s = p.sample(5);
  ASSERT_EQ(s.x.size(), 5u);
  EXPECT_DOUBLE_EQ(s.x.back(), 2.0);
  EXPECT_DOUBLE_EQ(s.s[2], 0.5);
  EXPECT_DOUBLE_EQ(s.v[1], 0.5);
  // A uniform rise from rest: velocity jumps by h/T at the start and back at the end.
  const auto js = p.joints();
  EXPECT_EQ(js.front().continuity, 0);
  EXPECT_DOUBLE_EQ(js.front().dv, 0.5);
  EXPECT_DOUBLE_EQ(js.back().dv, -0.5);
}

}  // namespace
}  // namespace tdk::kinematics

namespace tdk::kinematics {
namespace {

TEST(MotionProgram, JointVerdictsDoNotDependOnTheUnits) {
  // The same programmes in m, mm and km: a jump is judged against the programme's own scale, so
  // every unit gives the same continuity at every joint.
  for (double unit : {1.0, 1e-3, 1e3}) {
    MotionProgram p;
    p.rise(12.5 * unit, 0.5, MotionLaw::kCycloidal).dwell(0.5).fall(12.5 * unit, 0.5, MotionLaw::kCycloidal);
    for (const Joint& j : p.joints(Boundary::kRest)) EXPECT_EQ(j.continuity, 2) << unit << ": " << j.text();
    MotionProgram q;
    q.rise(12.5 * unit, 0.5, MotionLaw::kUniform);
    EXPECT_EQ(q.joints(Boundary::kRest).front().continuity, 0) << unit;
  }
}

}  // namespace
}  // namespace tdk::kinematics

// Simulated generation of tooth profiles against closed forms: the involute of a circular gear cut
// by a rack (and by a shaper), the textbook contact ratio, the undercut limit z_min = 2/sin²α, an
// elliptical pair (Litvin et al. 2009, ch. 3) meshing over a whole turn, and a golden profile.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "tdk/gears/generation.hpp"
#include "tdk/gears/mesh.hpp"

using namespace tdk::gears;

namespace {

constexpr double kPi = std::numbers::pi;
const double kAlpha = 20.0 * kPi / 180.0;

PitchCurve circle_curve(double r) {
  PitchCurve c;
  for (int j = 0; j < 16; ++j) {
    c.theta.push_back(2 * kPi * j / 16.0);
    c.r.push_back(r);
    c.dr.push_back(0.0);
    c.d2r.push_back(0.0);
  }
  c.turn = 2 * kPi;
  return c;
}

double inv(double a) { return std::tan(a) - a; }

// Largest circumferential distance (m) of the flank vertices with radius in [r_lo, r_hi] from the
// closed-form involute flanks of a tooth of thickness s_p on the pitch circle r, teeth at θ = k·2π/z.
double involute_error(const GearTeeth& g, double r, int z, double s_p, double r_lo, double r_hi, int& n) {
  const double rb = r * std::cos(kAlpha);
  double worst = 0.0;
  n = 0;
  for (const P2& q : g.outline) {
    const double rho = std::hypot(q.x, q.y);
    if (rho < r_lo || rho > r_hi) continue;
    const double th = std::atan2(q.y, q.x);
    const double pitch_angle = 2 * kPi / z;
    const double k = std::round(th / pitch_angle);
    const double off = std::abs(th - k * pitch_angle);  // from the nearest tooth centre
    const double half = s_p / (2 * r) + inv(kAlpha) - inv(std::acos(rb / rho));
    worst = std::max(worst, rho * std::abs(off - half));
    ++n;
  }
  return worst;
}

}  // namespace

TEST(ToothGeneration, RackOnACircleCutsTheClosedFormInvolute) {
  // z = 40, m = 1 mm, ISO 53 rack; the flank between the form circle and the tip circle is an involute.
  const double m = 1e-3;
  const int z = 40;
  const double r = 0.5 * m * z;
  GenerationSpec g;
  g.tooth.module = m;
  g.thinning = 0.02e-3;
  const GearTeeth t = generate_teeth(Centrode::circle(r), z, g);
  EXPECT_EQ(t.teeth, z);
  EXPECT_NEAR(t.module, m, 1e-15);
  int n = 0;
  // Every envelope point is exact (one cutter point, one gear point), except the two tip crossings
  // of each space, interpolated on a flank chord (sagitta ≈ 0.2 µm): 1 µm is the bound, and
  // the other points match to rounding.
  const double err = involute_error(t, r, z, 0.5 * kPi * m - g.thinning, r - 0.7 * m, r + m - 1e-9, n);
  EXPECT_GT(n, 40 * 2 * 10);
  EXPECT_LT(err, 1e-6);
  const double inner = involute_error(t, r, z, 0.5 * kPi * m - g.thinning, r - 0.7 * m, r + 0.9 * m, n);
  EXPECT_LT(inner, 1e-10);
  EXPECT_TRUE(polygon_is_simple(t.outline));
  EXPECT_GT(polygon_area(t.outline), 0.0);
  for (const Space& s : t.spaces) EXPECT_EQ(s.undercut_area, 0.0);
  // Top land of the standard tooth on 40 teeth: 2 r_a (s_p/(2r) + inv α − inv α_a) (closed form).
  const double ra = r + m, aa = std::acos(r * std::cos(kAlpha) / ra);
  const double land = 2 * ra * ((0.5 * kPi * m - g.thinning) / (2 * r) + inv(kAlpha) - inv(aa));
  for (const Tooth& th : t.tooth) EXPECT_NEAR(th.top_land, land, 2e-3 * land);  // chord vs arc of 24 samples
}

TEST(ToothGeneration, ShaperOnACircleCutsAnInvoluteToo) {
  // An involute shaper generates an involute on a circle as well; the shaper is itself a polygon of
  // generated points, so its normals are approximate: 2 µm.
  const double m = 1e-3;
  const int z = 36;
  const double r = 0.5 * m * z;
  GenerationSpec g;
  g.tooth.module = m;
  g.cutter.kind = CutterKind::kShaper;
  g.cutter.shaper_teeth = 20;
  const GearTeeth t = generate_teeth(Centrode::circle(r), z, g);
  int n = 0;
  const double err = involute_error(t, r, z, 0.5 * kPi * m, r - 0.6 * m, r + m - 1e-9, n);
  EXPECT_GT(n, 36 * 2 * 5);
  EXPECT_LT(err, 2e-6);
  EXPECT_TRUE(polygon_is_simple(t.outline));
  EXPECT_NEAR(t.cutter_pitch_radius, 0.01, 1e-15);
}

TEST(ToothGeneration, CircularPairOfRatioTwoHasTheTextbookContactRatio) {
  // 24 and 48 teeth, tip round 0.2·m: the involute reaches below where the mating tip ends (the
  // textbook formula assumes it; with ρ = 0.38 on 20 teeth the form circle cuts the path by 4e-4).
  const double m = 1e-3;
  const int z1 = 24, z2 = 48;
  const double r1 = 0.5 * m * z1, r2 = 0.5 * m * z2;
  PairSpec s;
  s.driver.tooth.module = m;
  s.driven.tooth.module = m;
  s.driver.tooth.tip_radius = s.driven.tooth.tip_radius = 0.2;
  const MeshedPair p = mesh_pair(circle_curve(r1), circle_curve(r2), r1 + r2, s);
  EXPECT_EQ(p.count.teeth, z1);
  EXPECT_EQ(p.driven_teeth, z2);
  const double eps = involute_contact_ratio(z1, z2, m, kAlpha, 1.0);
  EXPECT_NEAR(eps, 1.66, 0.03);  // the familiar value of a 24/48 pair
  // The tip crossings are interpolated on flank chords 0.08·m long and on the tip curve's chords
  // (each ≈ 0.2 µm of rack height): 5e-4 of the contact ratio.
  for (double e : p.contact_ratio) EXPECT_NEAR(e, eps, 5e-4);
  // Zero backlash, conjugate involutes: they touch but do not penetrate beyond the chords' sagitta.
  for (double d : p.penetration) EXPECT_LT(d, 1e-6);
  for (const auto& c : p.checks.checks) EXPECT_TRUE(c.pass) << c.gear << " " << c.id << " " << c.note;
}

TEST(ToothGeneration, UndercutAppearsBelowTheRackLimit) {
  // z_min = 2 h/sin²α with the straight flank's depth h = (1.25 − 0.38(1 − sin α))·m = 1.0·m: 17.1.
  const double m = 1e-3;
  for (int z : {12, 14, 16, 17}) {
    GenerationSpec g;
    const GearTeeth t = generate_teeth(Centrode::circle(0.5 * m * z), z, g);
    for (const Space& s : t.spaces) {
      EXPECT_TRUE(s.undercut) << z;
      EXPECT_GT(s.undercut_area, 0.0) << z;
    }
    EXPECT_TRUE(polygon_is_simple(t.outline)) << z;
  }
  for (int z : {18, 20, 30}) {
    GenerationSpec g;
    const GearTeeth t = generate_teeth(Centrode::circle(0.5 * m * z), z, g);
    for (const Space& s : t.spaces) EXPECT_FALSE(s.undercut) << z;
  }
  // A shift moves the limit: x_min = h/m − z sin²α/2 = 0.298 for z = 12: undercut at 0.28, clear at 0.32.
  for (double x : {0.28, 0.32}) {
    GenerationSpec g;
    g.shift = x;
    const GearTeeth t = generate_teeth(Centrode::circle(0.5 * m * 12), 12, g);
    for (const Space& s : t.spaces) {
      if (x < 0.3) {
        EXPECT_TRUE(s.undercut);
      } else {
        EXPECT_EQ(s.undercut_area, 0.0);
      }
    }
  }
}

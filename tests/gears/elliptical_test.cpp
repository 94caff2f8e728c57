// An elliptical pair (Litvin et al. 2009, ch. 3: identical ellipses turning about their foci at
// a = 2·semi-major axis): centrodes, tooth count, identical profiles, mesh over a whole turn; the
// undercut limit on the local radius of curvature; a golden profile.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/paths.hpp"
#include "tdk/gears/generation.hpp"
#include "tdk/gears/mesh.hpp"

using namespace tdk::gears;

namespace {
constexpr double kPi = std::numbers::pi;
const double kAlpha = 20.0 * kPi / 180.0;

PitchPair ellipse_pair(double semi_major, double e, int samples) {
  std::vector<double> ratio(static_cast<std::size_t>(samples));
  for (int j = 0; j < samples; ++j) ratio[static_cast<std::size_t>(j)] = ellipse_ratio(e, 2 * kPi * j / samples);
  return pitch_pair(ratio, 2 * semi_major);
}

double dist_to_polygon(P2 p, const std::vector<P2>& v) {
  double d = 1e300;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const P2 a = v[i], b = v[(i + 1) % v.size()];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double t = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    d = std::min(d, std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy));
  }
  return d;
}
}  // namespace

TEST(EllipticalGears, PairMeshesOverAWholeTurn) {
  // Semi-major axis 30 mm, e = 0.3, module 1.5 mm (the size of a transplanter's stage).
  const double ae = 0.03, e = 0.3, m = 1.5e-3;
  const PitchPair pp = ellipse_pair(ae, e, 1440);
  // Perimeter 4 a E(e) (complete elliptic integral of the second kind): 1e-7 relative (Hermite r(θ)
  // on 1440 nodes with 4th-order slopes, Gauss arc length).
  const double L = 4 * ae * std::comp_ellint_2(e);
  EXPECT_NEAR(Centrode(pp.driver).length(), L, 1e-7 * L);
  PairSpec s;
  s.driver.tooth.module = s.driven.tooth.module = m;
  s.identical = true;
  s.backlash = 0.0;
  const MeshedPair mp = mesh_pair(pp, s);
  // Tooth count: the odd integer nearest L/(π m) = 39.36 → 39 (identical gears phased tooth-to-space).
  EXPECT_EQ(mp.count.teeth, 39);
  EXPECT_EQ(mp.driven_teeth, 39);
  EXPECT_NEAR(mp.count.module, L / (kPi * 39), 1e-7 * m);
  // Identical profiles: the driven outline is the driver's turned by π (r2(θ) = r1(θ + π)); the
  // driven centrode is integrated from the ratio (trapezoid on 1440 steps), so 1 µm.
  double worst = 0.0;
  for (const P2& q : mp.driven.outline) worst = std::max(worst, dist_to_polygon({-q.x, -q.y}, mp.driver.outline));
  EXPECT_LT(worst, 1e-6);
  // Mesh over a whole turn without backlash: penetration below 1 µm at every position (the chords'
  // sagitta and the centrodes' numerical arc lengths); every check passes.
  ASSERT_EQ(mp.penetration.size(), 39u * 8u);
  double pen = 0.0;
  for (double d : mp.penetration) pen = std::max(pen, d);
  EXPECT_LT(pen, 1e-6);
  for (const auto& c : mp.checks.checks) EXPECT_TRUE(c.pass) << c.gear << " " << c.id << " " << c.note;
  // The contact ratio varies along the turn but stays near the circular value of 39 teeth.
  double lo = 1e9, hi = 0;
  for (double c : mp.contact_ratio) lo = std::min(lo, c), hi = std::max(hi, c);
  EXPECT_GT(lo, 1.2);
  EXPECT_GT(hi - lo, 1e-3);
  // A tooth too thick for the mating space (negative backlash) must be seen by the collision test.
  PairSpec tight = s;
  tight.backlash = -0.05e-3;
  const MeshedPair mt = mesh_pair(pp, tight);
  double pt = 0.0;
  for (double d : mt.penetration) pt = std::max(pt, d);
  EXPECT_GT(pt, 5e-6);
  EXPECT_FALSE(mt.checks.checks.back().pass);
}

TEST(EllipticalGears, UndercutFollowsTheLocalRadiusOfCurvature) {
  // The rack limit on a centrode of local radius of curvature ρ: ρ ≥ h/sin²α, h = 1.0·m the depth of
  // the rack's straight flank. An ellipse's smallest ρ is b²/a at the ends of its major axis. With
  // z teeth, m = 4aE(e)/(πz), so q = ρ_min/ρ_lim = (1 − e²) π z sin²α / (4 E(e) h/m) depends on e only.
  const int z = 25;
  auto q_of = [&](double e) {
    return (1 - e * e) * kPi * z * std::sin(kAlpha) * std::sin(kAlpha) / (4 * std::comp_ellint_2(e) * 0.99997);
  };
  auto e_for = [&](double q) {
    double lo = 0.0, hi = 0.9;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (q_of(mid) > q ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  for (double q : {0.92, 1.08}) {
    const double e = e_for(q);
    const double ae = 0.02;
    const PitchPair pp = ellipse_pair(ae, e, 1440);
    const Centrode c(pp.driver);
    GenerationSpec g;
    const GearTeeth t = generate_teeth(c, z, g);
    const double p = c.length() / z;
    int undercut = 0;
    for (const Space& s : t.spaces) {
      if (!s.undercut) continue;
      ++undercut;
      // Only near the ends of the major axis (s = 0 and s = L/2): within two pitches.
      const double d0 = std::min(std::abs(s.s), std::abs(c.length() - s.s));
      const double d1 = std::abs(s.s - 0.5 * c.length());
      EXPECT_LT(std::min(d0, d1), 2.0 * p) << "q = " << q;
    }
    if (q < 1)
      EXPECT_GE(undercut, 2) << "q = " << q;
    else
      EXPECT_EQ(undercut, 0) << "q = " << q;
    // The radius rule of the pitch-curve check says the same.
    const CuttingCheck cc = cutting_check(pp.driver, t.module, kAlpha);
    EXPECT_NEAR(cc.min_convex_radius / (t.module * 0.99997 / std::pow(std::sin(kAlpha), 2)), q, 2e-3);
  }
}

TEST(EllipticalGears, GoldenProfile) {
  // The driver of a small elliptical pair (a = 20 mm, e = 0.25, m = 2 mm, 21 teeth). Regenerate with
  // TDK_UPDATE_GOLDEN=1 after a deliberate change of the generation; 1e-9 mm is rounding.
  const PitchPair pp = ellipse_pair(0.02, 0.25, 720);
  PairSpec s;
  s.driver.tooth.module = s.driven.tooth.module = 2e-3;
  s.identical = true;
  s.backlash = 0.04e-3;
  const MeshedPair mp = mesh_pair(pp, s);
  std::ostringstream now;
  now << "x_mm,y_mm\n";
  for (const P2& q : mp.driver.outline) now << fmt::format("{:.9f},{:.9f}\n", q.x * 1e3, q.y * 1e3);
  const std::filesystem::path golden = std::filesystem::path(TDK_TESTDATA_DIR) / "ellipse_driver_profile.csv";
  const char* upd = std::getenv("TDK_UPDATE_GOLDEN");
  if (upd && std::string(upd) == "1") {
    std::ofstream(golden) << now.str();
    GTEST_SKIP() << "golden file refreshed: " << golden;
  }
  std::ifstream in(golden);
  ASSERT_TRUE(in) << "missing " << golden << " (run with TDK_UPDATE_GOLDEN=1 once)";
  std::string line;
  std::getline(in, line);
  std::size_t k = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(k, mp.driver.outline.size());
    double x, y;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf", &x, &y), 2);
    EXPECT_NEAR(x, mp.driver.outline[k].x * 1e3, 1e-6);
    EXPECT_NEAR(y, mp.driver.outline[k].y * 1e3, 1e-6);
    ++k;
  }
  EXPECT_EQ(k, mp.driver.outline.size());
}

// Normal impacts against closed forms: Hertz contact duration (undamped) and the rebound speed
// against the coefficient of restitution, for a sphere on a wall and two spheres, over a range of
// impact speeds.
#include <gtest/gtest.h>

#include "helpers.hpp"

namespace tdk::dem {
namespace {

struct Impact {
  double duration = 0.0;  // s
  double rebound = 0.0;   // m/s, relative normal speed after the impact
};

// A sphere of radius r at speed v towards the floor (wall) or towards a twin (pair).
Impact run_impact(const test::Scene& sc, double r, double v, bool wall) {
  const Model m = sc.model(wall);
  std::vector<ParticleInit> ps;
  const double gap = 0.2 * r;
  if (wall) {
    ps.push_back({{0, 0, r + gap}, r, 0, {0, 0, -v}, {}});
  } else {
    ps.push_back({{0, 0, r + 0.5 * gap}, r, 0, {0, 0, -0.5 * v}, {}});
    ps.push_back({{0, 0, -r - 0.5 * gap}, r, 0, {0, 0, 0.5 * v}, {}});
  }
  State s = make_state(m, ps);
  Impact out;
  long in_contact = 0;
  bool started = false;
  for (long k = 0; k < 2000000; ++k) {
    advance(m, s, 1);
    const bool touching = wall ? norm2(s.wall_force[0]) > 0 : norm2(s.f[0]) > 0;
    if (touching) {
      started = true;
      ++in_contact;
    } else if (started) {
      break;
    }
  }
  out.duration = static_cast<double>(in_contact) * m.dt;
  // Relative normal speed after separation (particles may have been re-sorted: use ids).
  if (wall)
    out.rebound = s.v[0].z;
  else
    out.rebound = std::fabs(s.v[0].z - s.v[1].z);
  return out;
}

TEST(HertzImpact, ContactDurationMatchesHertzTheoryOnAWallAndBetweenSpheres) {
  test::Scene sc;
  sc.restitution = 1.0;  // undamped: Hertz's closed form applies
  const double r = 1e-3;
  for (bool wall : {true, false}) {
    for (double v : {0.05, 0.3, 1.0, 3.0}) {
      const double m_eff = wall ? sc.mass(r) : 0.5 * sc.mass(r);
      const double r_eff = wall ? r : 0.5 * r;
      const Material mat{"m", sc.density, sc.youngs, sc.poisson};
      const double e_star = wall ? effective_modulus(mat, mat) : effective_modulus(mat, mat);
      const double tc = hertz_contact_time(m_eff, r_eff, e_star, v);
      sc.dt = tc / 2000.0;  // duration resolved to 0.05 %
      const Impact im = run_impact(sc, r, v, wall);
      // 1 %: the target; the integration error at tc/dt = 2000 is far below it.
      EXPECT_NEAR(im.duration / tc, 1.0, 0.01) << (wall ? "wall" : "pair") << " v = " << v;
      // Undamped: the rebound speed equals the impact speed (energy conserved to 0.1 %).
      EXPECT_NEAR(im.rebound / v, 1.0, 1e-3) << (wall ? "wall" : "pair") << " v = " << v;
    }
  }
}

TEST(HertzImpact, ReboundSpeedMatchesRestitutionOverARangeOfSpeeds) {
  test::Scene sc;
  const double r = 1e-3;
  for (double e : {0.3, 0.7}) {
    sc.restitution = e;
    for (bool wall : {true, false}) {
      for (double v : {0.05, 0.5, 3.0}) {
        const double m_eff = wall ? sc.mass(r) : 0.5 * sc.mass(r);
        const Material mat{"m", sc.density, sc.youngs, sc.poisson};
        sc.dt = hertz_contact_time(m_eff, wall ? r : 0.5 * r, effective_modulus(mat, mat), v) / 1000.0;
        const Impact im = run_impact(sc, r, v, wall);
        // Tsuji's damping with EDEM's beta gives e independent of speed; 1 % is the target.
        EXPECT_NEAR(im.rebound / (e * v), 1.0, 0.01) << "e = " << e << (wall ? " wall" : " pair") << " v = " << v;
      }
    }
  }
}

}  // namespace
}  // namespace tdk::dem

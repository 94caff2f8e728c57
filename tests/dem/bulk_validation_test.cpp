// Validation of bulk behaviour against published ranges (issue 6, "a settled bed's solid fraction
// and angle of repose lie in the published ranges for these parameters"):
//   - poured-and-settled beds of monodisperse spheres: random loose packing for frictional spheres,
//     close to random close packing for frictionless ones; the 20,000-sphere peer bed;
//   - heaps from the collapse of a column in a slot: the angle of repose rises with sliding and
//     rolling friction and lies in the published range.
// The runs are reduced to stay fast (a few seconds in Release): few particles of 3 mm diameter.
// Packing and repose angle depend on the material only through dimensionless groups (friction,
// restitution, the stiffness number E/(rho g d)); the full-size cases are example studies whose
// measured results docs/dem-bulk.md lists.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "helpers.hpp"
#include "tdk/dem/bench_case.hpp"
#include "tdk/dem/bulk.hpp"
#include "tdk/dem/insertion.hpp"

namespace tdk::dem {
namespace {

constexpr double kPi = std::numbers::pi;
// Under ASan (TDK_SANITIZED) and in unoptimised Debug builds (about 10x slower) only the frictional
// pour, the peer bed and one heap run; the Release CI runs all of them.
bool reduced() {
#ifndef NDEBUG
  return true;
#else
  return std::getenv("TDK_SANITIZED") != nullptr;
#endif
}

// Steps until the bed is at rest (kinetic + rotational energy below `rest` x N m g d), after at
// least `t_min` s, at most `t_max` s. Returns the simulated time.
double settle(const Model& m, State& s, double t_min, double t_max, double rest) {
  const double mass = s.m[0], d = 2.0 * s.r[0], g = norm(m.gravity);
  const double scale = static_cast<double>(s.size()) * mass * g * d;
  while (static_cast<double>(s.step) * m.dt < t_max) {
    EXPECT_TRUE(advance(m, s, 500));
    const Measures me = measure(m, s);
    if (static_cast<double>(s.step) * m.dt >= t_min && me.kinetic + me.rotational < rest * scale) break;
  }
  return static_cast<double>(s.step) * m.dt;
}

// A box of side `side` with four walls and a floor, particles poured from a random loose fill.
struct Pour {
  double mu = 0.5, mu_r = 0.0;
  int count = 1200;
  double r = 1.5e-3;
  double side = 33e-3;  // 11 d
};

State pour(const Pour& p, Model& m) {
  test::Scene sc;
  sc.density = 1500;
  sc.youngs = 5e6;  // the peer bed's soil: overlaps under 0.3 % of d at the bed's base
  sc.restitution = 0.3;
  sc.friction = p.mu;
  sc.cdt = p.mu_r > 0.0;
  sc.rolling_friction = p.mu_r;
  sc.gravity = {0, 0, -9.81};
  sc.dt = 1e-5;  // 7 % of the Rayleigh time, ~28 steps per collision at 1 m/s (as examples/dem_settle.toml)
  sc.skin = 0.4e-3;
  const double h = p.side;
  sc.lo = {-h / 2, -h / 2, 0};
  sc.hi = {h / 2, h / 2, 3 * h};
  m = sc.model(true);
  m.walls.push_back({"x0", {-h / 2, 0, 0}, {1, 0, 0}, 0, {}});
  m.walls.push_back({"x1", {h / 2, 0, 0}, {-1, 0, 0}, 0, {}});
  m.walls.push_back({"y0", {0, -h / 2, 0}, {0, 1, 0}, 0, {}});
  m.walls.push_back({"y1", {0, h / 2, 0}, {0, -1, 0}, 0, {}});
  // Random sequential fill at 0.25 (the fill jams near 0.38, and earlier in a small walled box), so the bed's
  // structure comes from the pour, not from a lattice.
  FillSpec fs;
  const double vol = p.count * 4.0 / 3.0 * kPi * p.r * p.r * p.r / 0.25;
  fs.region = Region::box({-h / 2, -h / 2, 0}, {h / 2, h / 2, vol / (h * h)});
  fs.sizes = SizeDistribution::constant(p.r);
  fs.count = p.count;
  fs.seed = 42;
  const FillResult fr = random_fill(fs);
  EXPECT_TRUE(fr.reached) << fr.message;
  return make_state(m, fr.particles);
}

// The measuring box: 2 d from the side walls, 2 d above the floor, 2 d below the lowest top.
SolidFraction interior_fraction(const State& s, double side, double& top) {
  const double d = 2.0 * s.r[0];
  top = 0.0;
  std::vector<double> tops;
  for (const auto& x : s.x) tops.push_back(x.z);
  std::sort(tops.begin(), tops.end());
  top = tops[tops.size() * 95 / 100];  // the 95th percentile of centre heights: the surface, less a few proud spheres
  const Vec3 lo{-side / 2 + 2 * d, -side / 2 + 2 * d, 2 * d}, hi{side / 2 - 2 * d, side / 2 - 2 * d, top - 2 * d};
  return solid_fraction(s.x, s.r, lo, hi);
}

TEST(BulkValidation, FrictionalPouredBedIsInTheRandomLoosePackingRange) {
  // mu = 0.5 with CDT rolling friction 0.1 (the peer bed's contact): Silbert 2010 (Soft Matter
  // 6:2918) finds phi from 0.64 (mu = 0) falling to the random loose limit 0.55 (mu -> inf), near
  // 0.58-0.59 at mu = 0.5; Song, Wang & Makse 2008 (Nature 453:629) bound the frictional packings
  // by phi_RLP = 0.536 ... phi_RCP = 0.634; poured frictional spheres give 0.58-0.60 (Scott &
  // Kilgour 1969, J. Phys. D 2:863, "loose random packing" 0.60). Rolling resistance lowers it
  // further. Range asserted: 0.54 <= phi <= 0.60. (Seeds scatter this 1200-sphere bed by about
  // +-0.01; measured 0.571.)
  Pour p;
  p.mu_r = 0.1;
  Model m;
  State s = pour(p, m);
  const double t = settle(m, s, 0.1, 0.6, 1e-4);
  double top = 0;
  const SolidFraction f = interior_fraction(s, p.side, top);
  const Coordination c = coordination(s.x, s.r, {-p.side / 2 + 6e-3, -p.side / 2 + 6e-3, 6e-3},
                                      {p.side / 2 - 6e-3, p.side / 2 - 6e-3, top - 6e-3});
  std::printf(
      "frictional pour: t = %.3f s, top %.1f mm, phi = %.4f (%ld particles in the box), Z = %.2f (%.2f without "
      "rattlers)\n",
      t, top * 1e3, f.fraction, f.particles, c.mean, c.mean_without_rattlers);
  EXPECT_GE(f.fraction, 0.54);
  EXPECT_LE(f.fraction, 0.60);
  // Isostatic frictional packings have Z -> 4 (Silbert 2010; Song et al. 2008 Z = 4 at RLP);
  // gravity-settled beds of mu = 0.5 sit at 4-5. A contact is a strictly positive overlap.
  EXPECT_GT(c.mean_without_rattlers, 3.5);
  EXPECT_LT(c.mean_without_rattlers, 5.5);
}

TEST(BulkValidation, FrictionlessPouredBedIsNearRandomClosePacking) {
  if (reduced()) GTEST_SKIP() << "the frictionless bed settles slowly: optimised builds without ASan only";
  // mu = 0: random close packing 0.64 (Scott & Kilgour 1969: 0.637; Silbert 2010: 0.639 at mu = 0;
  // Song et al. 2008: 0.634). In a box 9 d wide the flat walls layer monodisperse frictionless
  // spheres, and a measuring box 5 d wide sees that order: 0.635 (1.5 d from the walls) to 0.65
  // (2 d) were measured. Range asserted: 0.62 <= phi <= 0.66, i.e. RCP within the layering.
  // Frictionless spheres keep jiggling for long (only normal damping): 0.3 s, then measured.
  Pour p;
  p.mu = 0.0;
  p.count = 700;
  p.side = 27e-3;  // 9 d
  Model m;
  State s = pour(p, m);
  const double t = settle(m, s, 0.12, 0.3, 1e-4);
  double top = 0;
  const SolidFraction f = interior_fraction(s, p.side, top);
  const Coordination c = coordination(s.x, s.r, {-p.side / 2 + 6e-3, -p.side / 2 + 6e-3, 6e-3},
                                      {p.side / 2 - 6e-3, p.side / 2 - 6e-3, top - 6e-3});
  std::printf("frictionless pour: t = %.3f s, top %.1f mm, phi = %.4f, Z = %.2f (%.2f without rattlers)\n", t,
              top * 1e3, f.fraction, c.mean, c.mean_without_rattlers);
  EXPECT_GE(f.fraction, 0.62);
  EXPECT_LE(f.fraction, 0.66);
  // Frictionless jammed packings are isostatic at Z = 6 (Silbert 2010; O'Hern et al. 2003).
  EXPECT_GT(c.mean_without_rattlers, 5.0);
  EXPECT_LT(c.mean_without_rattlers, 6.8);
}

TEST(BulkValidation, PeerBedIsInTheRandomLoosePackingRange) {
  // shared/bench/settled_bed_20k.csv: 20,000 spheres of r = 0.6 mm, mu = 0.5, CDT mu_r = 0.1,
  // settled by LIGGGHTS in a 40 x 40 mm box. Same range as the frictional pour above.
  const std::filesystem::path bed = test::peer_bed();
  if (bed.empty()) GTEST_SKIP() << "shared/bench/settled_bed_20k.csv not found beside the source tree";
  const auto ps = read_particle_csv(bed);
  std::vector<Vec3> x;
  std::vector<double> r;
  for (const auto& p : ps) {
    x.push_back(p.x);
    r.push_back(p.radius);
  }
  // Interior: 5 d from the side walls, 3 d above the floor, 3 d under the surface (z ~ 21 mm).
  const double d = 1.2e-3;
  const SolidFraction f =
      solid_fraction(x, r, {-0.02 + 5 * d, -0.02 + 5 * d, 3 * d}, {0.02 - 5 * d, 0.02 - 5 * d, 0.021 - 3 * d});
  const Coordination c =
      coordination(x, r, {-0.02 + 5 * d, -0.02 + 5 * d, 3 * d}, {0.02 - 5 * d, 0.02 - 5 * d, 0.021 - 3 * d});
  std::printf(
      "peer bed: phi = %.4f (%ld spheres reach the box), Z = %.2f (%.2f without rattlers, %ld rattlers of %ld)\n",
      f.fraction, f.particles, c.mean, c.mean_without_rattlers, c.rattlers, c.particles);
  EXPECT_GT(f.particles, 5000);
  EXPECT_GE(f.fraction, 0.54);
  EXPECT_LE(f.fraction, 0.60);
  // The bench README quotes "about 4.4 particle-particle contacts per particle" for the whole bed;
  // the interior, away from walls and surface, has more.
  EXPECT_GT(c.mean, 4.0);
  EXPECT_LT(c.mean, 5.5);
}

// A column of spheres 16 d wide and about 8 d high between two gates in a slot 3 d thick, settled,
// then released: the gates move apart at 0.5 m/s and the column slumps into a ridge with two
// flanks. A column about as high as it is half-wide fails along a slope near the angle of repose;
// a tall one runs out below it (Lajeunesse et al. 2004, Phys. Fluids 16:2371), which gave 20 deg
// here for a 14 d column 8 d wide.
struct Slump {
  double mu = 0.5, mu_r = 0.1;
  int count = 420;
  double r = 1.5e-3;
};

HeapProfile slump(const Slump& p) {
  const double d = 2 * p.r, half_gate = 8 * d, half_slot = 1.5 * d;
  test::Scene sc;
  sc.density = 1500;
  // Softer than the peer soil (0.5 MPa): the repose angle is insensitive to the modulus (Zhou et
  // al. 2001, PRE 64:021301), and dt grows with 1/sqrt(E). Overlaps stay under 1 % of d.
  sc.youngs = 0.5e6;
  sc.restitution = 0.3;
  sc.friction = p.mu;
  sc.cdt = p.mu_r > 0.0;
  sc.rolling_friction = p.mu_r;
  sc.gravity = {0, 0, -9.81};
  sc.dt = 3e-5;  // 6.7 % of the Rayleigh time (4.5e-4 s)
  sc.skin = 0.5e-3;
  sc.lo = {-40 * d, -half_slot, 0};
  sc.hi = {40 * d, half_slot, 30 * d};
  Model m = sc.model(true);
  constexpr double t_open = 0.1;
  WallMotion left, right;
  left.velocity = {-0.5, 0, 0};
  right.velocity = {0.5, 0, 0};
  left.start_s = right.start_s = t_open;
  left.stop_s = right.stop_s = t_open + 0.2;  // 100 mm out, past the toe; a moving wall forces list rebuilds
  m.walls.push_back({"gate0", {-half_gate, 0, 0}, {1, 0, 0}, 0, left});
  m.walls.push_back({"gate1", {half_gate, 0, 0}, {-1, 0, 0}, 0, right});
  m.walls.push_back({"slot0", {0, -half_slot, 0}, {0, 1, 0}, 0, {}});
  m.walls.push_back({"slot1", {0, half_slot, 0}, {0, -1, 0}, 0, {}});
  FillSpec fs;
  const double vol = p.count * 4.0 / 3.0 * kPi * p.r * p.r * p.r / 0.25;
  fs.region = Region::box({-half_gate, -half_slot, 0}, {half_gate, half_slot, vol / (4 * half_gate * half_slot)});
  fs.sizes = SizeDistribution::constant(p.r);
  fs.count = p.count;
  fs.seed = 7;
  const FillResult fr = random_fill(fs);
  EXPECT_TRUE(fr.reached) << fr.message;
  State s = make_state(m, fr.particles);
  // 0.5 s after the release the heap has stopped; single spheres rolling away on the floor (without
  // rolling friction they never stop) lie beyond the toe and do not count.
  EXPECT_TRUE(advance(m, s, std::lround((t_open + 0.5) / m.dt)));
  const double t = static_cast<double>(s.step) * m.dt;
  HeapSpec hs;
  hs.profile = HeapSpec::Profile::kX;
  hs.bin_width = d;
  const HeapProfile h = fit_heap(s.x, s.r, hs);
  std::printf("slump mu = %.2f, mu_r = %.2f: t = %.3f s, H = %.1f mm, angle %.1f deg (left %.1f, right %.1f)\n", p.mu,
              p.mu_r, t, h.height * 1e3, h.angle * 180 / kPi, h.left.angle * 180 / kPi, h.right.angle * 180 / kPi);
  return h;
}

TEST(BulkValidation, ReposeAngleRisesWithRollingAndSlidingFrictionWithinThePublishedRange) {
  // Zhou et al. 2001 (PRE 64:021301) and Zhou et al. 2002 (Powder Technol. 125:45): the angle of
  // repose of monosized spheres grows with the sliding and the rolling friction; without rolling
  // resistance spheres form low heaps (under ~25 deg), with rolling friction of a few percent of
  // the radius 25-40 deg, as glass beads and gravel do.
  const HeapProfile base = slump({});
  ASSERT_TRUE(std::isfinite(base.angle)) << base.message;
  const double a = base.angle * 180 / kPi;
  EXPECT_GE(a, 25.0);
  EXPECT_LE(a, 40.0);
  if (reduced()) return;  // the comparisons need two more runs
  Slump no_rolling;
  no_rolling.mu_r = 0.0;
  const HeapProfile nr = slump(no_rolling);
  Slump low_sliding;
  low_sliding.mu = 0.2;
  const HeapProfile ls = slump(low_sliding);
  const double a_nr = std::isfinite(nr.angle) ? nr.angle * 180 / kPi : 0.0;  // too flat to fit: 0
  const double a_ls = std::isfinite(ls.angle) ? ls.angle * 180 / kPi : 0.0;
  EXPECT_LE(a_nr, 25.0);
  // 3 deg: well above the fit's scatter (the two flanks of one heap agree to about 2 deg).
  EXPECT_GT(a - a_nr, 3.0);
  EXPECT_GT(a - a_ls, 3.0);
}

}  // namespace
}  // namespace tdk::dem

// Bonded particles stepped by the engine (make_state/advance, not a hand loop): a cantilever against
// beam theory, an axial chain against F L/(E A), breakage at the set tensile and shear strengths,
// determinism at 1 and 2 threads, checkpoint-restart bit-identity, and bad bond input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/paths.hpp"
#include "helpers.hpp"
#include "tdk/core/error.hpp"
#include "tdk/dem/spec.hpp"
#include "tdk/io/atomic_file.hpp"

namespace tdk::dem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 1e-3;        // sphere radius (m)
constexpr double kEb = 5e6;        // bond Young's modulus (Pa)
constexpr double kGb = kEb / 2.6;  // bond shear modulus (Pa)

// One material, no gravity, no walls; the bond material of (0, 0) as given.
Model bonded_model(const BondMaterial& mat, double dt, double local_damping) {
  test::Scene sc;
  sc.dt = dt;
  Model m = sc.model(false);
  set_bond_material(m.bonded, m.materials.size(), 0, 0, mat);
  m.bonded.local_damping = local_damping;
  return m;
}

// A straight chain of n touching spheres along x, bonded in sequence.
std::vector<ParticleInit> chain(int n) {
  std::vector<ParticleInit> ps;
  for (int k = 0; k < n; ++k) ps.push_back({{k * 2 * kR, 0, 0}, kR, 0, {}, {}});
  return ps;
}
std::vector<BondInit> in_sequence(int n) {
  std::vector<BondInit> b;
  for (int k = 1; k < n; ++k) b.push_back({static_cast<std::uint32_t>(k - 1), static_cast<std::uint32_t>(k)});
  return b;
}
Vec3 position_of(const State& s, std::uint32_t id) {
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.id[k] == id) return s.x[k];
  return {};
}

// Steps to settle the cantilever (the first bending mode, 26 ms, is 5200 steps of 5e-6 s).
constexpr long kSettle = 40000;

TEST(BondedEngine, CantileverDeflectsAsBeamTheoryPredicts) {
  // 11 spheres, 10 bonds, sphere 0 clamped (held), a small load P in -z on the last sphere, local
  // damping 0.7 to settle to the static shape.
  const int nb = 10;
  const double ell = 2 * kR, length = nb * ell;
  const BondMaterial mat{.radius_multiplier = 1.0, .youngs_modulus = kEb, .shear_modulus = kGb};
  Model m = bonded_model(mat, 5e-6, 0.7);
  const double i_sec = kPi * std::pow(kR, 4) / 4.0, a_sec = kPi * kR * kR, ei = kEb * i_sec;
  const double p_tip = 3.0 * ei * 1e-3 * length / std::pow(length, 3);  // tip deflection 1e-3 L: linear regime
  m.bonded.holds.push_back({"clamp", 0, {0, 0, 0}, {}});
  m.bonded.loads.push_back({static_cast<std::uint32_t>(nb), {0, 0, -p_tip}});
  State s = make_state(m, chain(nb + 1), 1, in_sequence(nb + 1));
  ASSERT_TRUE(advance(m, s, kSettle));
  const double w_tip = -position_of(s, nb).z;

  // The discrete chain exactly (as in bonds_test.cpp): bond k carries the moment P l (N - k + 1/2)
  // at its midpoint, so the slope jumps by that over Kb = Eb I / l; each shear spring adds P / Ks.
  double phi_prev = 0.0, w_discrete = 0.0;
  for (int k = 1; k <= nb; ++k) {
    const double phi = phi_prev + p_tip * ell * (nb - k + 0.5) / (ei / ell);
    w_discrete += 0.5 * ell * (phi + phi_prev) + p_tip / (kGb * a_sec / ell);
    phi_prev = phi;
  }
  // Settled to 1e-4 of the static answer; geometric non-linearity ~ (w/L)^2 = 1e-6.
  EXPECT_NEAR(w_tip / w_discrete, 1.0, 1e-4);
  // Euler–Bernoulli P L^3 / (3 E I): the chain differs by its shear springs (3 E I / (G A L^2) =
  // 0.49 %) and the trapezoidal slope integration (1 / (4 N^2) = 0.25 %), both closed forms.
  const double w_eb = p_tip * std::pow(length, 3) / (3.0 * ei), w_shear = p_tip * length / (kGb * a_sec);
  EXPECT_NEAR(w_tip / (w_eb * (1.0 - 1.0 / (4.0 * nb * nb)) + w_shear), 1.0, 1e-4);
  EXPECT_NEAR(w_tip / w_eb, 1.0, w_shear / w_eb + 1.0 / (4.0 * nb * nb) + 1e-4);
  // The clamp carries the tip load: the force on the held sphere balances P.
  EXPECT_NEAR(held_forces(m, s)[0].z / p_tip, -1.0, 1e-4);
}

TEST(BondedEngine, AxialChainStretchesAsFLOverEA) {
  // 6 spheres, 5 bonds of length l, sphere 0 clamped, F along +x on the last: dL = 5 F l / (E A).
  const int n = 6;
  const BondMaterial mat{.youngs_modulus = kEb, .shear_modulus = kGb};
  Model m = bonded_model(mat, 5e-6, 0.7);
  const double a_sec = kPi * kR * kR, f = 1e-3 * kEb * a_sec;  // strain 1e-3
  m.bonded.holds.push_back({"clamp", 0, {0, 0, 0}, {}});
  m.bonded.loads.push_back({static_cast<std::uint32_t>(n - 1), {f, 0, 0}});
  State s = make_state(m, chain(n), 1, in_sequence(n));
  ASSERT_TRUE(advance(m, s, 5000));
  const double stretch = position_of(s, n - 1).x - (n - 1) * 2 * kR;
  const double expected = (n - 1) * f * (2 * kR) / (kEb * a_sec);
  // The normal force is taken from the current length, so the static answer is exact; 1e-6 is the
  // settling left after 5000 steps (the axial modes relax within a few hundred).
  EXPECT_NEAR(stretch / expected, 1.0, 1e-6);
  EXPECT_NEAR(held_forces(m, s)[0].x / f, 1.0, 1e-6);  // the bond pulls the clamp towards +x
  EXPECT_EQ(s.bonds.broken, 0);
}

// Two spheres, the first clamped, the second driven at `v`; returns (displacement at break, mode).
std::pair<double, int> drive_to_break(const BondMaterial& mat, const Vec3& v, double dt) {
  Model m = bonded_model(mat, dt, 0.0);
  m.bonded.holds.push_back({"clamp", 0, {0, 0, 0}, {}});
  m.bonded.holds.push_back({"driver", 1, {2 * kR, 0, 0}, v});
  State s = make_state(m, chain(2), 1, in_sequence(2));
  for (long k = 0; k < 1000000; ++k) {
    advance(m, s, 1);
    if (s.bonds.broken == 1) {
      EXPECT_EQ(norm(held_forces(m, s)[0]), 0.0);  // a broken bond, spheres apart: no force left
      return {norm(position_of(s, 1) - Vec3{2 * kR, 0, 0}), s.bonds.list[0].broke_by};
    }
  }
  return {0.0, 0};
}

TEST(BondedEngine, BondsBreakAtTheSetTensileAndShearStrength) {
  const double ell = 2 * kR, dt = 1e-6, v = 1e-2;  // 1e-8 m per step
  // Tension: sigma = Eb (d - L) / L reaches sigma_c at an elongation sigma_c L / Eb (4e-5 m here);
  // the driven sphere moves 1e-8 m a step, so the break comes within one step of it.
  const BondMaterial tens{.youngs_modulus = kEb, .shear_modulus = kGb, .tensile_strength = 1e5};
  auto [u_t, mode_t] = drive_to_break(tens, {v, 0, 0}, dt);
  EXPECT_EQ(mode_t, 1);
  EXPECT_NEAR(u_t, tens.tensile_strength * ell / kEb, 1.001 * v * dt);
  // Shear: tau = Gb u / L reaches tau_c at u = tau_c L / Gb. The chord turns by u/L (5 %), which
  // changes the section plane by a second-order amount, (u/L)^2 / 2 ~ 1.3e-3 relative: 2e-3.
  const BondMaterial shear{.youngs_modulus = kEb, .shear_modulus = kGb, .shear_strength = 5e4};
  auto [u_s, mode_s] = drive_to_break(shear, {0, v, 0}, dt);
  EXPECT_EQ(mode_s, 2);
  EXPECT_NEAR(u_s / (shear.shear_strength * ell / kGb), 1.0, 2e-3);
}

// A 4 x 4 x 4 cube of touching spheres, bonded to its neighbours (144 bonds), spinning, above a
// floor under gravity, its top layer flung upwards at 2 m/s: the vertical bonds under the top layer
// break in the first steps, the others hold; the list is rebuilt and re-sorted.
struct Cube {
  Model m;
  std::vector<ParticleInit> ps;
  std::vector<BondInit> bonds;
};
Cube cube() {
  test::Scene sc;
  sc.dt = 2e-6;
  sc.gravity = {0, 0, -9.81};
  Cube c;
  c.m = sc.model(true);
  set_bond_material(c.m.bonded, 1, 0, 0,
                    BondMaterial{.youngs_modulus = kEb,
                                 .shear_modulus = kGb,
                                 .tensile_strength = 4e4,
                                 .shear_strength = 4e4,
                                 .damping_ratio = 0.05});
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x)
        c.ps.push_back(
            {{x * 2 * kR, y * 2 * kR, 1.05 * kR + z * 2 * kR}, kR, 0, {0.1, 0, z == 3 ? 2.0 : -0.5}, {0, 0, 20.0}});
  std::vector<Vec3> x;
  std::vector<double> r;
  for (const auto& p : c.ps) {
    x.push_back(p.x);
    r.push_back(p.radius);
  }
  for (auto [i, j] : touching_pairs(x, r, 0.01)) c.bonds.push_back({i, j});
  return c;
}

bool same_bonds(const State& a, const State& b) {
  if (a.bonds.list.size() != b.bonds.list.size()) return false;
  for (std::size_t k = 0; k < a.bonds.list.size(); ++k) {
    const Bond &p = a.bonds.list[k], &q = b.bonds.list[k];
    if (!(p.fs == q.fs && p.mt == q.mt && p.mb == q.mb && p.broken == q.broken && p.i == q.i && p.j == q.j))
      return false;
  }
  return a.bonds.broken == b.bonds.broken;
}

TEST(BondedEngine, GivesBitIdenticalResultsAtOneAndTwoThreads) {
  const Cube c = cube();
  ASSERT_EQ(c.bonds.size(), 144u);
  State s1 = make_state(c.m, c.ps, 1, c.bonds), s2 = make_state(c.m, c.ps, 2, c.bonds);
  // Few steps (the bonds under the top layer break within 5, the list is rebuilt every ~25): two
  // threads on a loaded 2-core machine pay several barriers per step.
  ASSERT_TRUE(advance(c.m, s1, 60, 1));
  ASSERT_TRUE(advance(c.m, s2, 60, 2));
  EXPECT_GT(s1.bonds.broken, 0);    // the impact broke bonds ...
  EXPECT_LT(s1.bonds.broken, 144);  // ... not all of them
  EXPECT_GT(s1.nl.builds, 1);       // particles were re-sorted while bonded
  EXPECT_EQ(state_hash(s1), state_hash(s2));
  EXPECT_TRUE(same_bonds(s1, s2));
}

TEST(BondedEngine, ContinuesBitIdenticallyFromACheckpoint) {
  const Cube c = cube();
  State s = make_state(c.m, c.ps, 1, c.bonds);
  ASSERT_TRUE(advance(c.m, s, 200));
  const auto file = std::filesystem::temp_directory_path() / "tdk_dem_bonded_ckpt_test.bin";
  save_checkpoint(file, s, 7);
  ASSERT_TRUE(advance(c.m, s, 400));
  State r = load_checkpoint(file, 7, c.m);
  ASSERT_TRUE(advance(c.m, r, 400));
  EXPECT_GT(s.bonds.broken, 0);
  EXPECT_EQ(state_hash(r), state_hash(s));
  EXPECT_TRUE(same_bonds(r, s));
  std::filesystem::remove(file);
}

// ---- Bad input, through the study parser ----

const std::string kRootStudy = R"(
[dem]
time_step_s = 1e-6
duration_s = 0.001
record_interval_s = 0.0005
skin_mm = 0.2
gravity_m_per_s2 = [0, 0, 0]
domain_min_mm = [-5, -5, -5]
domain_max_mm = [25, 5, 5]

[[dem.material]]
name = "root"
density_kg_per_m3 = 1000
youngs_modulus_MPa = 4.6
poisson_ratio = 0.3

[[dem.pair]]
materials = ["root", "root"]
restitution = 0.3

[[dem.bond_pair]]
materials = ["root", "root"]
youngs_modulus_MPa = 4.6
tensile_strength_MPa = 0.5

[[dem.chain]]
name = "root"
material = "root"
points_mm = [0, 0, 0, 10, 0, 0, 10, 0, 4]
radius_mm = 0.5
clamp_first = true
last_velocity_mm_per_s = [0, 0, 10]
)";

std::vector<Problem> problems_of(const std::string& text, const std::filesystem::path& base = ".") {
  io::Study st = io::Study::parse(text, "t.toml");
  DemSpec d = parse_dem_spec(st.root(), base, 1);
  validate_dem_spec(d, st.root());
  try {
    st.finish();
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}
bool mentions(const std::vector<Problem>& ps, const std::string& key_part, const std::string& text) {
  for (const auto& p : ps)
    if (p.key.find(key_part) != std::string::npos && p.message.find(text) != std::string::npos) return true;
  return false;
}

TEST(BondedSpec, BuildsAPolylineChainWithHeldEnds) {
  io::Study st = io::Study::parse(kRootStudy, "t.toml");
  DemSpec d = parse_dem_spec(st.root(), ".", 1);
  EXPECT_TRUE(validate_dem_spec(d, st.root()).empty());
  EXPECT_NO_THROW(st.finish());
  // 14 mm of polyline at 1 mm spacing: 15 spheres, 14 bonds; the corner sphere sits at (10, 0, 0).
  ASSERT_EQ(d.particles.size(), 15u);
  EXPECT_EQ(d.bonds.size(), 14u);
  EXPECT_NEAR(norm(d.particles[10].x - Vec3{10e-3, 0, 0}), 0.0, 1e-15);
  EXPECT_NEAR(norm(d.particles[14].x - Vec3{10e-3, 0, 4e-3}), 0.0, 1e-15);
  ASSERT_EQ(d.model.bonded.holds.size(), 2u);
  EXPECT_EQ(d.model.bonded.holds[1].name, "root_last");
  EXPECT_DOUBLE_EQ(d.model.bonded.holds[1].velocity.z, 0.01);
  const BondMaterial* bm = d.model.bonded.material(0, 0);
  ASSERT_NE(bm, nullptr);
  EXPECT_DOUBLE_EQ(bm->tensile_strength, 0.5e6);
  EXPECT_DOUBLE_EQ(bm->shear_modulus, 4.6e6 / 2.6);
  EXPECT_TRUE(std::isinf(bm->shear_strength));
}

TEST(BondedSpec, BondsTouchingParticlesInsideARegion) {
  // A 3 x 3 lattice of touching root spheres (centres 1 mm apart, in the plane z = 0) beside the
  // chain; bonds only where both centres have x <= 2 mm: 2 columns of 3, so 3 + 2 * 2 = 7 bonds.
  const std::string text = kRootStudy + R"(
[[dem.particles]]
kind = "lattice"
material = "root"
min_mm = [0, 2, -0.5]
max_mm = [3, 5, 0.5]
radius_mm = 0.5
spacing_mm = 1.0

[[dem.bonds]]
kind = "touching"
materials = ["root", "root"]
max_mm = [2, 10, 10]
min_mm = [-10, 1, -10]
)";
  io::Study st = io::Study::parse(text, "t.toml");
  DemSpec d = parse_dem_spec(st.root(), ".", 1);
  validate_dem_spec(d, st.root());
  EXPECT_NO_THROW(st.finish());
  ASSERT_EQ(d.particles.size(), 9u + 15u);  // the lattice first, then the chain
  ASSERT_EQ(d.bonds.size(), 14u + 7u);
  for (std::size_t k = 14; k < d.bonds.size(); ++k) {
    const auto& a = d.particles[d.bonds[k].i].x;
    const auto& b = d.particles[d.bonds[k].j].x;
    EXPECT_LE(std::max(a.x, b.x), 2e-3);
    EXPECT_NEAR(norm(a - b), 1e-3, 1e-12);
  }
}

TEST(BondedSpec, RefusesABondToAMissingParticle) {
  const auto dir = std::filesystem::temp_directory_path() / "tdk_dem_bond_csv";
  std::filesystem::create_directories(dir);
  const auto csv = dir / "bonds.csv";
  {
    std::FILE* f = std::fopen(csv.c_str(), "w");
    std::fputs("i,j\n0,2\n3,15\n", f);
    std::fclose(f);
  }
  const auto ps = problems_of(kRootStudy + "\n[[dem.bonds]]\nkind = \"csv\"\nfile = \"bonds.csv\"\n", dir);
  EXPECT_TRUE(mentions(ps, "file", "line 3: particle 15 does not exist (the study has 15 particles"));
  std::filesystem::remove_all(dir);
}

TEST(BondedSpec, RefusesANegativeModulus) {
  std::string text = kRootStudy;
  text.replace(text.find("youngs_modulus_MPa = 4.6\ntensile"), 24, "youngs_modulus_MPa = -4.6");
  EXPECT_TRUE(mentions(problems_of(text), "youngs_modulus_MPa", "> 0"));
}

TEST(BondedSpec, RefusesAnUnknownBondMaterialPair) {
  // No bond material for the chain's material.
  std::string no_pair = kRootStudy;
  no_pair.erase(no_pair.find("[[dem.bond_pair]]"), no_pair.find("[[dem.chain]]") - no_pair.find("[[dem.bond_pair]]"));
  EXPECT_TRUE(mentions(problems_of(no_pair), "material", "no bond material for 'root' and 'root'"));
  // A bond material naming a material that does not exist.
  std::string unknown = kRootStudy;
  unknown.replace(unknown.find("materials = [\"root\", \"root\"]\nyoungs"), 28, "materials = [\"root\", \"rock\"]");
  EXPECT_TRUE(mentions(problems_of(unknown), "materials", "unknown material 'rock'"));
}

TEST(BondedSpec, RefusesATimeStepTheBondsCannotFollow) {
  // sqrt(m*/Kn) = 8.5e-6 s for these 0.5 mm root spheres.
  std::string text = kRootStudy;
  text.replace(text.find("time_step_s = 1e-6"), 18, "time_step_s = 9e-6");
  EXPECT_TRUE(mentions(problems_of(text), "time_step_s", "bond oscillation time"));
}

TEST(BondedCli, RootPullExampleBreaksAtTheTensileStrength) {
  // examples/dem_root_pull.toml: a 20-sphere root (r = 0.5 mm) anchored and pulled at 100 mm/s,
  // sigma_c = 0.5 MPa: the pull force peaks at sigma_c A = 0.3927 N, when a bond breaks in tension.
  const auto example = std::filesystem::path(TDK_TESTDATA_DIR) / ".." / ".." / ".." / "examples" / "dem_root_pull.toml";
  const auto dir = std::filesystem::temp_directory_path() / "tdk_dem_root_pull";
  std::filesystem::remove_all(dir);
  const auto run = tdk::test::run_tdk({"dem", "run", example.string(), "-q", "--json", "-o", (dir / "out").string()});
  ASSERT_EQ(run.rc, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["bonds"], 19);
  EXPECT_GE(j["broken_bonds"].get<long>(), 1);
  EXPECT_EQ(j["broken_by_tension"], j["broken_bonds"]);
  ASSERT_EQ(j["held"].size(), 2u);
  const double peak = j["held"][1]["peak_force_N"].get<double>(), sigma_a = 0.5e6 * kPi * 0.25e-6;
  // Recorded every 200 steps while the force rises by sigma_c A per 20700 steps (1 %), plus the
  // bonds' dashpots and the stress waves of the pull: 3 %.
  EXPECT_NEAR(peak / sigma_a, 1.0, 0.03);
  for (const char* f : {"bonds.pvd", "bonds_000000.vtp", "bonds_000005.vtp", "held.svg", "bonds.svg", "timeseries.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  EXPECT_NE(io::read_file(dir / "out" / "timeseries.csv").find("broken_bonds,root_first_fx_N"), std::string::npos);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(dir.string() + ".json");
}

TEST(BondedEngine, TheStateHashCoversTheBonds) {
  // Two states with the same particles but one bond's stored moment changed, or one bond broken,
  // hash differently; an identical copy hashes the same.
  const Cube c = cube();
  State a = make_state(c.m, c.ps, 1, c.bonds);
  ASSERT_TRUE(advance(c.m, a, 20));
  State b = a, d = a;
  EXPECT_EQ(state_hash(b), state_hash(a));
  ASSERT_FALSE(b.bonds.list.empty());
  b.bonds.list[3].mb.x += 1e-12;
  EXPECT_NE(state_hash(b), state_hash(a));
  d.bonds.list[5].broken = !d.bonds.list[5].broken;
  EXPECT_NE(state_hash(d), state_hash(a));
}

}  // namespace
}  // namespace tdk::dem

// Golden files per contact model: the forces, torques and updated history of a fixed sequence of
// pair states (particle-particle and particle-wall, loading and unloading, turning and sliding),
// through the engine's per-contact dispatch (contact_models.hpp), against
// testdata/golden/<model>.txt to 1e-12. A change to any law that moves a number fails here; the
// files are refreshed only on purpose: TDK_UPDATE_GOLDEN=1 build/ci/tests/tdk_dem_tests
// --gtest_filter='ContactGolden*' rewrites them (then review the diff).
// Also pinned: the final-state hash of a small study (Box2D's EXPECTED_HASH), which catches a change
// that alters every thread count alike.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common/paths.hpp"
#include "helpers.hpp"
#include "tdk/dem/bench_case.hpp"
#include "tdk/dem/contact_models.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/model.hpp"
#include "tdk/io/atomic_file.hpp"

namespace tdk::dem {
namespace {

struct GoldenCase {
  const char* name;
  PairParams p;
};

// One pair of a soil-like material (E = 5 MPa, nu = 0.3) with each law.
PairParams base(NormalModel n, RollingModel r) {
  const Material mat{"soil", 1500.0, 5e6, 0.3};
  PairParams p;
  p.normal = n;
  p.rolling = r;
  p.restitution = 0.4;
  p.friction = 0.5;
  p.rolling_friction = r == RollingModel::kNone ? 0.0 : 0.1;
  p.e_star = effective_modulus(mat, mat);
  p.g_star = effective_shear_modulus(mat, mat);
  return p;
}

std::vector<GoldenCase> cases() {
  std::vector<GoldenCase> c;
  c.push_back({"hertz", base(NormalModel::kHertz, RollingModel::kNone)});
  c.push_back({"hertz_cdt", base(NormalModel::kHertz, RollingModel::kCdt)});
  PairParams epsd = base(NormalModel::kHertz, RollingModel::kEpsd);
  epsd.epsd = {0.1, 0.3, 0.0};
  c.push_back({"hertz_epsd", epsd});
  PairParams hl = base(NormalModel::kHertz, RollingModel::kNone);
  hl.damping = DampingModel::kLinear;
  c.push_back({"hertz_linear_damping", hl});
  PairParams lin = base(NormalModel::kLinear, RollingModel::kNone);
  lin.linear.kn = 2e3;
  lin.linear.kt = 2.0 / 7.0 * 2e3;
  c.push_back({"linear", lin});
  PairParams jkr = base(NormalModel::kJkr, RollingModel::kNone);
  jkr.jkr.work_of_adhesion = 0.05;
  jkr.jkr.r_eff = 1e-3;
  c.push_back({"jkr", jkr});
  PairParams eepa = base(NormalModel::kEepa, RollingModel::kNone);
  eepa.eepa.plasticity_ratio = 0.5;
  eepa.eepa.surface_energy = 0.5;
  eepa.eepa.f0 = -1e-5;
  c.push_back({"eepa", eepa});
  PairParams eepa1 = base(NormalModel::kEepa, RollingModel::kNone);
  eepa1.eepa.n = 1.0;
  eepa1.eepa.plasticity_ratio = 0.3;
  c.push_back({"eepa_linear", eepa1});
  for (auto& g : c) finalize_pair(g.p);
  return c;
}

// The sequence: 14 steps of a contact between spheres of 1 and 0.8 mm (then of the 1 mm sphere and a
// wall, r_j = 0): the overlap rises to 2 % of R* and falls back to a small gap; the normal turns, the
// bodies slide and spin. History (shear, aux) carries over from step to step, as in the engine.
std::string run_case(const PairParams& p) {
  std::string out;
  const double dt = 2e-6;
  for (int wall = 0; wall < 2; ++wall) {
    Vec3 shear{};
    ContactAux aux{};
    const double ri = 1e-3, rj = wall ? 0.0 : 0.8e-3;
    const double r_eff = wall ? ri : ri * rj / (ri + rj);
    const double mi = 6.3e-6, mj = 3.2e-6;
    const double m_eff = wall ? mi : mi * mj / (mi + mj);
    for (int k = 0; k < 14; ++k) {
      const double ph = 3.14159265358979 * k / 12.0;
      const double delta = r_eff * (0.02 * std::sin(ph) - 0.001);
      const double th = 0.05 * k;
      const Vec3 n{std::sin(th) * 0.1, std::sin(th), std::cos(th)};
      const Vec3 nu = (1.0 / norm(n)) * n;
      const ContactIn c{nu,
                        delta,
                        ri,
                        rj,
                        r_eff,
                        m_eff,
                        Vec3{0.05 - 0.01 * k, 0.02, -0.1 * std::cos(ph)},
                        Vec3{10.0, -5.0 + k, 2.0},
                        wall ? Vec3{} : Vec3{-3.0, 1.0, 0.5 * k}};
      const bool touch = models_touching(p, delta, r_eff, aux.v);
      ContactOut o{};
      if (touch) {
        o = models_contact(p, c, dt, shear, aux.v);
      } else {
        shear = Vec3{};
        aux = ContactAux{};
      }
      out += fmt::format("{} {}", wall, k);
      for (const Vec3& v : {o.f, o.t_i, o.t_j, shear}) out += fmt::format(" {:.17g} {:.17g} {:.17g}", v.x, v.y, v.z);
      for (double a : aux.v) out += fmt::format(" {:.17g}", a);
      out += fmt::format(" {:.17g}\n", touch ? models_energy(p, delta, r_eff, aux.v) : 0.0);
    }
  }
  return out;
}

std::vector<std::vector<double>> numbers(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> r;
    double v = 0;
    while (ls >> v) r.push_back(v);
    rows.push_back(r);
  }
  return rows;
}

TEST(ContactGolden, EveryModelGivesItsGoldenForcesAndTorques) {
  const std::filesystem::path dir = std::filesystem::path(TDK_TESTDATA_DIR) / "golden";
  const bool update = std::getenv("TDK_UPDATE_GOLDEN") != nullptr;
  for (const auto& g : cases()) {
    const std::string got = run_case(g.p);
    const std::filesystem::path file = dir / (std::string(g.name) + ".txt");
    if (update) {
      io::write_file_atomic(file, got);
      continue;
    }
    ASSERT_TRUE(std::filesystem::exists(file)) << file << " missing: run with TDK_UPDATE_GOLDEN=1 once";
    const auto want = numbers(io::read_file(file)), have = numbers(got);
    ASSERT_EQ(want.size(), have.size()) << g.name;
    bool touched = false;
    for (std::size_t r = 0; r < want.size(); ++r) {
      ASSERT_EQ(want[r].size(), have[r].size()) << g.name << " row " << r;
      // Relative to the largest magnitude of the row's quantity group (force, torques, history):
      // 1e-12 leaves room for a last-bit difference of libm between machines, nothing more.
      double scale = 0.0;
      for (std::size_t c = 2; c < want[r].size(); ++c) scale = std::max(scale, std::abs(want[r][c]));
      for (std::size_t c = 2; c < want[r].size(); ++c) {
        const double group = std::max({std::abs(want[r][c]), 1e-3 * scale});
        EXPECT_NEAR(have[r][c], want[r][c], 1e-12 * group) << g.name << " row " << r << " column " << c;
      }
      touched = touched || want[r][2] != 0.0;
    }
    EXPECT_TRUE(touched) << g.name << ": the sequence never touches";
  }
}

TEST(ContactGolden, TheTableListsEveryLawUnderItsKeyword) {
  EXPECT_EQ(normal_keywords(), (std::vector<std::string>{"hertz", "linear", "jkr", "eepa"}));
  EXPECT_EQ(rolling_keywords(), (std::vector<std::string>{"none", "cdt", "epsd"}));
  EXPECT_EQ(damping_keywords(), (std::vector<std::string>{"hertz-mindlin", "linear"}));
  EXPECT_EQ(law_of<NormalModel>(normal_keywords(), "jkr"), NormalModel::kJkr);
  EXPECT_FALSE(law_of<NormalModel>(normal_keywords(), "hooke").has_value());
  // Defaults of the damping role: Hertz-Mindlin for Hertz, JKR and EEPA (n = 3/2), linear for the
  // linear laws.
  for (const auto& g : cases()) {
    const bool linear = g.p.normal == NormalModel::kLinear || (g.p.normal == NormalModel::kEepa && g.p.eepa.n == 1.0) ||
                        std::string(g.name) == "hertz_linear_damping";
    EXPECT_EQ(g.p.damping, linear ? DampingModel::kLinear : DampingModel::kHertzMindlin) << g.name;
  }
}

// The peer bed (20,000 settled spheres, Hertz-Mindlin + CDT, six walls) after 20 steps: its final-state
// hash pinned, so a change that alters the result at every thread count alike fails here (the thread
// tests compare 1 against 2 threads only). Refresh it only for a change meant to move the numbers.
constexpr std::uint64_t kPeerBedHash20 = 0x76bcdd3ce7b644b3;

TEST(PinnedHash, PeerBedAfterTwentyStepsAtOneAndTwoThreads) {
  // The peer bed's study with tdk's own conventions (examples/dem_peer_bed.toml selects the peer's).
  BenchCase c = load_bench_case(TDK_SOURCE_DIR + "/examples/dem_peer_bed.toml");
  for (PairParams& p : c.model.pairs) p.conventions = Conventions::kTdk;
  finalize_model(c.model);
  for (int threads : {1, 2}) {
    State s = make_state(c.model, c.particles, threads);
    ASSERT_TRUE(advance(c.model, s, 20, threads));
    EXPECT_EQ(fmt::format("{:016x}", state_hash(s)), fmt::format("{:016x}", kPeerBedHash20)) << threads << " threads";
  }
}

}  // namespace
}  // namespace tdk::dem

// Study-file keys of the dem-models laws, mesh walls and random insertion: parsed into SI, run for
// a few steps, and bad values named by key.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/dem_study.hpp"
#include "tdk/core/error.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/spec.hpp"
#include "tdk/dem/stl.hpp"
#include "tdk/io/atomic_file.hpp"

namespace tdk::dem {
namespace {

std::string study(const std::string& plate_file) {
  return tdk::test::dem_header(
             {.soil_pair_keys = "normal = \"eepa\"\nplasticity_ratio = 0.4\nsurface_energy_J_per_m2 = "
                                "0.1\nconstant_pull_off_force_N = -1e-6\nrolling = \"epsd\"\nrolling_friction = 0.1\n",
              .steel_pair_keys = "normal = \"jkr\"\nwork_of_adhesion_J_per_m2 = 0.02\n"}) +
         R"([[dem.particles]]
kind = "random"
material = "soil"
region = "cylinder"
base_mm = [0, 0, 0.5]
cylinder_radius_mm = 6
height_mm = 10
size_distribution = "uniform"
radius_min_mm = 0.5
radius_max_mm = 0.7
count = 120

[[dem.mesh]]
name = "plate"
file = ")" +
         plate_file + R"("
material = "steel"
velocity_mm_per_s = [0, 0, 5]
)";
}

std::filesystem::path write_plate() {
  TriangleMesh m;
  m.vertices = {{-8, -8, 0}, {8, -8, 0}, {8, 8, 0}, {-8, 8, 0}};  // mm
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const auto f = std::filesystem::temp_directory_path() / "tdk_models_spec_plate.stl";
  write_stl(f, m, /*ascii=*/true);
  return f;
}

TEST(DemModelsSpec, ModelsMeshAndRandomFillParseAndRun) {
  const auto plate = write_plate();
  io::Study st = io::Study::parse(study(plate.string()), "t.toml");
  DemSpec d = parse_dem_spec(st.root(), ".", 7);
  ASSERT_NO_THROW(st.finish());
  const PairParams& ss = d.model.pair(0, 0);
  EXPECT_EQ(ss.normal, NormalModel::kEepa);
  EXPECT_EQ(ss.rolling, RollingModel::kEpsd);
  EXPECT_DOUBLE_EQ(ss.eepa.plasticity_ratio, 0.4);
  EXPECT_DOUBLE_EQ(ss.epsd.mu_r, 0.1);
  const PairParams& sw = d.model.pair(0, 1);
  EXPECT_EQ(sw.normal, NormalModel::kJkr);
  EXPECT_NEAR(sw.jkr.r_eff, 0.7e-3, 1e-4);  // the largest radius drawn, in [0.5, 0.7] mm
  EXPECT_GT(d.model.max_gap, 0.0);
  ASSERT_EQ(d.model.meshes.size(), 1u);
  EXPECT_NEAR(d.model.meshes[0].geometry->hi.x(), 8e-3, 1e-15);  // STL in mm
  ASSERT_EQ(d.particles.size(), 120u);
  // The plate rises at 5 mm/s into the bed resting above it: after 1 ms it pushes up (force on the
  // plate downward) and the run stays finite.
  State s = make_state(d.model, d.particles);
  for (auto& v : s.v) v = Vec3{};
  ASSERT_TRUE(advance(d.model, s, 200));
  EXPECT_EQ(s.mesh_walls.force.size(), 1u);
  std::filesystem::remove(plate);
}

TEST(DemModelsSpec, BadModelKeysAreNamed) {
  const auto plate = write_plate();
  std::string text = study(plate.string());
  auto problems = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    io::Study st = io::Study::parse(t, "t.toml");
    parse_dem_spec(st.root(), ".", 1);
    try {
      st.finish();
    } catch (const InputError& e) {
      return e.problems();
    }
    return std::vector<Problem>{};
  };
  auto has = [](const std::vector<Problem>& ps, const std::string& key) {
    for (const auto& p : ps)
      if (p.key.find(key) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has(problems("plasticity_ratio = 0.4", "plasticity_ratio = 1.5"), "plasticity_ratio"));
  EXPECT_TRUE(has(problems("radius_max_mm = 0.7", "radius_max_mm = 0.1"), "size_distribution"));
  EXPECT_TRUE(has(problems("work_of_adhesion_J_per_m2 = 0.02", "surface_energy_J_per_m2 = 0.02"), "surface_energy"));
  EXPECT_TRUE(has(problems("tdk_models_spec_plate.stl", "tdk_models_spec_nothere.stl"), "file"));
  std::filesystem::remove(plate);
}

}  // namespace
}  // namespace tdk::dem

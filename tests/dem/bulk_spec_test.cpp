// [dem.measure]: keys parse, bad input names the key, and `tdk dem run` writes the measures: a
// simple cubic lattice at rest has the closed-form solid fraction (4/3) pi r^3 / a^3 in any box of
// whole lattice cells, and coordination 0 (the spheres do not touch).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/dem_study.hpp"
#include "tdk/core/error.hpp"
#include "tdk/dem/bulk_spec.hpp"
#include "tdk/io/atomic_file.hpp"

namespace tdk::dem {
namespace {

std::vector<Problem> problems_of(const std::string& text) {
  io::Study st = io::Study::parse(text, "t.toml");
  parse_bulk_measures(st.root());
  try {
    st.finish();
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

bool mentions(const std::vector<Problem>& ps, const std::string& key, const std::string& text) {
  for (const auto& p : ps)
    if (p.key == key && p.message.find(text) != std::string::npos) return true;
  return false;
}

TEST(BulkMeasureSpec, ReadsRegionAndHeapKeysInSi) {
  io::Study st = io::Study::parse(R"(
[dem.measure]
region_min_mm = [-1, -2, 3]
region_max_mm = [4, 5, 6]
heap = "radial"
heap_axis_mm = [7, 8]
heap_bin_mm = 2.5
heap_fit_to = 0.7
)",
                                  "t.toml");
  const BulkMeasureSpec m = parse_bulk_measures(st.root());
  EXPECT_NO_THROW(st.finish());
  EXPECT_TRUE(m.region && m.heap);
  EXPECT_DOUBLE_EQ(m.region_lo.y, -2e-3);
  EXPECT_DOUBLE_EQ(m.region_hi.z, 6e-3);
  EXPECT_EQ(m.heap_spec.profile, HeapSpec::Profile::kRadial);
  EXPECT_DOUBLE_EQ(m.heap_spec.axis.x, 7e-3);
  EXPECT_DOUBLE_EQ(m.heap_spec.bin_width, 2.5e-3);
  EXPECT_DOUBLE_EQ(m.heap_spec.fit_from, 0.2);
  EXPECT_DOUBLE_EQ(m.heap_spec.fit_to, 0.7);
  // Absent: nothing measured, nothing asked.
  io::Study none = io::Study::parse("[dem]\n", "n.toml");
  EXPECT_FALSE(parse_bulk_measures(none.root()).any());
}

TEST(BulkMeasureSpec, NamesTheKeyOfBadInput) {
  EXPECT_TRUE(
      mentions(problems_of("[dem.measure]\nregion_min_mm = [0, 0, 0]\n"), "dem.measure.region_max_mm", "give both"));
  EXPECT_TRUE(mentions(problems_of("[dem.measure]\nregion_min_mm = [0, 0, 0]\nregion_max_mm = [1, -1, 1]\n"),
                       "dem.measure.region_max_mm", "must exceed"));
  EXPECT_FALSE(problems_of("[dem.measure]\nheap = \"x\"\n").empty());  // heap_bin_mm missing
  EXPECT_TRUE(
      mentions(problems_of("[dem.measure]\nheap = \"x\"\nheap_bin_mm = 1\nheap_fit_from = 0.6\nheap_fit_to = 0.5\n"),
               "dem.measure.heap_fit_to", "must exceed"));
  EXPECT_TRUE(mentions(problems_of("[dem.measure]\n"), "dem.measure.heap", "asks for nothing"));
  EXPECT_FALSE(problems_of("[dem.measure]\nheap = \"x\"\nheap_bin = 1\n").empty());  // unit missing: unknown key
}

TEST(BulkMeasureCli, RunWritesTheSolidFractionOfALatticeAndTheHeapProfile) {
  const auto dir = std::filesystem::temp_directory_path() / "tdk_dem_cli_measure";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // Simple cubic lattice, r = 1 mm, spacing 2.5 mm, centres at 1 + 2.5 k mm; no gravity, one step.
  io::write_file_atomic(dir / "s.toml", tdk::test::dem_header({.time_step_s = 1e-6,
                                                               .duration_s = 1e-6,
                                                               .record_interval_s = 1e-6,
                                                               .domain_min_mm = {-5, -5, -5},
                                                               .domain_max_mm = {25, 25, 25},
                                                               .gravity_m_per_s2 = std::array<double, 3>{0, 0, 0},
                                                               .steel = false,
                                                               .restitution = 0.3}) +
                                            R"([[dem.particles]]
kind = "lattice"
material = "soil"
min_mm = [0, 0, 0]
max_mm = [20, 20, 20]
radius_mm = 1
spacing_mm = 2.5

[dem.measure]
region_min_mm = [2.25, 2.25, 2.25]
region_max_mm = [12.25, 14.75, 9.75]
heap = "x"
heap_bin_mm = 2.5
)");
  const auto out = dir / "out";
  const auto run = tdk::test::run_tdk({"dem", "run", (dir / "s.toml").string(), "-q", "--json", "-o", out.string()});
  ASSERT_EQ(run.rc, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  ASSERT_TRUE(j.contains("measures"));
  const auto& m = j["measures"];
  // 1e-9: the spheres moved by nothing (no gravity, no contacts); the quadrature is good to 1e-12.
  EXPECT_NEAR(m["solid_fraction"].get<double>(), 4.0 / 3.0 * std::numbers::pi / (2.5 * 2.5 * 2.5), 1e-9);
  EXPECT_DOUBLE_EQ(m["coordination"].get<double>(), 0.0);
  // A flat-topped block has no flank between 20 % and 80 % of its height: no angle, and why.
  EXPECT_TRUE(m["repose_angle_deg"].is_null());
  EXPECT_TRUE(m.contains("heap_message"));
  EXPECT_NEAR(m["heap_height_mm"].get<double>(), 19.5, 1e-9);
  for (const char* f : {"heap_profile.csv", "heap.svg", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tdk::dem

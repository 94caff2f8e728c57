// Solids of generated gears read back through Open CASCADE (valid, volume = face width × area) and
// the STL checked watertight by tdk's own reader.
#include <cmath>
#include <filesystem>
#include <numbers>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tdk/core/error.hpp"
#include "tdk/gears/generation.hpp"
#include "tdk/gears/mesh.hpp"
#include "tdk/io/step.hpp"

using namespace tdk;
namespace fs = std::filesystem;

namespace {
fs::path tmp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tdk_gears_cad_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}
io::Loop loop_of(const std::vector<gears::P2>& v) {
  io::Loop l;
  for (const auto& q : v) l.push_back({q.x, q.y});
  return l;
}
}  // namespace

TEST(GearSolids, StepReadsBackValidWithFaceWidthTimesArea) {
  if (!io::occt_available()) GTEST_SKIP() << "built without Open CASCADE";
  // An elliptical gear (a = 25 mm, e = 0.2, m = 2 mm) with a 10 mm bore and a 3 × 1.4 mm keyway.
  std::vector<double> ratio(720);
  for (std::size_t j = 0; j < ratio.size(); ++j) ratio[j] = gears::ellipse_ratio(0.2, 2 * std::numbers::pi * j / 720.0);
  const gears::PitchPair pp = gears::pitch_pair(ratio, 0.05);
  gears::GenerationSpec g;
  const gears::Centrode c(pp.driver);
  const gears::GearTeeth t = gears::generate_teeth(c, 23, g);
  gears::Bore b{0.010, 0.003, 0.0014, 0.0};
  const auto bore = gears::bore_outline(b);
  const double area = gears::polygon_area(t.outline) - gears::polygon_area(bore);
  ASSERT_GT(area, 0.0);
  io::Prism p;
  p.name = "ellipse";
  p.outer = loop_of(t.outline);
  p.holes.push_back(loop_of(bore));
  p.thickness = 0.012;
  p.x = 0.1;
  p.rotation = 0.3;
  const fs::path step = tmp("gear.step"), stl = tmp("gear.stl");
  io::write_step(step, {p});
  const io::StepReadBack rb = io::read_step(step);
  EXPECT_EQ(rb.solids, 1);
  EXPECT_TRUE(rb.valid);
  // The bound is 0.1 %. The solid's edges are cubic B-splines within 0.5 µm of the outline's
  // points, and the volume is OCCT's from a 1 µm triangulation: 0.5 µm × a perimeter of 0.5 m over an
  // area of 1.8e-3 m² is 1.4e-4, so 2e-4 is what the method owes.
  EXPECT_NEAR(rb.volume, p.thickness * area, 1e-3 * p.thickness * area);
  EXPECT_NEAR(rb.volume, p.thickness * area, 2e-4 * p.thickness * area);
  io::write_stl(stl, {p});
  const io::StlCheck sc = io::check_stl(stl);
  EXPECT_TRUE(sc.watertight) << sc.open_edges << " open, " << sc.bad_edges << " bad edges";
  // The outline's own polygon extruded: 2 side triangles per point and n + 2h − 2 per cap (points
  // closer than 0.1 µm merged, so at most a few fewer).
  const std::size_t n = t.outline.size() + bore.size();
  EXPECT_LE(sc.triangles, 4 * n);
  EXPECT_GE(sc.triangles, 4 * n - 40);
  // The polygon itself, in single-precision millimetres (relative rounding ~6e-8 a coordinate at
  // 100 mm from the origin): the volume is face width × area to 1e-6.
  EXPECT_NEAR(sc.volume, p.thickness * area, 1e-6 * p.thickness * area);
  // In double precision, before the file: to rounding.
  EXPECT_NEAR(io::mesh_volume(io::prism_mesh(p)), p.thickness * area, 1e-9 * p.thickness * area);
}

TEST(GearSolids, AnOutlineThatCrossesItselfIsRefusedNotWritten) {
  // A bow tie bounds no solid: neither writer makes one, and neither leaves a file behind.
  io::Prism p;
  p.name = "bowtie";
  p.outer = {{0, 0}, {0.02, 0.02}, {0.02, 0}, {0, 0.02}};
  const fs::path stl = tmp("bowtie.stl"), step = tmp("bowtie.step");
  EXPECT_THROW(io::write_stl(stl, {p}), RuntimeError);
  EXPECT_FALSE(fs::exists(stl));
  if (io::occt_available()) {
    EXPECT_THROW(io::write_step(step, {p}), RuntimeError);
    EXPECT_FALSE(fs::exists(step));
  }
}

TEST(GearSolids, ALongPlateWithRoundEndsReadsBackValidWithItsArea) {
  // A 233 mm arm, 18 mm wide, with round ends and a pivot hole: its long straight sides join dense
  // arcs, where an unchecked B-spline fit swung metres wide (an invalid solid that never meshed).
  io::Prism p;
  p.name = "arm";
  const double len = 0.233, h = 0.009, rp = 0.005;
  for (int k = 0; k <= 24; ++k) {
    const double a = -0.5 * std::numbers::pi + std::numbers::pi * k / 24;
    p.outer.push_back({len + h * std::cos(a), h * std::sin(a)});
  }
  for (int k = 0; k <= 24; ++k) {
    const double a = 0.5 * std::numbers::pi + std::numbers::pi * k / 24;
    p.outer.push_back({h * std::cos(a), h * std::sin(a)});
  }
  io::Loop hole;
  for (int k = 0; k < 48; ++k)
    hole.push_back({rp * std::cos(2 * std::numbers::pi * k / 48), rp * std::sin(2 * std::numbers::pi * k / 48)});
  p.holes.push_back(hole);
  p.thickness = 0.005;
  std::vector<gears::P2> o, b;
  for (const auto& q : p.outer) o.push_back({q[0], q[1]});
  for (const auto& q : hole) b.push_back({q[0], q[1]});
  const double area = gears::polygon_area(o) - gears::polygon_area(b);
  const fs::path stl = tmp("arm.stl");
  io::write_stl(stl, {p});
  const io::StlCheck sc = io::check_stl(stl);
  EXPECT_TRUE(sc.watertight);
  EXPECT_NEAR(sc.volume, p.thickness * area, 1e-6 * p.thickness * area);  // the polygon, as above
  if (!io::occt_available()) return;
  const fs::path step = tmp("arm.step");
  io::write_step(step, {p});
  const io::StepReadBack rb = io::read_step(step);
  EXPECT_EQ(rb.solids, 1);
  EXPECT_TRUE(rb.valid);
  // The B-splines follow the arcs past the polygon's chords: the round ends gain 0.66 mm² and the
  // hole 0.22 mm² (circle minus inscribed polygon), +1.0e-4 of the 4370 mm²; the bound is 0.1 %.
  EXPECT_NEAR(rb.volume, p.thickness * area, 1e-3 * p.thickness * area);
  EXPECT_GT(rb.volume, p.thickness * area);
}

TEST(GearSolids, StlCheckerFindsAHole) {
  // A tetrahedron with one face missing is not watertight (three open edges).
  const fs::path f = tmp("open.stl");
  {
    std::FILE* o = std::fopen(f.string().c_str(), "w");
    std::fputs("solid t\n", o);
    const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const int faces[3][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}};
    for (const auto& fc : faces) {
      std::fputs("facet normal 0 0 0\nouter loop\n", o);
      for (int k : fc) std::fprintf(o, "vertex %g %g %g\n", v[k][0], v[k][1], v[k][2]);
      std::fputs("endloop\nendfacet\n", o);
    }
    std::fputs("endsolid t\n", o);
    std::fclose(o);
  }
  const io::StlCheck c = io::check_stl(f);
  EXPECT_EQ(c.triangles, 3u);
  EXPECT_EQ(c.open_edges, 3u);
  EXPECT_FALSE(c.watertight);
}

// The cylindrical cam as a solid (tdk/cam/solid.hpp) and its groove drawing: the enclosed volume
// against an independent closed form, the STL watertight, the STEP read back valid through Open
// CASCADE, and the DXF's two drawings on their own layers, apart.
#include "tdk/cam/solid.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

#include "tdk/cam/present.hpp"
#include "tdk/io/step.hpp"

namespace tdk::cam {
namespace {

constexpr double kPi = std::numbers::pi;

// The seed's cam: Ø25 mm, grooves 12 mm wide and 5 mm deep, lift 12.5 mm, two opposite-hand grooves.
CamGeometry seed_cam() { return CamGeometry{}; }

// The volume of a barrel with radial-walled grooves, from the groove law alone: the full tube minus,
// per groove, (R_o² − R_i²)/2 · ∫(z_hi − z_lo) dθ, where ∫(z_hi − z_lo) dθ = A / r_m and A, the area
// of the developed groove (a band of width w round the developed centreline), is w times the
// centreline's length (Pappus' band formula, the band folding nowhere).
double expected_volume(const CamGeometry& g, const BarrelSpec& b, double length) {
  const GrooveCurves cv = groove_curves(g, 20001);
  double arc = 0.0;
  for (std::size_t k = 1; k < cv.x_mean.size(); ++k)
    arc += std::hypot(cv.x_mean[k] - cv.x_mean[k - 1], cv.s[k] - cv.s[k - 1]);
  const double ro = outer_radius(g), ri = inner_radius(g), rb = 0.5 * b.bore_diameter;
  const double groove = 0.5 * (ro * ro - ri * ri) * g.groove_width * arc / mean_radius(g);
  return kPi * (ro * ro - rb * rb) * length - g.grooves * groove;
}

std::filesystem::path tmp(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("tdk_cam_solid_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d / name;
}

TEST(CamSolid, VolumeMatchesTheGrooveLawAndTheStlIsWatertight) {
  const CamGeometry g = seed_cam();
  const BarrelSpec b;
  const Barrel barrel = barrel_solid(g, b);
  EXPECT_NEAR(barrel.length, 2 * (0.0125 + 0.012) + 3 * 0.004, 1e-15);
  // 0.1 %: 360 flat facets shrink the circle's area by (2π/360)²/6 = 5e-5, and the walls are
  // linear between stations; the closed form itself is exact.
  const double v = io::mesh_volume(barrel.mesh), ve = expected_volume(g, b, barrel.length);
  EXPECT_NEAR(v / ve, 1.0, 1e-3) << v * 1e9 << " mm³ against " << ve * 1e9;
  const auto stl = tmp("cam.stl");
  io::write_stl(stl, barrel.mesh);
  const io::StlCheck c = io::check_stl(stl);
  EXPECT_TRUE(c.watertight) << c.open_edges << " open, " << c.bad_edges << " bad edges";
  EXPECT_EQ(c.triangles, barrel.mesh.triangles.size());
  EXPECT_NEAR(c.volume / v, 1.0, 1e-5);  // the file holds single-precision millimetres
}

TEST(CamSolid, OneGrooveAndAnotherBoreChangeTheVolumeAsTheClosedFormSays) {
  CamGeometry g = seed_cam();
  g.grooves = 1;
  g.lift = 0.008;
  BarrelSpec b;
  b.bore_diameter = 0.010;
  b.stations = 180;
  const Barrel barrel = barrel_solid(g, b);
  EXPECT_NEAR(io::mesh_volume(barrel.mesh) / expected_volume(g, b, barrel.length), 1.0, 1e-3);
}

TEST(CamSolid, ABoreWiderThanTheGrooveBottomIsAnInputError) {
  BarrelSpec b;
  b.bore_diameter = 0.016;  // the groove bottom is Ø15 mm
  EXPECT_THROW(barrel_solid(seed_cam(), b), InputError);
}

TEST(CamSolid, StepReadsBackAsOneValidSolidOfTheSameVolume) {
  if (!io::occt_available()) GTEST_SKIP() << "built without Open CASCADE";
  CamGeometry g = seed_cam();
  BarrelSpec b;
  const Barrel barrel = barrel_solid(g, b);  // 360 stations, as `tdk cam cad` writes it
  const auto step = tmp("cam.step");
  io::write_step(step, barrel.loft);
  const io::StepReadBack r = io::read_step(step);
  EXPECT_EQ(r.solids, 1);
  EXPECT_TRUE(r.valid);
  // The bands are ruled between rings interpolated through the stations, so the solid follows the
  // groove walls between stations where the facets cut chords: closer to the closed form than the
  // facets are (their own 1e-3 is the chords' sagitta). The bound is 0.1 %.
  const double exact = expected_volume(g, b, barrel.length);
  EXPECT_NEAR(r.volume / exact, 1.0, 1e-3);
  EXPECT_LE(std::abs(r.volume / exact - 1.0), std::abs(io::mesh_volume(barrel.mesh) / exact - 1.0));
  // One face a band (4 + 4 per groove) instead of one a facet: 21.5 MB of planar faces became this.
  EXPECT_LT(std::filesystem::file_size(step), 3'000'000u);
}

TEST(CamSolid, TheFacetStepOfTheMeshStillReadsBackExactly) {
  if (!io::occt_available()) GTEST_SKIP() << "built without Open CASCADE";
  BarrelSpec b;
  b.stations = 48;  // the facet writer sews every triangle
  const Barrel barrel = barrel_solid(seed_cam(), b);
  const auto step = tmp("cam_facets.step");
  io::write_step(step, barrel.mesh);
  const io::StepReadBack r = io::read_step(step);
  EXPECT_EQ(r.solids, 1);
  EXPECT_TRUE(r.valid);
  EXPECT_NEAR(r.volume / io::mesh_volume(barrel.mesh), 1.0, 1e-9);  // the same planar facets
}

// The developed groove and the 3-D centreline on their own layers, the centreline's drawing wholly to
// the right of the development.
TEST(CamSolid, GrooveDxfPutsTheTwoDrawingsOnTheirOwnLayersApart) {
  const CamGeometry g = seed_cam();
  const std::string dxf = groove_dxf(g, groove_curves(g, 361));
  std::istringstream in(dxf);
  std::string code, value, layer, entity;
  std::map<std::string, std::pair<double, double>> x_range;  // layer -> min, max x (mm)
  while (std::getline(in, code) && std::getline(in, value)) {
    const int k = std::stoi(code);
    if (k == 0) entity = value;
    if (k == 8) layer = value;
    // A POLYLINE header's own point is R12's dummy (0, 0, 0); the drawing is in its VERTEX points.
    if (k == 10 && !layer.empty() && entity != "POLYLINE") {
      auto [it, fresh] =
          x_range.try_emplace(layer, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
      it->second.first = std::min(it->second.first, std::stod(value));
      it->second.second = std::max(it->second.second, std::stod(value));
    }
  }
  for (const char* l :
       {"DEVELOPED_CENTRELINE", "DEVELOPED_WALLS", "DEVELOPED_EDGE_OUTER", "DEVELOPED_EDGE_INNER", "CENTRELINE_3D"})
    ASSERT_TRUE(x_range.count(l)) << l;
  double developed_max = -1e9;
  for (const char* l : {"DEVELOPED_CENTRELINE", "DEVELOPED_WALLS", "DEVELOPED_EDGE_OUTER", "DEVELOPED_EDGE_INNER"})
    developed_max = std::max(developed_max, x_range[l].second);
  EXPECT_NEAR(developed_max, 2 * kPi * 12.5, 1.0);  // the outer edge developed: π D (mm)
  EXPECT_GT(x_range["CENTRELINE_3D"].first, developed_max + 5.0);
}

}  // namespace
}  // namespace tdk::cam

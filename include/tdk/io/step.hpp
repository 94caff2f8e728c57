#pragma once
// Solids for CAD: plates extruded from closed outlines (gears, carriers, arms), written as STEP
// AP214 (one named product per part) through Open CASCADE (LGPL-2.1 with exception, linked
// dynamically; optional at build time: `occt_available()` says whether it is there), and as STL by
// tdk's own writer (always there). STEP and STL are written in millimetres; every coordinate given here is in metres.
// Files are written to a temporary name and renamed when complete.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tdk::io {

using Loop = std::vector<std::array<double, 2>>;  ///< closed polygon (m), last point not repeated

/// A plate: `outer` minus `holes`, extruded along +z from z0 by `thickness`, then turned by
/// `rotation` about the z axis and moved by (x, y). Loops in any orientation.
struct Prism {
  std::string name;  ///< the product name in the STEP file
  Loop outer;
  std::vector<Loop> holes;
  double z0 = 0.0;          ///< m
  double thickness = 0.01;  ///< m, > 0
  double x = 0.0, y = 0.0;  ///< placement, m
  double rotation = 0.0;    ///< rad
};

/// A closed triangle mesh (m): a solid bounded by planar triangles, each listed counter-clockwise
/// seen from outside. For shapes no extrusion makes (a barrel with a groove that winds round it).
struct Mesh {
  std::string name;  ///< the product name in the STEP file
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};
/// The enclosed volume by the divergence theorem, m³ (positive for outward triangles).
double mesh_volume(const Mesh& m);
/// Writes the mesh as one STEP AP214 solid: its triangles as planar faces sewn into one closed
/// shell. Throws tdk::RuntimeError without Open CASCADE or when the faces do not close.
void write_step(const std::filesystem::path& path, const Mesh& m);
/// Writes the mesh as a binary STL (tdk's own writer; no Open CASCADE needed). Atomic.
void write_stl(const std::filesystem::path& path, const Mesh& m);

/// A solid bounded by ruled bands between closed rings (m): ring j and ring j + 1 (the last with the
/// first) joined point to point. Every ring has the same number of points n ≥ 3, point i of each at
/// the same parameter 2πi/n. A body swept round an axis with a profile that varies round it (a barrel
/// whose grooves wind round it) is one: ring j is profile point j at every station.
struct Loft {
  std::string name;  ///< the product name in the STEP file
  std::vector<std::vector<std::array<double, 3>>> rings;
};
/// Writes the loft as one STEP AP214 solid: each ring a periodic cubic B-spline through its points,
/// each band the ruled surface between two rings, one face each, sewn into one closed shell (a few
/// faces where a triangle mesh of the same body gives one planar face per facet). Throws
/// tdk::RuntimeError without Open CASCADE or when the bands do not close.
void write_step(const std::filesystem::path& path, const Loft& l);

/// True when tdk was built with Open CASCADE.
bool occt_available();

/// Writes the parts as one STEP AP214 file (an assembly of named solids). Each loop is cut at its
/// corners (a turn above 15°) and each run between two corners is one cubic B-spline edge within
/// 0.5 µm of the run's points, accepted only where it also stays near the polygon between them
/// (else the run is halved, down to straight edges). Throws tdk::RuntimeError without Open CASCADE,
/// when a loop crosses itself or another, or when a solid cannot be built.
void write_step(const std::filesystem::path& path, const std::vector<Prism>& parts);
/// The plate as a closed triangle mesh: each loop's polygon extruded as it is (two triangles per
/// edge on the sides; the caps by ear clipping, `tdk::triangulate`, the holes joined by bridges), so
/// its volume is the thickness times the polygon's area to rounding. Points closer than 0.1 µm to
/// the previous one are merged first (the STL's single-precision millimetres resolve ~60 nm at 1 m).
/// Throws tdk::RuntimeError when a loop crosses itself or another (no solid is made of it).
Mesh prism_mesh(const Prism& p);
/// Writes the parts as one binary STL, each its `prism_mesh` (tdk's own writer: no Open CASCADE
/// needed, and the facets are the outline's own points, not a re-triangulation of fitted curves).
void write_stl(const std::filesystem::path& path, const std::vector<Prism>& parts);

/// A STEP file read back through Open CASCADE.
struct StepReadBack {
  int solids = 0;
  bool valid = false;                 ///< BRepCheck_Analyzer on the whole shape
  double volume = 0.0;                ///< m³
  std::vector<double> solid_volumes;  ///< m³, in file order
};
StepReadBack read_step(const std::filesystem::path& path);

/// An STL file's topology (tdk's own reader, ASCII or binary): watertight when every edge, with
/// vertices merged by exact coordinates, is shared by exactly two triangles in opposite directions.
struct StlCheck {
  std::size_t triangles = 0;
  std::size_t open_edges = 0;  ///< edges used once
  std::size_t bad_edges = 0;   ///< edges used more than twice or twice in the same direction
  bool watertight = false;
  double volume = 0.0;  ///< enclosed volume by the divergence theorem, m³ (file in mm)
};
StlCheck check_stl(const std::filesystem::path& path);

}  // namespace tdk::io

#pragma once
// VTK XML writers for ParaView: PolyData (.vtp) of points (as vertices) or line segments, the same
// data as an UnstructuredGrid (.vtu, for readers that take only that, such as meshio), and a .pvd
// collection that strings time steps together. ASCII, numbers in shortest round-trip form, so a
// file read back gives the same doubles.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace tdk::io {

/// A named data array: `components` values per point (or per cell), row-major.
struct VtkArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
  bool integer = false;  ///< written as Int64 (ids, types)
};

/// Points (x, y, z per point, m) and optionally line cells between point pairs or polygon cells
/// (triangles and quads: a surface mesh, plane walls). With neither every point is a vertex cell.
/// Lines and polygons are not mixed.
struct PolyData {
  std::vector<double> points;                          ///< 3 per point
  std::vector<std::array<std::int64_t, 2>> lines;      ///< point index pairs; empty: vertices
  std::vector<std::array<std::int64_t, 3>> triangles;  ///< point index triples (polys); empty: none
  std::vector<std::array<std::int64_t, 4>> quads;      ///< point index quadruples (polys, after the triangles)
  std::vector<VtkArray> point_data;
  std::vector<VtkArray> cell_data;  ///< one tuple per cell (vertex, line or triangle)

  std::size_t point_count() const { return points.size() / 3; }
  std::size_t cell_count() const {
    if (!triangles.empty() || !quads.empty()) return triangles.size() + quads.size();
    return lines.empty() ? point_count() : lines.size();
  }
};

/// How the arrays are stored: inline ASCII (readable, diffable), or binary appended (raw little-
/// endian bytes after the XML, each array behind its UInt64 byte count: about a third of the size
/// and read without parsing text; ParaView and vtkXMLPolyDataReader read both).
enum class VtkEncoding { kAscii, kAppendedBinary };

/// The .vtp document. Preconditions: every array has count * components values (TDK_ASSERT).
std::string to_vtp(const PolyData& d, VtkEncoding enc = VtkEncoding::kAscii);
/// The same data as a .vtu document (vertex cells, VTK type 1, line cells, type 3, triangles, type 5,
/// quads, type 9). meshio reads .vtu but not .vtp (it has no PolyData reader).
std::string to_vtu(const PolyData& d);
/// A .pvd collection: (time in s, file name relative to the .pvd) per step.
std::string to_pvd(const std::vector<std::pair<double, std::string>>& steps);

}  // namespace tdk::io

#pragma once
// Plane polygons with holes: a simplicity test and a triangulation by ear clipping, for the caps of
// extruded solids (the STL of gears and plates) and for any check that an outline is one.
#include <array>
#include <cstdint>
#include <vector>

namespace tdk {

using Point2 = std::array<double, 2>;
using Ring = std::vector<Point2>;  ///< closed polygon, last point not repeated; any orientation

/// Twice the signed area (positive counter-clockwise), in the square of the points' unit.
double ring_area2(const Ring& r);

/// True when no two edges of the rings that are not neighbours in one ring share a point (touch or
/// cross): then `rings[0]` and the others bound a polygon with holes, provided the holes lie inside.
/// A sweep over the edges' x-extents, O(n·k) for k edges overlapping in x. Rings of fewer than 3
/// points are not simple.
bool rings_are_simple(const std::vector<Ring>& rings);

/// Triangulates the polygon `outer` minus `holes` by ear clipping (Eberly, "Triangulation by Ear
/// Clipping", Geometric Tools, 2002: each hole joined to the outer ring by a bridge to a visible
/// vertex, then ears cut one by one; the ear test looks only at reflex vertices, found through a
/// uniform grid). The vertices are numbered outer first, then each hole, in the order given.
/// Every vertex is used and every ring edge is an edge of exactly one triangle (a vertex on a
/// straight line between its neighbours gives a triangle of zero area rather than a T-junction), so
/// an extrusion's side quads close the two caps into a watertight mesh. Triangles are counter-
/// clockwise (normal +z); there are n + 2h − 2 of them for n vertices and h holes. Precondition: the
/// rings are simple (`rings_are_simple`) and the holes inside `outer`, apart from each other.
/// Throws tdk::RuntimeError when no ear is left (the rings are not such a polygon).
std::vector<std::array<std::uint32_t, 3>> triangulate(const Ring& outer, const std::vector<Ring>& holes = {});

}  // namespace tdk

#pragma once
// Triangle meshes as DEM walls: welded vertices and topology (edges shared between triangles), the
// closed-mesh check, inside/outside by winding number, and sphere–triangle contact detection with
// face, edge and vertex classification so that a sphere touching a shared edge or vertex is counted
// once (the feature rules of Kremmer & Favier 2001 / Su et al. 2011, as in most DEM codes).
// Coordinates are metres in the mesh's own (body) frame; prescribed motion (mesh_motion.hpp) maps
// the body frame to the world.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tdk/dem/vec3.hpp"

namespace tdk::dem {

/// The engine's particle vectors and the mesh code's Eigen vectors, converted both ways.
inline Eigen::Vector3d to_eigen(const Vec3& a) { return {a.x, a.y, a.z}; }
inline Vec3 to_vec3(const Eigen::Vector3d& a) { return {a.x(), a.y(), a.z()}; }

/// A triangle mesh with welded vertices. Triangles are counter-clockwise seen from outside when the
/// mesh is closed and consistently oriented.
struct TriangleMesh {
  std::string name;                           ///< for messages (file name or study key)
  std::vector<Eigen::Vector3d> vertices;      ///< m
  std::vector<std::array<int, 3>> triangles;  ///< vertex indices
};

/// Edges and adjacency, built once per mesh by `build_topology`.
struct MeshTopology {
  std::vector<std::array<int, 2>> edges;           ///< vertex pairs, first < second
  std::vector<std::array<int, 3>> triangle_edges;  ///< edge of (v0,v1), (v1,v2), (v2,v0)
  std::vector<std::array<int, 2>> edge_triangles;  ///< up to two triangles per edge (-1: none)
  std::vector<int> edge_use_count;                 ///< how many triangles use each edge
  std::vector<int> vertex_triangle_start;          ///< CSR: triangles around vertex v are
  std::vector<int> vertex_triangle_ids;            ///<   ids[start[v] .. start[v+1])
  std::vector<Eigen::Vector3d> normals;            ///< unit normal per triangle (right-hand rule)
  std::vector<double> areas;                       ///< m^2
};
MeshTopology build_topology(const TriangleMesh& mesh);

/// Welds vertices closer than `tolerance` (m; 0 = identical coordinates only) and drops triangles
/// that become degenerate (two equal vertex indices). Returns the number of triangles dropped.
int weld_vertices(TriangleMesh& mesh, double tolerance = 0.0);

/// Whether every edge is shared by exactly two triangles with opposite orientation (a closed,
/// consistently oriented 2-manifold).
struct ClosedCheck {
  bool closed = true;
  int boundary_edges = 0;      ///< used by one triangle only (holes)
  int non_manifold_edges = 0;  ///< used by three or more
  int misoriented_edges = 0;   ///< two triangles traverse the edge in the same direction
  Eigen::Vector3d first_bad_edge_midpoint = Eigen::Vector3d::Zero();  ///< m, for messages
  std::string message() const;  ///< "3 boundary edges (holes), first at (x, y, z) mm" etc.
};
ClosedCheck check_closed(const TriangleMesh& mesh, const MeshTopology& topo);
/// Throws InputError naming the mesh and what is wrong when it is not closed.
void require_closed(const TriangleMesh& mesh, const MeshTopology& topo, const std::string& key = {});

/// Signed volume (m^3), positive for an outward-oriented closed mesh (divergence theorem).
double mesh_volume(const TriangleMesh& mesh);
/// Generalised winding number of point p (1 inside a closed outward mesh, 0 outside; van Oosterom &
/// Strackee 1983 solid angles). Robust to the point lying near a vertex or an edge.
double winding_number(const TriangleMesh& mesh, const Eigen::Vector3d& p);
inline bool inside(const TriangleMesh& mesh, const Eigen::Vector3d& p) { return winding_number(mesh, p) > 0.5; }
/// Axis-aligned bounds (m).
void mesh_bounds(const TriangleMesh& mesh, Eigen::Vector3d& lo, Eigen::Vector3d& hi);
/// Applies x -> rotation * x + translation to every vertex.
void transform(TriangleMesh& mesh, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

/// Which feature of a triangle is closest to a point.
enum class Feature : std::uint8_t { kFace = 0, kEdge = 1, kVertex = 2 };

/// Closest point on triangle (a, b, c) to p and the feature it lies on (Ericson 2005, §5.1.5).
/// `local` is 0..2: the vertex (a, b, c) or the edge (ab, bc, ca) index; unused for a face.
struct ClosestPoint {
  Eigen::Vector3d point;
  Feature feature = Feature::kFace;
  int local = 0;
};
ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);

/// One sphere–mesh contact, counted once whatever number of triangles share its feature.
struct MeshContact {
  Feature feature = Feature::kFace;
  int index = 0;           ///< triangle, edge or vertex index, by `feature`
  int triangle = 0;        ///< a triangle that owns the feature (for its normal, material, ...)
  Eigen::Vector3d point;   ///< contact point on the mesh (m)
  Eigen::Vector3d normal;  ///< unit, from the mesh towards the sphere centre
  double overlap = 0.0;    ///< radius - distance (m), > 0
  /// A key unique within the mesh for the contact history: feature in the top 2 bits, index below.
  std::uint32_t key() const { return (static_cast<std::uint32_t>(feature) << 30) | static_cast<std::uint32_t>(index); }
};

/// A uniform grid over the triangles' bounds for fast queries (built in the body frame, so a mesh
/// that moves rigidly never rebuilds it: query with the sphere centre mapped into the body frame).
class MeshIndex {
 public:
  /// `cell` (m): grid spacing, typically about the largest particle diameter; 0 picks one from the mesh.
  MeshIndex(const TriangleMesh& mesh, double cell = 0.0);
  /// Appends to `out` the triangles whose bounds, grown by `radius`, contain `p` (may repeat none).
  void candidates(const Eigen::Vector3d& p, double radius, std::vector<int>& out) const;

 private:
  Eigen::Vector3d lo_;
  double cell_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<int> start_;  // CSR: triangles of cell k are ids_[start_[k] .. start_[k+1])
  std::vector<int> ids_;
  std::vector<Eigen::Vector3d> tri_lo_, tri_hi_;
};

/// Contacts of a sphere (centre p, radius r, in the mesh's frame) with the mesh: the local minima
/// of the distance from p to the surface that are closer than r. Each triangle's closest point is a
/// candidate; a point on an edge or a vertex is kept only when every triangle sharing that edge or
/// vertex has the same closest point (otherwise a neighbour is closer, so the point is no local
/// minimum: this drops the edge next to a touched face and the vertex next to a touched edge), and
/// coincident points are merged (faces first). A shared edge or vertex therefore counts once, a
/// convex edge or corner once, and a concave corner once per face.
/// `scratch` avoids allocation in loops. Output sorted by key, so it is deterministic.
void sphere_mesh_contacts(const TriangleMesh& mesh, const MeshTopology& topo, const MeshIndex& index,
                          const Eigen::Vector3d& p, double r, std::vector<MeshContact>& out, std::vector<int>& scratch);
/// The same contacts from a given list of candidate triangles (ascending ids, no repeats) that holds
/// every triangle closer to p than r: the output is then the same, bit for bit, as the indexed query's
/// (mesh_wall.cpp keeps such lists between rebuilds).
void sphere_mesh_contacts(const TriangleMesh& mesh, const MeshTopology& topo, const std::vector<int>& candidates,
                          std::size_t first, std::size_t last, const Eigen::Vector3d& p, double r,
                          std::vector<MeshContact>& out);
/// Appends to `out` the triangles (ascending ids) whose closest point lies within `radius` (m) of p.
void triangles_within(const TriangleMesh& mesh, const MeshIndex& index, const Eigen::Vector3d& p, double radius,
                      std::vector<int>& out, std::vector<int>& scratch);

}  // namespace tdk::dem

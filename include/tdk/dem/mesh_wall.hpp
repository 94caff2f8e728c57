#pragma once
// Triangle-mesh walls in the engine: a closed or open mesh in its body frame, moved by a prescribed
// motion, touching particles through the same contact laws as particle pairs (contact_forces with
// r_j = 0). The geometry (topology, grid index) is built once; the mesh never changes shape, so a
// particle is mapped into the body frame and queried there.
// Contact history is kept per (particle id, mesh) as a short list of the previous step's contacts;
// a new contact takes the history of the old one whose normal is closest (within 30 degrees), so a
// sphere that rolls or slides from one triangle, edge or vertex to the next keeps its tangential
// spring (the feature changes, the contact does not).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "tdk/dem/contact.hpp"
#include "tdk/dem/mesh.hpp"
#include "tdk/dem/mesh_motion.hpp"
#include "tdk/dem/vec3.hpp"

namespace tdk::dem {

/// The immutable part of a mesh wall.
struct MeshGeometry {
  TriangleMesh mesh;
  MeshTopology topo;
  MeshIndex index;
  Eigen::Vector3d lo, hi;  ///< body-frame bounds (m)
  MeshGeometry(TriangleMesh m, double cell);
};

/// A mesh wall of a Model.
struct MeshWall {
  std::string name;
  std::shared_ptr<const MeshGeometry> geometry;  ///< shared: copying a Model does not copy the mesh
  PrescribedMotion motion;                       ///< body frame to world over time
  int material = 0;                              ///< index into Model::materials
};

/// Builds the geometry of a mesh for use as a wall; `cell` (m) the index spacing, about a particle
/// diameter (0: chosen from the mesh).
MeshWall make_mesh_wall(std::string name, TriangleMesh mesh, PrescribedMotion motion, int material, double cell = 0.0);

/// History of one particle–mesh contact.
struct MeshContactHistory {
  Vec3 normal;     ///< world normal at the last step (unit)
  Vec3 shear;      ///< tangential displacement (m)
  ContactAux aux;  ///< model history
};

/// The mesh pass's broad phase, a cache beside the state (never in checkpoints; an empty one is
/// rebuilt at the next pass). Per mesh, per particle: the triangles within the contact reach plus
/// the skin (Model::skin) of the particle at the last build, in the body frame. A triangle the
/// particle can touch now is in its list while the particles' largest displacement since that build
/// plus the mesh's (the largest over the corners of its body-frame bounds: the displacement of a
/// rigid motion is affine, so its length is largest at a corner) stays within the skin; the narrow
/// phase then sees the same triangles in the same order as an indexed query, bit for bit.
/// A mesh is rebuilt alone when it moved; all are when the particles moved half a skin from the
/// reference positions, when the neighbour list re-sorted the particles, or when the model's meshes,
/// their materials, gaps or the skin changed.
struct MeshBroadPhase {
  struct Mesh {
    const MeshGeometry* geometry = nullptr;  ///< the mesh the lists were built for
    int material = -1;                       ///< its material then
    std::vector<double> gap;                 ///< interaction gap per particle material then (m)
    std::array<Vec3, 8> corners{};           ///< world corners of the body-frame bounds then (m)
    double moved_before = 0.0;               ///< particles' largest displacement from x_ref then (m)
    std::vector<std::uint32_t> start;        ///< n + 1 offsets: particle i's triangles are
    std::vector<int> tris;                   ///<   tris[start[i] .. start[i + 1]), ascending
  };
  long nl_builds = -1;      ///< the neighbour-list build whose particle order the lists follow
  double skin = -1.0;       ///< Model::skin at the build (m)
  std::vector<Vec3> x_ref;  ///< particle positions at the last full build (m)
  std::vector<Mesh> meshes;
  long full_builds = 0;  ///< full rebuilds so far
  long mesh_builds = 0;  ///< rebuilds of single meshes so far
};

/// The mutable part: histories and the load on each mesh at the last force pass.
struct MeshWallState {
  std::unordered_map<std::uint64_t, std::vector<MeshContactHistory>> history;  ///< key: id << 16 | mesh
  std::vector<Vec3> force;                                                     ///< N, on each mesh
  std::vector<Vec3> torque;                                                    ///< N m, about the mesh's moving pivot
  long contacts = 0;     ///< particle–mesh contacts at the last pass
  MeshBroadPhase broad;  ///< candidate triangles per particle and mesh (a cache)
};

/// Particles per chunk of the mesh pass (a constant, never the thread count: it fixes the order in
/// which the chunks' partial loads are added, so the loads are the same bits at any thread count).
inline constexpr std::size_t kMeshChunk = 128;

struct Model;
struct State;

/// Adds the forces of every mesh wall of `model` at the state's time (State::step dt) to the state's
/// force and torque buffers and records each mesh's load in State::mesh_walls.
/// Threads take whole chunks of kMeshChunk particles; a particle's force gets its meshes' contacts
/// in mesh order, each chunk sums its own share of every mesh's load, and the chunk sums are added
/// in chunk order: bit-identical results at any `threads` (>= 1). A contact is sought out to the
/// pair's interaction_gap beyond the surface, so a JKR neck to a mesh holds down to its break
/// overlap as it does to a plane.
void add_mesh_wall_forces(const Model& model, State& s, int threads = 1);

}  // namespace tdk::dem

#pragma once
// The mutable state of a DEM run: particles (structure of arrays), the Verlet neighbour list with
// its per-contact history, the force buffers and the walls' current loads.
//
// Force buffers and determinism: particles are cut into fixed blocks of kBlock consecutive indices
// (a constant, never the thread count). The half neighbour list of a block writes i's and j's
// forces straight into the particle's buffer slot when j lies in the same block, and into a slot of
// the block's own overflow area otherwise (NeighborList::w). One thread owns one block at a time, so
// no two threads write one slot; after the pair pass each particle adds its overflow slots in
// ascending block order. The order of every floating-point addition is thus fixed by the particle
// order alone, and results are bit-identical at any thread count.
#include <cstdint>
#include <vector>

#include "tdk/dem/bonded.hpp"
#include "tdk/dem/contact.hpp"
#include "tdk/dem/mesh_wall.hpp"
#include "tdk/dem/vec3.hpp"

namespace tdk::dem {

/// Particles per force block (see above). Fixed: changing it changes the summation order.
inline constexpr std::uint32_t kBlock = 2048;

/// One particle to create. SI.
struct ParticleInit {
  Vec3 x;               ///< centre (m)
  double radius = 0.0;  ///< m, > 0
  int material = 0;     ///< index into Model::materials
  Vec3 v;               ///< m/s
  Vec3 w;               ///< rad/s
};

struct NeighborList {
  std::vector<std::uint32_t> row;        ///< N + 1 offsets into j/w/shear
  std::vector<std::uint32_t> j;          ///< neighbour index (> i)
  std::vector<std::uint32_t> w;          ///< force-buffer slot that receives j's share
  std::vector<Vec3> shear;               ///< tangential displacement history of each entry (m)
  std::vector<ContactAux> aux;           ///< model history; empty unless a model uses it
  std::vector<std::uint32_t> ovf_begin;  ///< per block: first overflow slot (blocks + 1 entries)
  std::vector<std::uint32_t> ovf_row;    ///< N + 1 offsets into ovf_slot
  std::vector<std::uint32_t> ovf_slot;   ///< overflow slots that add into each particle, block order
  std::vector<std::uint32_t> wall_mask;  ///< per particle: bit k set when wall k may touch it
  std::vector<Vec3> x_build;             ///< positions at the last build (m)
  std::vector<Vec3> wall_disp_build;     ///< wall displacements at the last build (m)
  long builds = 0;                       ///< how many times the list was built
  long build_step = 0;                   ///< State::step of the last build (turning walls' reach)
  Vec3 build_lo, build_hi;               ///< bounds of x_build (m), for turning walls' reach
};

struct State {
  // Particles, in the current (spatially sorted) order.
  std::vector<Vec3> x, v, w;               ///< position (m), velocity (m/s), angular velocity (rad/s)
  std::vector<double> r, m, inv_m, inv_i;  ///< radius (m), mass (kg), 1/m, 1/I (1/(kg m^2))
  std::vector<std::uint16_t> type;         ///< material index
  std::vector<std::uint32_t> id;           ///< creation index (stable through re-sorting)
  // Force and torque buffers: slots [0, N) belong to the particles, the rest are overflow slots.
  std::vector<Vec3> f, t;
  // Wall contacts: tangential history per (particle, wall), index p * walls + k.
  std::vector<Vec3> wall_shear;
  std::vector<ContactAux> wall_aux;           ///< model history per (particle, wall); empty unless used
  std::vector<Vec3> wall_force, wall_torque;  ///< load on each wall (N, N m), about its moving point
  NeighborList nl;
  BondState bonds;           ///< parallel bonds by particle id (bonded.hpp)
  MeshWallState mesh_walls;  ///< triangle-mesh contact history and loads (in checkpoints since format 02)
  long step = 0;             ///< steps taken; time = step * dt
  double r_max = 0.0;        ///< largest radius (m)

  std::size_t size() const { return x.size(); }
};

}  // namespace tdk::dem

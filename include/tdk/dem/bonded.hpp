#pragma once
// Bonded particles in the engine (Potyondy & Cundall 2004): the bond list a State carries, the bond
// materials per material pair a Model carries, held particles (clamped or driven at a constant
// velocity), constant point loads and local damping for quasi-static runs. The bond law itself is
// bonds.hpp; this file steps it inside compute_forces()/advance().
//
// How bonds enter a step (deterministic at any thread count):
//   1. compute_forces() finishes the contact, wall and mesh forces (state.hpp's force blocks);
//   2. add_bonded_forces() advances every intact bond (bond_step, in parallel: each bond writes
//      only its own record), then adds the bond forces into the particles' slots serially in bond
//      list order, then the point loads, then local damping. The order of every addition is fixed
//      by the bond list and the particle order alone.
//   3. advance() puts held particles back on their prescribed path after the drift and the kick.
// Bonds name their particles by id (creation index, state.hpp), which survives the re-sorting of
// every neighbour-list build; the id -> index map is rebuilt when the list build count changes.
//
// Bonded pairs and the ordinary contact: the parallel bond acts *in parallel* with the contact
// model, as Potyondy & Cundall define it (the bond is a second set of springs beside the contact's;
// the contact acts only while the spheres overlap). tdk therefore keeps the ordinary contact force of
// a bonded pair and adds the bond's. Chains are generated touching (spacing 2 r), so the contact
// carries nothing until a bonded pair is pressed together, and takes over alone once the bond
// breaks. (LAMMPS-family codes leave this to `special_bonds`; excluding the pair would need a
// per-entry test in the contact kernel and a list rebuild at every break.)
#include <cstdint>
#include <string>
#include <vector>

#include "tdk/dem/bonds.hpp"
#include "tdk/dem/vec3.hpp"

namespace tdk::dem {

struct Model;
struct State;

/// A bond to create between particles of creation indices i and j (the order of DemSpec::particles).
struct BondInit {
  std::uint32_t i = 0, j = 0;
};

/// A particle on a prescribed path: x(t) = x0 + velocity t, no rotation. The forces on it are the
/// reaction the support supplies (held_forces()).
struct ParticleHold {
  std::string name;      ///< for the time series ("root_first")
  std::uint32_t id = 0;  ///< particle creation index
  Vec3 x0;               ///< position at t = 0 (m)
  Vec3 velocity;         ///< m/s
};

/// A constant force on one particle (N), e.g. a tip load.
struct ParticleLoad {
  std::uint32_t id = 0;
  Vec3 force;
};

/// The bonded part of a Model: immutable during a run.
struct BondedModel {
  std::vector<BondMaterial> materials;  ///< distinct bond materials
  std::vector<int> of_pair;             ///< nm^2 entries: index into `materials`, -1 for none
  std::size_t nm = 0;                   ///< particle materials (Model::materials.size())
  std::vector<ParticleHold> holds;
  std::vector<ParticleLoad> loads;
  /// Local damping alpha (Cundall 1987; Potyondy & Cundall 2004): each particle's unbalanced force
  /// (gravity included) and torque are reduced by alpha |F| per component against its velocity.
  /// 0 (default): off. PFC uses 0.7 for quasi-static problems; it does not change a static answer.
  double local_damping = 0.0;

  /// The bond material of material pair (a, b), or null.
  const BondMaterial* material(int a, int b) const;
};

/// Sets the bond material of material pair (a, b) and (b, a); `nm` = number of particle materials.
void set_bond_material(BondedModel& bm, std::size_t nm, int a, int b, const BondMaterial& mat);

/// The bonded part of a State.
struct BondState {
  std::vector<Bond> list;  ///< in creation order; Bond::i, Bond::j are particle ids
  long broken = 0;         ///< bonds broken so far
  // Scratch, rebuilt on demand (not checkpointed: a function of the state).
  std::vector<std::uint32_t> at;  ///< id -> current particle index
  long at_builds = -1;            ///< neighbour-list build the map belongs to
  std::vector<BondForces> out;    ///< this step's force of each bond
};

/// Creates the bonds and puts held particles on their path. Called by make_state before the first
/// list build (ids equal indices then). Every bonded pair's materials must have a bond material and
/// every index must exist (TDK_ASSERT: the study parser reports these as input errors).
void init_bonded(const Model& model, State& s, const std::vector<BondInit>& bonds);

/// Adds bond forces, point loads and local damping to s.f/s.t (see the head comment).
void add_bonded_forces(const Model& model, State& s, int threads);

/// Puts held particles at x0 + v t with velocity v and no spin (t = s.step dt).
void hold_particles(const Model& model, State& s);

/// The id -> index map of the current particle order.
const std::vector<std::uint32_t>& index_of_ids(State& s);

/// Force (N) the rest of the system exerts on each held particle at the last force pass, in the
/// order of BondedModel::holds.
std::vector<Vec3> held_forces(const Model& model, const State& s);

/// One bond for output, at the current state (elastic loads; dashpots left out).
struct BondRecord {
  std::uint32_t i = 0, j = 0;  ///< current particle indices
  Vec3 force;                  ///< elastic force of the bond on i (N)
  double axial_force = 0.0;    ///< N, > 0 in tension
  double sigma = 0.0;          ///< tensile stress of the breakage test (Pa)
  double tau = 0.0;            ///< shear stress of the breakage test (Pa)
  bool broken = false;
  int broke_by = 0;  ///< 1 tension, 2 shear
};
std::vector<BondRecord> bond_records(const Model& model, const State& s);

/// Shortest oscillation time sqrt(m*/K) (s) over every bond's normal, shear, bending and twisting
/// springs (the bending spring with the shear spring's lever arm), for the time-step check: velocity
/// Verlet needs dt well below it (a chain is stable below 1.4 of it, a bonded lattice below ~0.8).
/// Infinite without bonds. `bonds` as for init_bonded, radii (m) and masses (kg) by creation index.
double bond_oscillation_time(const Model& model, const std::vector<BondInit>& bonds, const std::vector<Vec3>& x,
                             const std::vector<double>& r, const std::vector<double>& m,
                             const std::vector<int>& material);

}  // namespace tdk::dem

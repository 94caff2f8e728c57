#pragma once
// The DEM engine: create a state, step it with velocity Verlet, measure it, save and restore it.
// Free functions of (const Model&, State&), no printing, no files except the checkpoint functions.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "tdk/dem/model.hpp"
#include "tdk/dem/state.hpp"

namespace tdk::dem {

/// Creates the state: masses and inertias from the materials, first neighbour list, forces at t = 0.
/// Bonds (by index into `particles`) are created at the initial distances (bonded.hpp).
/// Throws InputError-free: the caller validates; here TDK_ASSERT guards preconditions.
State make_state(const Model& model, const std::vector<ParticleInit>& particles, int threads = 1,
                 const std::vector<BondInit>& bonds = {});

/// Advances `steps` steps of velocity Verlet (kick, drift, [rebuild], forces, kick).
/// Returns false (and stops) as soon as a position or velocity is not finite.
bool advance(const Model& model, State& s, long steps, int threads = 1);

/// Builds the neighbour list (re-sorting particles by cell first). Called by make_state/advance.
void rebuild(const Model& model, State& s);
/// Computes forces, torques and wall loads at the current positions and velocities.
void compute_forces(const Model& model, State& s, int threads = 1);

/// Energies (J) and contact counts of the current state.
struct Measures {
  double kinetic = 0.0;     ///< translational, sum m v^2 / 2
  double rotational = 0.0;  ///< sum I w^2 / 2
  double potential = 0.0;   ///< gravitational, -sum m g.x
  double elastic = 0.0;     ///< stored in the normal springs of touching contacts
  double total() const { return kinetic + rotational + potential + elastic; }
  long particle_contacts = 0;  ///< touching particle pairs
  long wall_contacts = 0;      ///< touching particle-wall pairs
  long list_entries = 0;       ///< neighbour-list entries (half list)
};
Measures measure(const Model& model, const State& s);

/// Particle-particle contacts for output (force chains), in the current order.
struct ContactRecord {
  std::uint32_t i, j;  ///< particle indices
  Vec3 force;          ///< force on i (N)
};
std::vector<ContactRecord> contact_list(const Model& model, const State& s);

/// FNV-1a 64 over the bytes of x, v and w in creation (id) order, then of each bond's stored shear
/// force, twisting and bending moments and broken flag in creation order.
std::uint64_t state_hash(const State& s);

/// Bytes held per particle by the state and the neighbour list (including contact history).
double bytes_per_particle(const State& s);

/// Time-step checks: dt against the Rayleigh time of the smallest particle, and the number of
/// steps in a Hertz collision at `impact_speed` (m/s).
struct TimeStepCheck {
  double rayleigh_s = 0.0;  ///< smallest Rayleigh time (s)
  double fraction = 0.0;    ///< dt / rayleigh_s
  double hertz_s = 0.0;     ///< shortest Hertz collision time among particle pairs at impact_speed (s)
  double steps_per_collision = 0.0;
};
TimeStepCheck check_time_step(const Model& model, const State& s, double impact_speed);

/// Checkpoints: every part of the state (binary, little-endian host layout), so that a restored run
/// continues bit-identically. Layout: "TDKDEM03", `tag` (u64: what a state must match to continue a
/// study, e.g. checkpoint_tag()), the payload, and FNV-1a 64 of every byte before it (u64).
/// Loading checks the magic, the version, the checksum, the tag, and every index and count inside
/// against `model`, and throws RuntimeError naming the file (`name`) and what is wrong: a damaged file
/// is refused as corrupt, never used. save_checkpoint writes atomically.
std::string encode_checkpoint(const State& s, std::uint64_t tag);
State decode_checkpoint(std::string_view bytes, std::uint64_t tag, const Model& model, const std::string& name);
void save_checkpoint(const std::filesystem::path& file, const State& s, std::uint64_t tag);
State load_checkpoint(const std::filesystem::path& file, std::uint64_t tag, const Model& model);

}  // namespace tdk::dem

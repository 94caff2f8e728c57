#pragma once
// The `[dem]` section of a study file, read into a typed, validated DemSpec (SI inside). Every DEM
// key is parsed in src/dem/spec.cpp; contact-model keys in its `parse_pair_models()` alone.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tdk/dem/model.hpp"
#include "tdk/dem/state.hpp"
#include "tdk/io/study.hpp"

namespace tdk::dem {

struct DemSpec {
  Model model;
  std::vector<ParticleInit> particles;
  std::vector<BondInit> bonds;         ///< bonds by index into `particles`
  double duration = 0.1;               ///< simulated time (s)
  double output_interval = 0.01;       ///< between VTP frames (s); 0: first and last only
  double record_interval = 1e-3;       ///< between time-series rows (s)
  long checkpoint_every = 0;           ///< steps between checkpoints (0: at the end and on interrupt only)
  bool write_contacts = true;          ///< contact (force-chain) .vtp beside each frame
  bool vtk_binary = false;             ///< frames as binary appended VTP (about a third of the ASCII size)
  bool vtk_unstructured = false;       ///< frames as .vtu (UnstructuredGrid, ASCII): what meshio reads
  bool allow_large_time_step = false;  ///< run even when dt exceeds the Rayleigh time
  double impact_speed = 1.0;           ///< speed for the Hertz collision-time check (m/s)
  std::uint64_t seed = 1;              ///< for lattice jitter
};

/// Reads a material pair's contact-model keys from `s` into `p` (normal, rolling, damping,
/// conventions, restitution, friction, rolling_friction and each law's own keys). `defaults`, when
/// given, supplies the laws and values of absent keys (restitution then is optional).
void parse_pair_models(io::Section& s, PairParams& p, const PairParams* defaults = nullptr);

/// Reads `[dem]` from `root`; problems are recorded in the study (call Study::finish() after).
/// Relative file names (particle CSV) resolve against `base_dir`.
DemSpec parse_dem_spec(io::Section root, const std::filesystem::path& base_dir, std::uint64_t seed);

/// What a checkpoint must match to continue this study (particle count and radii, time step, skin,
/// materials, walls, bonds, holds, meshes): FNV-1a 64 of their text. The duration and the output
/// schedule are not in it, so a restart may run longer or write differently.
std::uint64_t checkpoint_tag(const DemSpec& spec);

/// Checks that need the whole spec (grid size, time step); records problems on `root`'s keys.
/// Returns warnings (dt above 20 % of the Rayleigh time, few steps per collision).
std::vector<std::string> validate_dem_spec(const DemSpec& spec, io::Section root);

}  // namespace tdk::dem

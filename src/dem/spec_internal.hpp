#pragma once
// Pieces of the [dem] parser shared by spec.cpp and bond_spec.cpp (private to src/dem).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tdk/dem/spec.hpp"

namespace tdk::dem {

/// Index of material `name`, or -1 with a problem on `key` that lists the known materials.
int material_index(io::Section& sec, const std::string& key, const std::string& name,
                   const std::map<std::string, int>& by_name);

/// Bonds: `[[dem.bond_pair]]` (bond materials), `[[dem.chain]]` (roots and fibres: particles,
/// bonds, held ends, tip loads), `[[dem.bonds]]` (touching pairs or a CSV) and `local_damping`.
/// Appends chain particles to d.particles and fills d.bonds and d.model.bonded; checks the time step
/// against the bonds' oscillation time.
void parse_bonded(io::Section& dem, const std::map<std::string, int>& mats, const std::filesystem::path& base,
                  DemSpec& d);

/// Bonds: dt against the bonds' shortest oscillation time: an input error on `time_step_s` above
/// 80 % of it (unless allow_large_time_step), a warning above 30 %.
void check_bond_time_step(const DemSpec& d, io::Section& dem, std::vector<std::string>& warnings);

}  // namespace tdk::dem

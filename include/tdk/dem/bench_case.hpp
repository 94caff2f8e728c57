#pragma once
// The peer benchmark of ../shared/bench/README.md as a Model and its particles: 20,000 settled
// spheres (radius 0.6 mm) in a closed 40 x 40 x 60 mm box, Hertz–Mindlin with history and CDT
// rolling friction, dt = 1e-6 s, skin 0.3 mm. Shared by `tdk dem bench`, bench/dem_benchmark.cpp
// and the tests, so all three time the same thing.
#include <filesystem>
#include <vector>

#include "tdk/dem/model.hpp"
#include "tdk/dem/state.hpp"

namespace tdk::dem {

/// Reads spheres from CSV with columns x_m, y_m, z_m, radius_m (others ignored), all of `material`.
/// Throws InputError naming the file, row and column of a bad cell.
std::vector<ParticleInit> read_particle_csv(const std::filesystem::path& file, int material = 0);

struct BenchCase {
  Model model;
  std::vector<ParticleInit> particles;
};

/// The peer case built around `particles` (normally the bed of shared/bench/settled_bed_20k.csv,
/// whose path the caller resolves: the engine reads no file it is not given).
/// `tiles` > 1 lays tiles x tiles copies of the bed side by side in x and y (the box widened to
/// tiles x 40 mm on each side): 7 tiles of the 20,000-sphere bed give 980,000 spheres.
BenchCase peer_bench_case(std::vector<ParticleInit> particles, int tiles = 1);

}  // namespace tdk::dem

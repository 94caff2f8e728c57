// The peer benchmark case (../shared/bench/README.md) and the particle CSV reader it uses.
#include "tdk/dem/bench_case.hpp"

#include "tdk/core/error.hpp"
#include "tdk/io/csv.hpp"

namespace tdk::dem {

std::vector<ParticleInit> read_particle_csv(const std::filesystem::path& file, int material) {
  const io::CsvData d = io::read_csv(file);
  const auto x = d.numbers("x_m"), y = d.numbers("y_m"), z = d.numbers("z_m"), r = d.numbers("radius_m");
  std::vector<ParticleInit> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!(r[k] > 0.0))
      throw InputError(Problem{d.file, d.line_of_row[k], 0, "radius_m",
                               "radius must be > 0", "every sphere needs a positive radius in metres"});
    out[k].x = {x[k], y[k], z[k]};
    out[k].radius = r[k];
    out[k].material = material;
  }
  return out;
}

BenchCase peer_bench_case(std::vector<ParticleInit> particles, int tiles) {
  TDK_ASSERT(tiles >= 1);
  BenchCase c;
  Model& m = c.model;
  m.materials = {Material{"bed", 1500.0, 5e6, 0.3}};
  PairParams p;
  p.normal = NormalModel::kHertz;
  p.rolling = RollingModel::kCdt;
  p.restitution = 0.3;
  p.friction = 0.5;
  p.rolling_friction = 0.1;
  p.e_star = effective_modulus(m.materials[0], m.materials[0]);
  p.g_star = effective_shear_modulus(m.materials[0], m.materials[0]);
  m.pairs = {p};
  m.gravity = {0.0, 0.0, -9.81};
  m.dt = 1e-6;
  m.skin = 3e-4;
  m.domain_lo = {-0.02, -0.02, 0.0};
  m.domain_hi = {0.02, 0.02, 0.06};
  // Tiles: copies of the bed side by side in x and y, the box widened to hold them (a copy's
  // spheres against a side wall meet the next copy's with about twice their small wall overlap).
  const double side = m.domain_hi.x - m.domain_lo.x;
  if (tiles > 1) {
    std::vector<ParticleInit> all;
    all.reserve(particles.size() * static_cast<std::size_t>(tiles) * static_cast<std::size_t>(tiles));
    for (int ty = 0; ty < tiles; ++ty)
      for (int tx = 0; tx < tiles; ++tx)
        for (ParticleInit p : particles) {
          p.x.x += side * tx;
          p.x.y += side * ty;
          all.push_back(p);
        }
    particles = std::move(all);
    m.domain_hi.x += side * (tiles - 1);
    m.domain_hi.y += side * (tiles - 1);
  }
  // Six walls of the box, normals pointing in.
  const Vec3 lo = m.domain_lo, hi = m.domain_hi;
  m.walls = {{"x_min", lo, {1, 0, 0}, 0, {}}, {"x_max", hi, {-1, 0, 0}, 0, {}},
             {"y_min", lo, {0, 1, 0}, 0, {}}, {"y_max", hi, {0, -1, 0}, 0, {}},
             {"floor", lo, {0, 0, 1}, 0, {}}, {"lid", hi, {0, 0, -1}, 0, {}}};
  finalize_model(m);
  c.particles = std::move(particles);
  return c;
}

}  // namespace tdk::dem

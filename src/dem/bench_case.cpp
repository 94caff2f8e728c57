// The peer benchmark case (../shared/bench/README.md) and the particle CSV reader it uses.
#include "tdk/dem/bench_case.hpp"

#include "tdk/core/error.hpp"
#include "tdk/io/csv.hpp"

namespace tdk::dem {

std::vector<ParticleInit> read_particle_csv(const std::filesystem::path& file, int material) {
  // Streamed twice: once to count the rows, once to fill a vector of exactly that size, so the
  // reader holds no more than the particles themselves and one row of text.
  std::size_t rows = 0;
  for (io::CsvReader count(file); count.next();) ++rows;
  io::CsvReader d(file);
  const std::size_t cx = d.column("x_m"), cy = d.column("y_m"), cz = d.column("z_m"), cr = d.column("radius_m");
  std::vector<ParticleInit> out;
  out.reserve(rows);
  while (d.next()) {
    ParticleInit p;
    p.x = {d.number(cx), d.number(cy), d.number(cz)};
    p.radius = d.number(cr);
    p.material = material;
    if (!(p.radius > 0.0))
      throw InputError(Problem{d.file(), d.line(), static_cast<int>(cr) + 1, "radius_m", "radius must be > 0",
                               "every sphere needs a positive radius in metres"});
    out.push_back(p);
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

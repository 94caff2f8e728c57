// The peer benchmark case (read from examples/dem_peer_bed.toml), its tiling, and the particle CSV reader.
#include "tdk/dem/bench_case.hpp"

#include "tdk/core/error.hpp"
#include "tdk/dem/spec.hpp"
#include "tdk/io/csv.hpp"
#include "tdk/io/study.hpp"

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

BenchCase load_bench_case(const std::filesystem::path& study, std::uint64_t seed) {
  io::Study st = io::Study::load(study);
  DemSpec spec = parse_dem_spec(st.root(), st.base_dir(), seed);
  validate_dem_spec(spec, st.root());
  st.finish();
  return BenchCase{std::move(spec.model), std::move(spec.particles)};
}

BenchCase tile_bench_case(BenchCase c, int tiles) {
  TDK_ASSERT(tiles >= 1);
  if (tiles == 1) return c;
  Model& m = c.model;
  // Copies of the bed side by side in x and y, the box widened to hold them (a copy's spheres
  // against a side wall meet the next copy's with about twice their small wall overlap).
  const double side_x = m.domain_hi.x - m.domain_lo.x, side_y = m.domain_hi.y - m.domain_lo.y;
  std::vector<ParticleInit> all;
  all.reserve(c.particles.size() * static_cast<std::size_t>(tiles) * static_cast<std::size_t>(tiles));
  for (int ty = 0; ty < tiles; ++ty)
    for (int tx = 0; tx < tiles; ++tx)
      for (ParticleInit p : c.particles) {
        p.x.x += side_x * tx;
        p.x.y += side_y * ty;
        all.push_back(p);
      }
  c.particles = std::move(all);
  const Vec3 grow{side_x * (tiles - 1), side_y * (tiles - 1), 0.0};
  for (PlaneWall& w : m.walls) {  // the walls facing -x or -y stand on the far faces: they move out
    if (w.normal.x < 0.0) w.point.x += grow.x;
    if (w.normal.y < 0.0) w.point.y += grow.y;
  }
  m.domain_hi.x += grow.x;
  m.domain_hi.y += grow.y;
  finalize_model(m);
  return c;
}

}  // namespace tdk::dem

// Particle insertion: random sequential addition, lattices, size distributions (see insertion.hpp).
#include "tdk/dem/insertion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"

namespace tdk::dem {

namespace {
using tdk::units::kPi;
double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// A dense cell grid over the region's bounds (cell = 2 r_max) holding placed sphere indices.
class PlacedGrid {
 public:
  PlacedGrid(const Vec3& lo, const Vec3& hi, double cell) : lo_(lo), cell_(cell) {
    const double ext[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
    for (int d = 0; d < 3; ++d) n_[d] = std::max(1, static_cast<int>(std::ceil(ext[d] / cell_)));
    // Keep the grid under ~16 M cells; coarser cells only cost more candidates per query.
    while (static_cast<double>(n_[0]) * n_[1] * n_[2] > 1.6e7) {
      cell_ *= 1.5;
      for (int d = 0; d < 3; ++d) n_[d] = std::max(1, static_cast<int>(std::ceil(ext[d] / cell_)));
    }
    cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
  }
  bool overlaps(const Vec3& x, double r, const std::vector<ParticleInit>& placed) const {
    int c[3];
    cell_of(x, c);
    for (int k = std::max(0, c[2] - 1); k <= std::min(n_[2] - 1, c[2] + 1); ++k)
      for (int j = std::max(0, c[1] - 1); j <= std::min(n_[1] - 1, c[1] + 1); ++j)
        for (int i = std::max(0, c[0] - 1); i <= std::min(n_[0] - 1, c[0] + 1); ++i)
          for (int p : cells_[index(i, j, k)]) {
            const double s = r + placed[p].radius;
            if (norm2(placed[p].x - x) < s * s) return true;
          }
    return false;
  }
  void add(const Vec3& x, int id) {
    int c[3];
    cell_of(x, c);
    cells_[index(c[0], c[1], c[2])].push_back(id);
  }

 private:
  void cell_of(const Vec3& x, int c[3]) const {
    const double p[3] = {x.x - lo_.x, x.y - lo_.y, x.z - lo_.z};
    for (int d = 0; d < 3; ++d) c[d] = std::clamp(static_cast<int>(std::floor(p[d] / cell_)), 0, n_[d] - 1);
  }
  std::size_t index(int i, int j, int k) const { return (static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i; }
  Vec3 lo_;
  double cell_;
  int n_[3];
  std::vector<std::vector<int>> cells_;
};

// Topology and index of a mesh region, with the closedness check.
struct MeshAux {
  std::optional<MeshTopology> topo;
  std::optional<MeshIndex> index;
};
MeshAux prepare_mesh(const Region& region, double cell) {
  MeshAux a;
  if (region.kind != Region::Kind::kMesh) return a;
  if (region.mesh == nullptr) throw InputError(Problem{"", 0, 0, "region", "a mesh region needs a mesh", ""});
  a.topo = build_topology(*region.mesh);
  require_closed(*region.mesh, *a.topo, "region");
  a.index.emplace(*region.mesh, cell);
  return a;
}
}  // namespace

// ----------------------------------------------------------------------------------------------
// Distributions

std::vector<std::string> SizeDistribution::validate() const {
  std::vector<std::string> out;
  using K = Kind;
  if (kind == K::kConstant && !(radius > 0.0)) out.push_back(fmt::format("radius {} m must be > 0", radius));
  if (kind == K::kUniform || kind == K::kNormal || kind == K::kLognormal) {
    if (!(min > 0.0)) out.push_back(fmt::format("min {} m must be > 0", min));
    if (!(max >= min)) out.push_back(fmt::format("max {} m must be >= min {} m", max, min));
  }
  if ((kind == K::kNormal || kind == K::kLognormal) && !(sd > 0.0)) out.push_back(fmt::format("sd {} must be > 0", sd));
  if (kind == K::kNormal && !(radius > 0.0)) out.push_back(fmt::format("mean {} m must be > 0", radius));
  if (kind == K::kLognormal && !(radius > 0.0)) out.push_back(fmt::format("median {} m must be > 0", radius));
  if (kind == K::kDiscrete) {
    if (radii.empty() || radii.size() != weights.size())
      out.push_back(fmt::format("{} radii and {} weights: give one weight per radius", radii.size(), weights.size()));
    for (double r : radii)
      if (!(r > 0.0)) out.push_back(fmt::format("radius {} m must be > 0", r));
    double sum = 0.0;
    for (double w : weights) {
      if (!(w >= 0.0)) out.push_back(fmt::format("weight {} must be >= 0", w));
      sum += w;
    }
    if (!(sum > 0.0)) out.push_back("the weights add up to 0");
  }
  return out;
}

double SizeDistribution::largest() const {
  switch (kind) {
    case Kind::kConstant: return radius;
    case Kind::kDiscrete: return radii.empty() ? 0.0 : *std::max_element(radii.begin(), radii.end());
    default: return max;
  }
}

double InsertionRng::normal() {
  // Box–Muller, both variates used in turn.
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double m = std::sqrt(-2.0 * std::log(u1));
  spare_ = m * std::sin(2.0 * kPi * u2);
  has_spare_ = true;
  return m * std::cos(2.0 * kPi * u2);
}

int InsertionRng::pick(const std::vector<double>& w) {
  double sum = 0.0;
  for (double x : w) sum += x;
  double u = uniform() * sum;
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (u < w[k]) return static_cast<int>(k);
    u -= w[k];
  }
  return static_cast<int>(w.size()) - 1;
}

double InsertionRng::radius(const SizeDistribution& d) {
  using K = SizeDistribution::Kind;
  switch (d.kind) {
    case K::kConstant: return d.radius;
    case K::kUniform: return d.min + (d.max - d.min) * uniform();
    case K::kNormal:
    case K::kLognormal:
      // Truncation by rejection; validate() guarantees min <= max, and a window that holds almost no
      // probability falls back to a uniform draw in it after many tries rather than looping forever.
      for (int k = 0; k < 10000; ++k) {
        const double z = normal();
        const double r = d.kind == K::kNormal ? d.radius + d.sd * z : d.radius * std::exp(d.sd * z);
        if (r >= d.min && r <= d.max) return r;
      }
      return d.min + (d.max - d.min) * uniform();
    case K::kDiscrete: return d.radii[pick(d.weights)];
  }
  return d.radius;
}

// ----------------------------------------------------------------------------------------------
// Regions

double Region::volume() const {
  switch (kind) {
    case Kind::kBox: return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    case Kind::kCylinder: return kPi * radius * radius * height;
    case Kind::kMesh: return mesh ? std::abs(mesh_volume(*mesh)) : 0.0;
  }
  return 0.0;
}

void Region::bounds(Vec3& l, Vec3& h) const {
  switch (kind) {
    case Kind::kBox:
      l = lo;
      h = hi;
      return;
    case Kind::kCylinder: {
      // Bounds of a disc of radius R normal to a: R sqrt(1 - a_d^2) along each axis d.
      const Vec3 top = base + height * axis;
      const double ex = radius * std::sqrt(std::max(0.0, 1.0 - axis.x * axis.x));
      const double ey = radius * std::sqrt(std::max(0.0, 1.0 - axis.y * axis.y));
      const double ez = radius * std::sqrt(std::max(0.0, 1.0 - axis.z * axis.z));
      l = {std::min(base.x, top.x) - ex, std::min(base.y, top.y) - ey, std::min(base.z, top.z) - ez};
      h = {std::max(base.x, top.x) + ex, std::max(base.y, top.y) + ey, std::max(base.z, top.z) + ez};
      return;
    }
    case Kind::kMesh: {
      Eigen::Vector3d a, b;
      mesh_bounds(*mesh, a, b);
      l = {a.x(), a.y(), a.z()};
      h = {b.x(), b.y(), b.z()};
      return;
    }
  }
}

bool sphere_inside(const Region& g, const Vec3& x, double r, const MeshTopology* topo, const MeshIndex* index) {
  switch (g.kind) {
    case Region::Kind::kBox:
      return x.x - r >= g.lo.x && x.x + r <= g.hi.x && x.y - r >= g.lo.y && x.y + r <= g.hi.y && x.z - r >= g.lo.z &&
             x.z + r <= g.hi.z;
    case Region::Kind::kCylinder: {
      const Vec3 d = x - g.base;
      const double s = dot(d, g.axis);
      if (s - r < 0.0 || s + r > g.height) return false;
      const double radial = norm(d - s * g.axis);
      return radial + r <= g.radius;
    }
    case Region::Kind::kMesh: {
      // Clear of the surface (no triangle within r), then the centre inside by winding number.
      std::vector<MeshContact> hits;
      std::vector<int> scratch;
      sphere_mesh_contacts(*g.mesh, *topo, *index, to_eigen(x), r, hits, scratch);
      return hits.empty() && inside(*g.mesh, to_eigen(x));
    }
  }
  return false;
}

// ----------------------------------------------------------------------------------------------
// Fills

FillResult random_fill(const FillSpec& spec) {
  FillResult res;
  InsertionRng rng(spec.seed);
  const Region& g = spec.region;
  const double vol = g.volume();

  // Radii (and materials) first, so the target is fixed before any placement.
  std::vector<std::pair<double, int>> pending;
  if (spec.count > 0) {
    for (long k = 0; k < spec.count; ++k) {
      const double r = rng.radius(spec.sizes);
      pending.emplace_back(r, spec.mix.materials[rng.pick(spec.mix.fractions)]);
    }
  } else {
    double solid = 0.0;
    while (solid < spec.solid_fraction * vol) {
      const double r = rng.radius(spec.sizes);
      pending.emplace_back(r, spec.mix.materials[rng.pick(spec.mix.fractions)]);
      solid += sphere_volume(r);
    }
  }
  std::stable_sort(pending.begin(), pending.end(), [](const auto& a, const auto& b) { return a.first > b.first; });

  const double rmax = pending.empty() ? 0.0 : pending.front().first;
  MeshAux aux = prepare_mesh(g, 2.0 * rmax);
  Vec3 lo, hi;
  g.bounds(lo, hi);
  PlacedGrid grid(lo, hi, std::max(2.0 * rmax, 1e-12));
  double placed_volume = 0.0;
  res.particles.reserve(pending.size());

  // Random sequential addition: uniform positions in the bounds shrunk by r.
  for (const auto& [r, mat] : pending) {
    bool ok = false;
    for (int a = 0; a < spec.attempts_per_particle && !ok; ++a) {
      ++res.attempts;
      const Vec3 x{lo.x + r + (hi.x - lo.x - 2 * r) * rng.uniform(), lo.y + r + (hi.y - lo.y - 2 * r) * rng.uniform(),
                   lo.z + r + (hi.z - lo.z - 2 * r) * rng.uniform()};
      if (grid.overlaps(x, r, res.particles)) continue;
      if (!sphere_inside(g, x, r, aux.topo ? &*aux.topo : nullptr, aux.index ? &*aux.index : nullptr)) continue;
      ParticleInit p;
      p.x = x;
      p.radius = r;
      p.material = mat;
      p.v = spec.velocity;
      grid.add(x, static_cast<int>(res.particles.size()));
      res.particles.push_back(p);
      placed_volume += sphere_volume(r);
      ok = true;
    }
    if (!ok) {
      res.message = fmt::format(
          "placed {} of {} particles (solid fraction {:.3f}): no free position found in {} tries; random "
          "sequential addition jams near 0.38 — fill to less and let the bed settle, or enlarge the region",
          res.particles.size(), pending.size(), placed_volume / vol, spec.attempts_per_particle);
      break;
    }
  }
  res.solid_fraction = vol > 0.0 ? placed_volume / vol : 0.0;
  res.reached = res.message.empty();
  return res;
}

FillResult lattice_fill(const Region& g, Lattice lattice, double gap, const SizeDistribution& sizes,
                        const MaterialMix& mix, std::uint64_t seed, long max_count) {
  FillResult res;
  InsertionRng rng(seed);
  const double rmax = sizes.largest();
  const double a = 2.0 * rmax * (1.0 + gap);  // nearest-neighbour distance
  MeshAux aux = prepare_mesh(g, 2.0 * rmax);
  Vec3 lo, hi;
  g.bounds(lo, hi);
  // Basis: cubic, or the four-point FCC cell of side a sqrt(2) (nearest neighbours a apart).
  std::vector<Vec3> basis{{0, 0, 0}};
  double side = a;
  if (lattice == Lattice::kFcc) {
    side = a * std::sqrt(2.0);
    basis = {{0, 0, 0}, {0.5 * side, 0.5 * side, 0}, {0.5 * side, 0, 0.5 * side}, {0, 0.5 * side, 0.5 * side}};
  }
  const Vec3 o = lo + Vec3{rmax, rmax, rmax};
  const int nx = static_cast<int>(std::floor((hi.x - lo.x) / side)) + 1;
  const int ny = static_cast<int>(std::floor((hi.y - lo.y) / side)) + 1;
  const int nz = static_cast<int>(std::floor((hi.z - lo.z) / side)) + 1;
  std::vector<Vec3> points;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const Vec3& b : basis) points.push_back(o + Vec3{i * side, j * side, k * side} + b);
  // Lexicographic order (x fastest within z-then-y) fixed whatever the basis.
  std::sort(points.begin(), points.end(), [](const Vec3& p, const Vec3& q) {
    if (p.z != q.z) return p.z < q.z;
    if (p.y != q.y) return p.y < q.y;
    return p.x < q.x;
  });
  double placed_volume = 0.0;
  for (const Vec3& x : points) {
    if (max_count > 0 && static_cast<long>(res.particles.size()) >= max_count) break;
    // A relative 1e-9 slack keeps the sphere that touches the far wall exactly (rounding of i * side).
    if (!sphere_inside(g, x, rmax * (1.0 - 1e-9), aux.topo ? &*aux.topo : nullptr, aux.index ? &*aux.index : nullptr))
      continue;
    ParticleInit p;
    p.x = x;
    p.radius = rng.radius(sizes);
    p.material = mix.materials[rng.pick(mix.fractions)];
    res.particles.push_back(p);
    placed_volume += sphere_volume(p.radius);
  }
  const double vol = g.volume();
  res.solid_fraction = vol > 0.0 ? placed_volume / vol : 0.0;
  res.reached = max_count <= 0 || static_cast<long>(res.particles.size()) >= max_count;
  if (!res.reached)
    res.message =
        fmt::format("the lattice holds {} particles in the region, {} were asked for", res.particles.size(), max_count);
  return res;
}

}  // namespace tdk::dem

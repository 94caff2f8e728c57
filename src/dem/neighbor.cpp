// Neighbour search: a uniform cell grid over the model's domain, particles re-sorted into cell
// order for locality, a half Verlet list with skin, the force-block overflow slots (state.hpp) and
// the remapping of every contact history onto the new list.
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "tdk/core/error.hpp"
#include "tdk/dem/engine.hpp"

namespace tdk::dem {
namespace {

struct Grid {
  Vec3 lo;
  double inv_h = 0.0;
  int nx = 1, ny = 1, nz = 1;

  // Clamped in floating point before the conversion, so a particle far outside the box (or a NaN)
  // lands in a face cell instead of overflowing the int.
  int clampi(double u, int n) const {
    if (!(u >= 0.0)) return 0;
    return static_cast<int>(std::min(std::floor(u), static_cast<double>(n - 1)));
  }
  std::array<int, 3> cell3(const Vec3& p) const {
    return {clampi((p.x - lo.x) * inv_h, nx), clampi((p.y - lo.y) * inv_h, ny), clampi((p.z - lo.z) * inv_h, nz)};
  }
  // Cell order: columns of kBrick x kBrick cells (x, y) one after another, each column layer by
  // layer (z, then y, then x). A force block and the neighbours it reads then lie within a few
  // hundred kB, whatever the bed's width; a grid no wider than kBrick is plain z-y-x order.
  static constexpr int kBrick = 32;
  std::uint32_t index(int ix, int iy, int iz) const {
    const int bx = ix / kBrick, by = iy / kBrick;
    const long wx = std::min(kBrick, nx - bx * kBrick), wy = std::min(kBrick, ny - by * kBrick);
    const long before = static_cast<long>(by) * kBrick * nx * nz + static_cast<long>(bx) * kBrick * wy * nz;
    return static_cast<std::uint32_t>(before + (iz * wy + (iy - by * kBrick)) * wx + (ix - bx * kBrick));
  }
};

Grid make_grid(const Model& model, double cutoff) {
  Grid g;
  g.lo = model.domain_lo;
  const Vec3 ext = model.domain_hi - model.domain_lo;
  // Cells no smaller than the largest cut-off distance; capped in number (clamping keeps the
  // search correct for particles outside the domain, only slower).
  double h = cutoff;
  const auto count = [&](double e) { return std::max(1, static_cast<int>(std::floor(e / h))); };
  while (static_cast<double>(count(ext.x)) * count(ext.y) * count(ext.z) > 3.2e7) h *= 1.26;
  g.nx = count(ext.x);
  g.ny = count(ext.y);
  g.nz = count(ext.z);
  // Stretch cells to tile the domain exactly: h' = ext / n >= h.
  g.inv_h = std::min({g.nx / ext.x, g.ny / ext.y, g.nz / ext.z});
  return g;
}

// In place (the result is copied back, not swapped in): the particle arrays keep their buffers for
// the life of the state, so views over them (the Python package's NumPy arrays) stay valid.
template <class T>
void permute(std::vector<T>& a, const std::vector<std::uint32_t>& perm) {
  std::vector<T> b(perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k) b[k] = a[perm[k]];
  std::copy(b.begin(), b.end(), a.begin());
}

// Old list entry for the pair (oi, oj) of old indices; sign -1 when stored from the other side.
struct Found {
  long k = -1;
  double sign = 1.0;
};
Found find_old(const NeighborList& nl, std::uint32_t oi, std::uint32_t oj) {
  const auto lo = oi < oj ? oi : oj, hi = oi < oj ? oj : oi;
  if (nl.row.size() <= lo + 1u) return {};
  for (std::uint32_t k = nl.row[lo]; k < nl.row[lo + 1]; ++k)
    if (nl.j[k] == hi) return {static_cast<long>(k), oi < oj ? 1.0 : -1.0};
  return {};
}

}  // namespace

void rebuild(const Model& model, State& s) {
  const std::size_t n = s.size();
  const std::size_t nw = model.walls.size();
  const double cutoff = 2.0 * s.r_max + model.skin + model.max_gap;
  const Grid g = make_grid(model, cutoff);
  const double t_now = static_cast<double>(s.step) * model.dt;

  // --- Sort particles by cell (counting sort, stable: deterministic) ---
  const std::size_t ncell = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
  std::vector<std::uint32_t> cell(n);
  std::vector<std::uint32_t> start(ncell + 1, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const auto c = g.cell3(s.x[p]);
    cell[p] = g.index(c[0], c[1], c[2]);
    ++start[cell[p] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> perm(n);  // new index -> old index
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t p = 0; p < n; ++p) perm[fill[cell[p]]++] = static_cast<std::uint32_t>(p);
  }
  permute(s.x, perm);
  permute(s.v, perm);
  permute(s.w, perm);
  permute(s.r, perm);
  permute(s.m, perm);
  permute(s.inv_m, perm);
  permute(s.inv_i, perm);
  permute(s.type, perm);
  permute(s.id, perm);
  if (nw > 0) {
    std::vector<Vec3> ws(n * nw);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t q = 0; q < nw; ++q) ws[k * nw + q] = s.wall_shear[perm[k] * nw + q];
    s.wall_shear.swap(ws);
    if (!s.wall_aux.empty()) {
      std::vector<ContactAux> wa(n * nw);
      for (std::size_t k = 0; k < n; ++k)
        for (std::size_t q = 0; q < nw; ++q) wa[k * nw + q] = s.wall_aux[perm[k] * nw + q];
      s.wall_aux.swap(wa);
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const auto c = g.cell3(s.x[k]);
    cell[k] = g.index(c[0], c[1], c[2]);
  }

  // --- Half Verlet list: j > i within r_i + r_j + skin (+ model gap) ---
  NeighborList nl;
  nl.row.assign(n + 1, 0);
  nl.j.reserve(n * 8);
  for (std::size_t i = 0; i < n; ++i) {
    nl.row[i] = static_cast<std::uint32_t>(nl.j.size());
    const auto c = g.cell3(s.x[i]);
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = c[2] + dz;
      if (z < 0 || z >= g.nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c[1] + dy;
        if (y < 0 || y >= g.ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c[0] + dx;
          if (x < 0 || x >= g.nx) continue;
          const std::uint32_t cc = g.index(x, y, z);
          for (std::uint32_t j = std::max<std::uint32_t>(start[cc], static_cast<std::uint32_t>(i + 1));
               j < start[cc + 1]; ++j) {
            const double rc = s.r[i] + s.r[j] + model.skin + model.max_gap;
            if (norm2(s.x[i] - s.x[j]) < rc * rc) nl.j.push_back(j);
          }
        }
      }
    }
  }
  nl.row[n] = static_cast<std::uint32_t>(nl.j.size());
  const std::size_t ne = nl.j.size();

  // --- Carry the contact history over from the old list (old indices via perm) ---
  const bool use_aux = model.uses_aux;
  nl.shear.assign(ne, Vec3{});
  if (use_aux) nl.aux.assign(ne, ContactAux{});
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = nl.row[i]; k < nl.row[i + 1]; ++k) {
      const Found f = find_old(s.nl, perm[i], perm[nl.j[k]]);
      if (f.k < 0) continue;
      nl.shear[k] = f.sign * s.nl.shear[static_cast<std::size_t>(f.k)];
      if (use_aux && !s.nl.aux.empty()) nl.aux[k] = s.nl.aux[static_cast<std::size_t>(f.k)];
    }

  // --- Force slots: same block -> j's own slot, else a slot in this block's overflow area ---
  const std::size_t nblocks = (n + kBlock - 1) / kBlock;
  nl.w.resize(ne);
  nl.ovf_begin.assign(nblocks + 1, static_cast<std::uint32_t>(n));
  std::vector<std::uint32_t> slot_of(n, 0), stamp(n, UINT32_MAX);
  std::vector<std::uint32_t> target;  // target particle of each overflow slot (index slot - n)
  for (std::size_t b = 0; b < nblocks; ++b) {
    nl.ovf_begin[b] = static_cast<std::uint32_t>(n + target.size());
    const std::size_t e = std::min(n, (b + 1) * kBlock);
    for (std::uint32_t k = nl.row[b * kBlock]; k < nl.row[e]; ++k) {
      const std::uint32_t j = nl.j[k];
      if (j < e) {
        nl.w[k] = j;
        continue;
      }
      if (stamp[j] != b) {
        stamp[j] = static_cast<std::uint32_t>(b);
        slot_of[j] = static_cast<std::uint32_t>(n + target.size());
        target.push_back(j);
      }
      nl.w[k] = slot_of[j];
    }
  }
  nl.ovf_begin[nblocks] = static_cast<std::uint32_t>(n + target.size());
  // Per particle, its overflow slots in ascending block order (slots were numbered block by block).
  nl.ovf_row.assign(n + 1, 0);
  for (auto p : target) ++nl.ovf_row[p + 1];
  std::partial_sum(nl.ovf_row.begin(), nl.ovf_row.end(), nl.ovf_row.begin());
  nl.ovf_slot.resize(target.size());
  {
    std::vector<std::uint32_t> fill(nl.ovf_row.begin(), nl.ovf_row.end() - 1);
    for (std::size_t q = 0; q < target.size(); ++q) nl.ovf_slot[fill[target[q]]++] = static_cast<std::uint32_t>(n + q);
  }
  // Force buffers: the particles' current forces follow them (rebuild may be called between
  // steps), the overflow area starts empty.
  for (auto* buf : {&s.f, &s.t}) {
    std::vector<Vec3> nb(n + target.size(), Vec3{});
    if (buf->size() >= n)
      for (std::size_t k = 0; k < n; ++k) nb[k] = (*buf)[perm[k]];
    buf->swap(nb);
  }

  // --- Walls that may touch each particle before the next build ---
  nl.wall_mask.assign(n, 0);
  nl.wall_disp_build.resize(nw);
  for (std::size_t q = 0; q < nw; ++q) {
    const PlaneWall& wl = model.walls[q];
    nl.wall_disp_build[q] = wl.motion.displacement(t_now);
    const PlaneNow pl = plane_at(wl, t_now);  // a turning wall: its normal now
    for (std::size_t k = 0; k < n; ++k)
      if (dot(s.x[k] - pl.point, pl.normal) < s.r[k] + model.skin)
        nl.wall_mask[k] |= 1u << q;
      else
        s.wall_shear[k * nw + q] = Vec3{};
  }
  nl.x_build = s.x;
  nl.build_step = s.step;
  nl.build_lo = nl.build_hi = n ? s.x[0] : Vec3{};
  for (std::size_t k = 1; k < n; ++k) {
    nl.build_lo = {std::min(nl.build_lo.x, s.x[k].x), std::min(nl.build_lo.y, s.x[k].y),
                   std::min(nl.build_lo.z, s.x[k].z)};
    nl.build_hi = {std::max(nl.build_hi.x, s.x[k].x), std::max(nl.build_hi.y, s.x[k].y),
                   std::max(nl.build_hi.z, s.x[k].z)};
  }
  nl.builds = s.nl.builds + 1;
  s.nl = std::move(nl);
}

}  // namespace tdk::dem

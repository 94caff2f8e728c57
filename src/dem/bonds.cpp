// Parallel bonds (Potyondy & Cundall 2004); see bonds.hpp.
#include "tdk/dem/bonds.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace tdk::dem {

namespace {
// Keeps the magnitude of a stored vector and turns it into the plane normal to n (or onto n).
Vec3 into_plane(const Vec3& s, const Vec3& n) {
  const double s2 = norm2(s);
  if (s2 == 0.0) return s;
  const Vec3 p = s - dot(s, n) * n;
  const double p2 = norm2(p);
  return p2 > 0.0 ? std::sqrt(s2 / p2) * p : Vec3{};
}
Vec3 onto_axis(const Vec3& s, const Vec3& n) { return dot(s, n) * n; }

struct Section {
  double a, i, j;  // m^2, m^4, m^4
};
Section section(double rb) {
  const double r2 = rb * rb;
  return {std::numbers::pi * r2, std::numbers::pi * r2 * r2 / 4.0, std::numbers::pi * r2 * r2 / 2.0};
}
}  // namespace

Bond make_bond(std::uint32_t i, std::uint32_t j, const BondBody& a, const BondBody& b, const BondMaterial& mat) {
  Bond bd;
  bd.i = i;
  bd.j = j;
  bd.length0 = norm(a.x - b.x);
  bd.radius = mat.radius_multiplier * std::min(a.r, b.r);
  return bd;
}

BondForces bond_step(const BondMaterial& mat, Bond& bd, const BondBody& a, const BondBody& b, double dt) {
  BondForces out;
  if (bd.broken) return out;
  // Geometry: unit normal from j to i, contact point dividing the centre line in the ratio of radii.
  const Vec3 d = a.x - b.x;
  const double len = norm(d);
  const Vec3 n = (1.0 / len) * d;
  const Vec3 arm_i = (-len * a.r / (a.r + b.r)) * n;  // from i's centre to the contact point
  const Vec3 arm_j = (len * b.r / (a.r + b.r)) * n;   // from j's centre
  const Section s = section(bd.radius);
  const double L = bd.length0;
  const double kn = mat.youngs_modulus * s.a / L, ks = mat.shear_modulus * s.a / L;
  const double kb = mat.youngs_modulus * s.i / L, kt = mat.shear_modulus * s.j / L;

  // Relative motion over the step.
  const Vec3 vc = (a.v + cross(a.w, arm_i)) - (b.v + cross(b.w, arm_j));
  const double vn = dot(vc, n);
  const Vec3 vs = vc - vn * n;
  const Vec3 wr = a.w - b.w;
  const Vec3 wn = dot(wr, n) * n, ws = wr - wn;

  // Stored loads: rotate into the new frame, then add the increments.
  bd.fs = into_plane(bd.fs, n) - (ks * dt) * vs;
  bd.mt = onto_axis(bd.mt, n) - (kt * dt) * wn;
  bd.mb = into_plane(bd.mb, n) - (kb * dt) * ws;
  const double fn = -kn * (len - L);  // > 0 in compression

  // Breakage on the stored (elastic) loads.
  const double sigma = -fn / s.a + norm(bd.mb) * bd.radius / s.i;
  const double tau = norm(bd.fs) / s.a + norm(bd.mt) * bd.radius / s.j;
  if (sigma >= mat.tensile_strength || tau >= mat.shear_strength) {
    bd.broken = true;
    bd.broke_by = sigma >= mat.tensile_strength ? 1 : 2;
    return out;
  }

  // Dashpots, 2 beta sqrt(K m*) per mode (m* and I* the pair's effective mass and inertia).
  Vec3 fd, md;
  if (mat.damping_ratio > 0.0) {
    const double m_eff = a.m * b.m / (a.m + b.m), i_eff = a.inertia * b.inertia / (a.inertia + b.inertia);
    const double c = 2.0 * mat.damping_ratio;
    fd = (-c * std::sqrt(kn * m_eff) * vn) * n - (c * std::sqrt(ks * m_eff)) * vs;
    md = (-c * std::sqrt(kt * i_eff)) * wn - (c * std::sqrt(kb * i_eff)) * ws;
  }

  out.f = fn * n + bd.fs + fd;
  const Vec3 m = bd.mt + bd.mb + md;
  out.t_i = cross(arm_i, out.f) + m;
  out.t_j = cross(arm_j, -out.f) - m;
  return out;
}

BondStress bond_stress(const Bond& bd, const BondBody& a, const BondBody& b, const BondMaterial& mat) {
  const Section s = section(bd.radius);
  const double fn = -mat.youngs_modulus * s.a / bd.length0 * (norm(a.x - b.x) - bd.length0);
  return {-fn / s.a + norm(bd.mb) * bd.radius / s.i, norm(bd.fs) / s.a + norm(bd.mt) * bd.radius / s.j};
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> touching_pairs(const std::vector<Vec3>& x,
                                                                    const std::vector<double>& r, double gap_fraction) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  if (x.empty()) return out;
  // Hash grid with cells of the largest reach, then the 27 neighbouring cells.
  const double rmax = *std::max_element(r.begin(), r.end());
  const double cell = 2.0 * rmax * (1.0 + gap_fraction);
  auto key = [&](long ix, long iy, long iz) { return (ix * 73856093L) ^ (iy * 19349663L) ^ (iz * 83492791L); };
  std::unordered_map<long, std::vector<std::uint32_t>> grid;
  auto idx = [&](double c) { return static_cast<long>(std::floor(c / cell)); };
  for (std::uint32_t i = 0; i < x.size(); ++i) grid[key(idx(x[i].x), idx(x[i].y), idx(x[i].z))].push_back(i);
  for (std::uint32_t i = 0; i < x.size(); ++i) {
    const long cx = idx(x[i].x), cy = idx(x[i].y), cz = idx(x[i].z);
    std::vector<std::uint32_t> found;
    for (long dz = -1; dz <= 1; ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) {
          const auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
          if (it == grid.end()) continue;
          for (std::uint32_t j : it->second) {
            if (j <= i) continue;
            const double reach = (r[i] + r[j]) * (1.0 + gap_fraction);
            if (norm2(x[i] - x[j]) <= reach * reach) found.push_back(j);
          }
        }
    // Hash collisions may list a cell twice: sort and unique keeps the order fixed.
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    for (std::uint32_t j : found) out.emplace_back(i, j);
  }
  return out;
}

}  // namespace tdk::dem

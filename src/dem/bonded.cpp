// Bonded particles stepped by the engine (Potyondy & Cundall 2004); see bonded.hpp.
#include "tdk/dem/bonded.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "tdk/core/error.hpp"
#include "tdk/dem/engine.hpp"

namespace tdk::dem {
namespace {

BondBody body(const State& s, std::uint32_t k) { return {s.x[k], s.v[k], s.w[k], s.r[k], s.m[k], 1.0 / s.inv_i[k]}; }

// Fewer bonds than this are stepped on one thread (a parallel region costs more than they do).
constexpr std::size_t kParallelBonds = 128;

double sign(double v) { return v > 0.0 ? 1.0 : v < 0.0 ? -1.0 : 0.0; }

// Local damping of one vector load against a velocity, per component (Cundall 1987).
Vec3 local_damped(const Vec3& f, const Vec3& v, double alpha) {
  return {-alpha * std::fabs(f.x) * sign(v.x), -alpha * std::fabs(f.y) * sign(v.y),
          -alpha * std::fabs(f.z) * sign(v.z)};
}

}  // namespace

const BondMaterial* BondedModel::material(int a, int b) const {
  if (of_pair.empty()) return nullptr;
  const int k = of_pair[static_cast<std::size_t>(a) * nm + static_cast<std::size_t>(b)];
  return k < 0 ? nullptr : &materials[static_cast<std::size_t>(k)];
}

void set_bond_material(BondedModel& bm, std::size_t nm, int a, int b, const BondMaterial& mat) {
  if (bm.nm != nm || bm.of_pair.size() != nm * nm) bm.of_pair.assign(nm * nm, -1);
  bm.nm = nm;
  const int k = static_cast<int>(bm.materials.size());
  bm.materials.push_back(mat);
  bm.of_pair[static_cast<std::size_t>(a) * nm + static_cast<std::size_t>(b)] = k;
  bm.of_pair[static_cast<std::size_t>(b) * nm + static_cast<std::size_t>(a)] = k;
}

const std::vector<std::uint32_t>& index_of_ids(State& s) {
  BondState& b = s.bonds;
  if (b.at_builds != s.nl.builds || b.at.size() != s.size()) {
    b.at.resize(s.size());
    for (std::uint32_t k = 0; k < s.size(); ++k) b.at[s.id[k]] = k;
    b.at_builds = s.nl.builds;
  }
  return b.at;
}

void init_bonded(const Model& model, State& s, const std::vector<BondInit>& bonds) {
  const std::vector<std::uint32_t>& at = index_of_ids(s);
  s.bonds.list.clear();
  s.bonds.list.reserve(bonds.size());
  for (const BondInit& b : bonds) {
    TDK_ASSERT(b.i < s.size() && b.j < s.size() && b.i != b.j);
    const std::uint32_t i = at[b.i], j = at[b.j];
    const BondMaterial* mat = model.bonded.material(s.type[i], s.type[j]);
    TDK_ASSERT(mat != nullptr);
    s.bonds.list.push_back(make_bond(b.i, b.j, body(s, i), body(s, j), *mat));
  }
  s.bonds.broken = 0;
  hold_particles(model, s);
}

void hold_particles(const Model& model, State& s) {
  if (model.bonded.holds.empty()) return;
  const std::vector<std::uint32_t>& at = index_of_ids(s);
  const double t = static_cast<double>(s.step) * model.dt;
  for (const ParticleHold& h : model.bonded.holds) {
    const std::uint32_t k = at[h.id];
    s.x[k] = h.x0 + t * h.velocity;
    s.v[k] = h.velocity;
    s.w[k] = Vec3{};
  }
}

void add_bonded_forces(const Model& model, State& s, int threads) {
  const BondedModel& bm = model.bonded;
  BondState& bs = s.bonds;
  if (bs.list.empty() && bm.loads.empty() && !(bm.local_damping > 0.0)) return;
  const std::vector<std::uint32_t>& at = index_of_ids(s);
  const int nt = std::max(1, threads);

  // --- Every intact bond advanced on its own (its record and its force slot only) ---
  const std::size_t nb = bs.list.size();
  bs.out.resize(nb);
  Bond* list = bs.list.data();
  BondForces* out = bs.out.data();
  const double dt = model.dt;
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1 && nb >= kParallelBonds)
  for (std::size_t b = 0; b < nb; ++b) {
    Bond& bd = list[b];
    if (bd.broken) {
      out[b] = BondForces{};
      continue;
    }
    const std::uint32_t i = at[bd.i], j = at[bd.j];
    out[b] = bond_step(*bm.material(s.type[i], s.type[j]), bd, body(s, i), body(s, j), dt);
  }

  // --- Forces into the particles in bond order (fixed: deterministic at any thread count) ---
  long broken = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const Bond& bd = list[b];
    if (bd.broken) {
      ++broken;
      continue;
    }
    const std::uint32_t i = at[bd.i], j = at[bd.j];
    s.f[i] += out[b].f;
    s.f[j] -= out[b].f;
    s.t[i] += out[b].t_i;
    s.t[j] += out[b].t_j;
  }
  bs.broken = broken;

  // --- Point loads ---
  for (const ParticleLoad& l : bm.loads) s.f[at[l.id]] += l.force;

  // --- Local damping of the unbalanced force (gravity included) and torque; held particles keep
  //     their prescribed motion, so they are left out ---
  if (bm.local_damping > 0.0) {
    const double alpha = bm.local_damping;
    const std::size_t n = s.size();
    std::vector<char> held;
    if (!bm.holds.empty()) {
      held.assign(n, 0);
      for (const ParticleHold& h : bm.holds) held[at[h.id]] = 1;
    }
    for (std::size_t p = 0; p < n; ++p) {
      if (!held.empty() && held[p]) continue;
      const Vec3 fu = s.f[p] + s.m[p] * model.gravity;
      s.f[p] += local_damped(fu, s.v[p], alpha);
      s.t[p] += local_damped(s.t[p], s.w[p], alpha);
    }
  }
}

std::vector<Vec3> held_forces(const Model& model, const State& s) {
  std::vector<std::uint32_t> at(s.size());
  for (std::uint32_t k = 0; k < s.size(); ++k) at[s.id[k]] = k;
  std::vector<Vec3> out;
  for (const ParticleHold& h : model.bonded.holds) out.push_back(at.empty() ? Vec3{} : s.f[at[h.id]]);
  return out;
}

std::vector<BondRecord> bond_records(const Model& model, const State& s) {
  std::vector<std::uint32_t> at(s.size());
  for (std::uint32_t k = 0; k < s.size(); ++k) at[s.id[k]] = k;
  std::vector<BondRecord> out;
  out.reserve(s.bonds.list.size());
  for (const Bond& bd : s.bonds.list) {
    BondRecord r;
    r.i = at[bd.i];
    r.j = at[bd.j];
    r.broken = bd.broken;
    r.broke_by = bd.broke_by;
    if (!bd.broken) {
      const BondMaterial& mat = *model.bonded.material(s.type[r.i], s.type[r.j]);
      const BondBody a = body(s, r.i), b = body(s, r.j);
      const Vec3 d = a.x - b.x;
      const double len = norm(d);
      const double area = std::numbers::pi * bd.radius * bd.radius;
      const double fn = -mat.youngs_modulus * area / bd.length0 * (len - bd.length0);  // > 0 compression (bonds.hpp)
      r.axial_force = -fn;
      r.force = fn * ((1.0 / len) * d) + bd.fs;
      const BondStress st = bond_stress(bd, a, b, mat);
      r.sigma = st.sigma;
      r.tau = st.tau;
    }
    out.push_back(r);
  }
  return out;
}

double bond_oscillation_time(const Model& model, const std::vector<BondInit>& bonds, const std::vector<Vec3>& x,
                             const std::vector<double>& r, const std::vector<double>& m,
                             const std::vector<int>& material) {
  double t = std::numeric_limits<double>::infinity();
  for (const BondInit& b : bonds) {
    const BondMaterial* mat = model.bonded.material(material[b.i], material[b.j]);
    if (!mat) continue;
    const double len = norm(x[b.i] - x[b.j]);
    if (!(len > 0.0)) continue;
    const double rb = mat->radius_multiplier * std::min(r[b.i], r[b.j]);
    const double area = std::numbers::pi * rb * rb, i2 = area * rb * rb / 4.0, j2 = 2.0 * i2;  // P&C 2004, eq. (5)
    const double kn = mat->youngs_modulus * area / len, ks = mat->shear_modulus * area / len;
    const double kb = mat->youngs_modulus * i2 / len, kt = mat->shear_modulus * j2 / len;
    const double me = m[b.i] * m[b.j] / (m[b.i] + m[b.j]);
    const double ii = 0.4 * m[b.i] * r[b.i] * r[b.i], ij = 0.4 * m[b.j] * r[b.j] * r[b.j];
    const double ie = ii * ij / (ii + ij);
    // The shear spring acts at the contact point, about half the bond length from each centre.
    t = std::min(
        {t, std::sqrt(me / kn), std::sqrt(me / ks), std::sqrt(ie / (kb + ks * 0.25 * len * len)), std::sqrt(ie / kt)});
  }
  return t;
}

}  // namespace tdk::dem

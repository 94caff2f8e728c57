// The time loop (velocity Verlet), state creation, measures and the state hash.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "tdk/core/error.hpp"
#include "tdk/core/parallel.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/forces.hpp"
#include "tdk/io/study.hpp"

namespace tdk::dem {
namespace {
/// Particles per chunk of the kick loops (a unit of work one thread takes at a time).
constexpr std::size_t kParticleChunk = 2048;
}  // namespace

State make_state(const Model& model, const std::vector<ParticleInit>& particles, int threads,
                 const std::vector<BondInit>& bonds) {
  State s;
  const std::size_t n = particles.size();
  s.x.resize(n);
  s.v.resize(n);
  s.w.resize(n);
  s.r.resize(n);
  s.m.resize(n);
  s.inv_m.resize(n);
  s.inv_i.resize(n);
  s.type.resize(n);
  s.id.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const ParticleInit& p = particles[k];
    TDK_ASSERT(p.radius > 0.0 && p.material >= 0 && static_cast<std::size_t>(p.material) < model.materials.size());
    const double rho = model.materials[static_cast<std::size_t>(p.material)].density;
    const double m = rho * 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;
    s.x[k] = p.x;
    s.v[k] = p.v;
    s.w[k] = p.w;
    s.r[k] = p.radius;
    s.m[k] = m;
    s.inv_m[k] = 1.0 / m;
    s.inv_i[k] = 1.0 / (0.4 * m * p.radius * p.radius);  // solid sphere, I = (2/5) m r^2
    s.type[k] = static_cast<std::uint16_t>(p.material);
    s.id[k] = static_cast<std::uint32_t>(k);
    s.r_max = std::max(s.r_max, p.radius);
  }
  s.wall_shear.assign(n * model.walls.size(), Vec3{});
  if (model.uses_aux) s.wall_aux.assign(n * model.walls.size(), ContactAux{});
  init_bonded(model, s, bonds);
  rebuild(model, s);
  compute_forces(model, s, threads);
  return s;
}

bool advance(const Model& model, State& s, long steps, int threads) {
  const std::size_t n = s.size();
  const double dt = model.dt, half = 0.5 * dt;
  const Vec3 g = model.gravity;
  const std::size_t nw = model.walls.size();
  const int nt = std::max(1, threads);
  const std::size_t chunks = std::max<std::size_t>(1, (n + kParticleChunk - 1) / kParticleChunk);
  std::vector<double> chunk_max(chunks, 0.0);
  std::vector<char> chunk_bad(chunks, 0);
  for (long it = 0; it < steps; ++it) {
    Vec3* X = s.x.data();
    Vec3* V = s.v.data();
    Vec3* W = s.w.data();
    const Vec3* F = s.f.data();
    const Vec3* TQ = s.t.data();
    const double* IM = s.inv_m.data();
    const double* II = s.inv_i.data();
    const Vec3* XB = s.nl.x_build.data();

    // --- Kick (half step) and drift; largest displacement since the last build ---
    // In chunks of particles that any thread may take (core::parallel_chunks); the maximum is exact
    // in any order.
    core::parallel_chunks(chunks, nt, [&](std::size_t c) {
      double d2 = 0.0;
      for (std::size_t p = c * kParticleChunk, pe = std::min(n, p + kParticleChunk); p < pe; ++p) {
        V[p] += half * (IM[p] * F[p] + g);
        W[p] += (half * II[p]) * TQ[p];
        X[p] += dt * V[p];
        d2 = std::max(d2, norm2(X[p] - XB[p]));
      }
      chunk_max[c] = d2;
    });
    const double dmax2 = *std::max_element(chunk_max.begin(), chunk_max.end());
    ++s.step;
    const double t = static_cast<double>(s.step) * dt;
    hold_particles(model, s);  // held particles back on their path

    // --- Rebuild when two particles, or a particle and a wall, may have closed the skin ---
    double wall_d = 0.0;
    for (std::size_t q = 0; q < nw; ++q) wall_d = std::max(wall_d, wall_moved_since_build(model, s, q, t));
    const double dmax = std::sqrt(dmax2);
    if (2.0 * dmax > model.skin || dmax + wall_d > model.skin) rebuild(model, s);

    // --- Forces at the new positions, second half kick ---
    compute_forces(model, s, nt);
    V = s.v.data();
    W = s.w.data();
    F = s.f.data();
    TQ = s.t.data();
    IM = s.inv_m.data();
    II = s.inv_i.data();
    X = s.x.data();
    core::parallel_chunks(chunks, nt, [&](std::size_t c) {
      bool b = false;
      for (std::size_t p = c * kParticleChunk, pe = std::min(n, p + kParticleChunk); p < pe; ++p) {
        V[p] += half * (IM[p] * F[p] + g);
        W[p] += (half * II[p]) * TQ[p];
        b = b || !std::isfinite(X[p].x + X[p].y + X[p].z + V[p].x + V[p].y + V[p].z + W[p].x + W[p].y + W[p].z);
      }
      chunk_bad[c] = b ? 1 : 0;
    });
    hold_particles(model, s);
    if (std::find(chunk_bad.begin(), chunk_bad.end(), 1) != chunk_bad.end()) return false;
  }
  return true;
}

Measures measure(const Model& model, const State& s) {
  Measures m;
  const std::size_t n = s.size();
  for (std::size_t p = 0; p < n; ++p) {
    m.kinetic += 0.5 * s.m[p] * norm2(s.v[p]);
    m.rotational += 0.5 / s.inv_i[p] * norm2(s.w[p]);
    m.potential -= s.m[p] * dot(model.gravity, s.x[p]);
  }
  m.list_entries = static_cast<long>(s.nl.j.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = s.nl.row[i]; k < s.nl.row[i + 1]; ++k) {
      const std::uint32_t j = s.nl.j[k];
      const double rsum = s.r[i] + s.r[j];
      const double delta = rsum - norm(s.x[i] - s.x[j]);
      const double r_eff = s.r[i] * s.r[j] / rsum;
      const PairParams& p = model.pair(s.type[i], s.type[j]);
      const double* aux = s.nl.aux.empty() ? nullptr : s.nl.aux[k].v;
      if (!pair_touching(p, delta, r_eff, aux)) continue;
      ++m.particle_contacts;
      m.elastic += pair_energy(p, delta, r_eff, aux);
    }
  const std::vector<WallNow> walls = walls_at(model, static_cast<double>(s.step) * model.dt);
  const std::size_t nw = walls.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t q = 0; q < nw; ++q) {
      if (!(s.nl.wall_mask[i] & (1u << q))) continue;
      const double delta = s.r[i] - dot(s.x[i] - walls[q].point, walls[q].normal);
      const PairParams& p = model.pair(s.type[i], walls[q].material);
      const double* aux = s.wall_aux.empty() ? nullptr : s.wall_aux[i * nw + q].v;
      if (!pair_touching(p, delta, s.r[i], aux)) continue;
      ++m.wall_contacts;
      m.elastic += pair_energy(p, delta, s.r[i], aux);
    }
  return m;
}

std::vector<ContactRecord> contact_list(const Model& model, const State& s) {
  std::vector<ContactRecord> out;
  for (std::uint32_t i = 0; i < s.size(); ++i)
    for (std::uint32_t k = s.nl.row[i]; k < s.nl.row[i + 1]; ++k) {
      bool touching = false;
      const ContactOut o = pair_force_now(model, s, i, k, touching);
      if (touching) out.push_back({i, s.nl.j[k], o.f});
    }
  return out;
}

std::uint64_t state_hash(const State& s) {
  std::vector<std::uint32_t> at(s.size());
  for (std::uint32_t k = 0; k < s.size(); ++k) at[s.id[k]] = k;
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (auto k : at) {
    const Vec3 q[3] = {s.x[k], s.v[k], s.w[k]};
    h = io::fnv1a64(std::string_view(reinterpret_cast<const char*>(q), sizeof q), h);
  }
  // Bonds, in creation order: stored shear force and moments, and whether each is broken (an
  // unbonded state hashes as before).
  for (const auto& b : s.bonds.list) {
    const Vec3 q[3] = {b.fs, b.mt, b.mb};
    h = io::fnv1a64(std::string_view(reinterpret_cast<const char*>(q), sizeof q), h);
    const char broken = b.broken ? '\1' : '\0';
    h = io::fnv1a64(std::string_view(&broken, 1), h);
  }
  return h;
}

double bytes_per_particle(const State& s) {
  const auto b = [](const auto& v) { return static_cast<double>(v.capacity() * sizeof(v[0])); };
  double total = b(s.x) + b(s.v) + b(s.w) + b(s.r) + b(s.m) + b(s.inv_m) + b(s.inv_i) + b(s.type) + b(s.id) + b(s.f) +
                 b(s.t) + b(s.wall_shear) + b(s.wall_aux);
  const NeighborList& nl = s.nl;
  total += b(nl.row) + b(nl.j) + b(nl.w) + b(nl.shear) + b(nl.aux) + b(nl.ovf_begin) + b(nl.ovf_row) + b(nl.ovf_slot) +
           b(nl.wall_mask) + b(nl.x_build);
  return total / static_cast<double>(std::max<std::size_t>(1, s.size()));
}

TimeStepCheck check_time_step(const Model& model, const State& s, double impact_speed) {
  TimeStepCheck c;
  const std::size_t nm = model.materials.size();
  std::vector<double> rmin(nm, std::numeric_limits<double>::infinity());
  for (std::size_t p = 0; p < s.r.size(); ++p) rmin[s.type[p]] = std::min(rmin[s.type[p]], s.r[p]);
  c.rayleigh_s = std::numeric_limits<double>::infinity();
  c.hertz_s = std::numeric_limits<double>::infinity();
  const auto mass = [&](std::size_t a) {
    return model.materials[a].density * 4.0 / 3.0 * std::numbers::pi * std::pow(rmin[a], 3);
  };
  for (std::size_t a = 0; a < nm; ++a) {
    if (!std::isfinite(rmin[a])) continue;
    c.rayleigh_s = std::min(c.rayleigh_s, rayleigh_time(model.materials[a], rmin[a]));
    for (std::size_t b = 0; b < nm; ++b) {
      if (!std::isfinite(rmin[b])) continue;
      const double me = mass(a) * mass(b) / (mass(a) + mass(b)), re = rmin[a] * rmin[b] / (rmin[a] + rmin[b]);
      c.hertz_s = std::min(
          c.hertz_s,
          hertz_contact_time(me, re, model.pair(static_cast<int>(a), static_cast<int>(b)).e_star, impact_speed));
    }
    for (const auto& w : model.walls)
      c.hertz_s = std::min(
          c.hertz_s,
          hertz_contact_time(mass(a), rmin[a], model.pair(static_cast<int>(a), w.material).e_star, impact_speed));
  }
  c.fraction = model.dt / c.rayleigh_s;
  c.steps_per_collision = c.hertz_s / model.dt;
  return c;
}

}  // namespace tdk::dem

// The force pass: the pair kernel over the half Verlet list (one template instance per contact-model
// combination), plane-wall contacts, and the fixed-order reduction of the overflow slots
// (state.hpp explains why the results do not depend on the thread count).
#include <algorithm>
#include <bit>
#include <cmath>
#include <type_traits>

#include "tdk/core/parallel.hpp"
#include "tdk/dem/contact_models.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/forces.hpp"

namespace tdk::dem {
namespace {

/// List entries screened at once by the branch-free touching test.
constexpr std::uint32_t kChunk = 32;

/// A fixed (normal, rolling) pair of policies: no model branches in the loop.
template <class Normal, class Rolling>
struct Fixed {
  static constexpr bool kUsesAux = Normal::kUsesAux || Rolling::kUsesAux;
  static bool touching(const PairParams& p, double delta, double r_eff, const double* aux) {
    return Normal::touching(p, delta, r_eff, aux);
  }
  static ContactOut eval(const PairParams& p, const ContactIn& c, double dt, Vec3& shear, double* aux) {
    return contact_forces<Normal, Rolling>(p, c, dt, shear, aux);
  }
  static void reset(double* aux) {
    if constexpr (kUsesAux) Normal::reset(aux);
  }
};

/// Any law per contact, through the table of contact_models.hpp.
struct Mixed {
  static constexpr bool kUsesAux = true;
  static bool touching(const PairParams& p, double delta, double r_eff, const double* aux) {
    return models_touching(p, delta, r_eff, aux);
  }
  static ContactOut eval(const PairParams& p, const ContactIn& c, double dt, Vec3& shear, double* aux) {
    return models_contact(p, c, dt, shear, aux);
  }
  static void reset(double* aux) {
    if (aux) std::fill(aux, aux + kAuxDoubles, 0.0);
  }
};

/// One block's pairs and wall contacts; writes only the block's own force slots.
template <class Call>
void block_forces(const Model& model, State& s, std::size_t b, const WallNow* walls, Vec3* wacc) {
  const std::size_t n = s.size();
  const std::size_t nw = model.walls.size();
  const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
  const double dt = model.dt;
  const std::size_t nm = model.materials.size();
  const PairParams* pairs = model.pairs.data();

  const Vec3* X = s.x.data();
  const Vec3* V = s.v.data();
  const Vec3* W = s.w.data();
  const double* R = s.r.data();
  const double* M = s.m.data();
  const std::uint16_t* T = s.type.data();
  const std::uint32_t* row = s.nl.row.data();
  const std::uint32_t* J = s.nl.j.data();
  const std::uint32_t* slot = s.nl.w.data();
  Vec3* SH = s.nl.shear.data();
  ContactAux* AX = s.nl.aux.empty() ? nullptr : s.nl.aux.data();
  Vec3* F = s.f.data();
  Vec3* TQ = s.t.data();

  // This block's slots start from zero: its particles and its overflow area.
  for (std::size_t i = i0; i < i1; ++i) F[i] = TQ[i] = Vec3{};
  for (std::uint32_t q = s.nl.ovf_begin[b]; q < s.nl.ovf_begin[b + 1]; ++q) F[q] = TQ[q] = Vec3{};

  for (std::size_t i = i0; i < i1; ++i) {
    const Vec3 xi = X[i], vi = V[i], wi = W[i];
    const double ri = R[i], mi = M[i];
    const PairParams* prow = pairs + static_cast<std::size_t>(T[i]) * nm;
    Vec3 fi{}, ti{};

    // Particle pairs of row i, in chunks: first a branch-free pass picks the touching entries
    // (and clears the history of the others), then the contact law runs on those alone, so the
    // touching/non-touching pattern costs no mispredicted branches.
    for (std::uint32_t k0 = row[i]; k0 < row[i + 1]; k0 += kChunk) {
      const std::uint32_t k1 = std::min<std::uint32_t>(k0 + kChunk, row[i + 1]);
      std::uint32_t hit[kChunk];
      std::uint32_t nh = 0;
      for (std::uint32_t k = k0; k < k1; ++k) {
        const std::uint32_t j = J[k];
        const Vec3 d = xi - X[j];
        double reach = R[j] + ri;
        if constexpr (Call::kUsesAux) reach += prow[T[j]].interaction_gap;
        const bool near = norm2(d) < reach * reach;
        hit[nh] = k;
        nh += near ? 1u : 0u;
        // An entry out of reach has no history (through a bit mask: no mispredicted branch).
        const std::uint64_t keep = 0 - static_cast<std::uint64_t>(near);
        double* sh = &SH[k].x;
        for (int c = 0; c < 3; ++c) sh[c] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(sh[c]) & keep);
        if constexpr (Call::kUsesAux) {
          if (!near && AX) Call::reset(AX[k].v);
        }
      }
      for (std::uint32_t h = 0; h < nh; ++h) {
        const std::uint32_t k = hit[h];
        const std::uint32_t j = J[k];
        const Vec3 d = xi - X[j];
        const double dist = std::sqrt(norm2(d));
        const double rj = R[j], mj = M[j];
        const double rsum = rj + ri, msum = mi + mj;
        const double delta = rsum - dist;
        // R* = ri rj / (ri + rj) and m* = mi mj / (mi + mj) with one division.
        const double inv = 1.0 / (rsum * msum);
        const double r_eff = ri * rj * msum * inv;
        const double m_eff = mi * mj * rsum * inv;
        const PairParams& p = prow[T[j]];
        double* aux = Call::kUsesAux && AX ? AX[k].v : nullptr;
        if constexpr (Call::kUsesAux) {
          if (!Call::touching(p, delta, r_eff, aux)) {
            SH[k] = Vec3{};
            Call::reset(aux);
            continue;
          }
        }
        const ContactIn c{(1.0 / dist) * d, delta, ri, rj, r_eff, m_eff, vi - V[j], wi, W[j]};
        const ContactOut o = Call::eval(p, c, dt, SH[k], aux);
        fi += o.f;
        ti += o.t_i;
        const std::uint32_t sj = slot[k];
        F[sj] -= o.f;
        TQ[sj] += o.t_j;
      }
    }

    // Plane walls this particle may touch.
    for (std::uint32_t mask = s.nl.wall_mask[i]; mask != 0; mask &= mask - 1) {
      const std::size_t q = static_cast<std::size_t>(__builtin_ctz(mask));
      const WallNow& wl = walls[q];
      const double dist = dot(xi - wl.point, wl.normal);
      const double delta = ri - dist;
      Vec3& sh = s.wall_shear[i * nw + q];
      double* aux = s.wall_aux.empty() ? nullptr : s.wall_aux[i * nw + q].v;
      const PairParams& p = prow[wl.material];
      if (!Call::touching(p, delta, ri, aux)) {
        sh = Vec3{};
        Call::reset(aux);
        continue;
      }
      // The contact point on the plane (as on a mesh) and the wall's velocity there (a turning
      // plane: v + omega x (x - pivot)).
      const Vec3 xc = xi - dist * wl.normal;
      const ContactIn c{wl.normal, delta, ri, 0.0, ri, mi, vi - wl.velocity_at(xc), wi, wl.omega};
      const ContactOut o = Call::eval(p, c, dt, sh, aux);
      fi += o.f;
      ti += o.t_i;
      // Load on the wall: the reaction, its moment about the wall's pivot (its moving point unless
      // a pivot is given), and the rolling reaction.
      wacc[2 * q] -= o.f;
      wacc[2 * q + 1] += cross(xc - wl.pivot, -o.f) + o.t_j;
    }
    F[i] += fi;
    TQ[i] += ti;
  }
}

/// Hertz-Mindlin (+ CDT when kCdt) in batches: the touching contacts of consecutive rows are
/// gathered into structure-of-arrays lanes, the contact law runs over the lanes in a branch-free
/// loop the compiler vectorises (the √ and ÷ of several contacts in flight at once), and the
/// results are scattered back in list order. Every lane does exactly the operations of
/// contact_forces<HertzNormal, CdtRolling>() in the same order (branches become selects of values
/// both sides compute), and the scatter adds in the order of the scalar kernel, so the results are
/// bit-identical to it (tested against it in tests/dem/engine_test.cpp).
struct HmLanes {
  static constexpr std::uint32_t kLanes = 64;
  // Inputs: d = x_i - x_j, radii, masses, v_i - v_j, angular velocities, history, pair constants.
  double dx[kLanes], dy[kLanes], dz[kLanes];
  double ri[kLanes], rj[kLanes], mi[kLanes], mj[kLanes];
  double vx[kLanes], vy[kLanes], vz[kLanes];
  double wix[kLanes], wiy[kLanes], wiz[kLanes], wjx[kLanes], wjy[kLanes], wjz[kLanes];
  double sx[kLanes], sy[kLanes], sz[kLanes];
  double sn[kLanes], damp[kLanes], hk[kLanes], stc[kLanes], stsn[kLanes], mu[kLanes], mur[kLanes];
  // Outputs: force on i, torques on i and j (the history is updated in sx, sy, sz).
  double fx[kLanes], fy[kLanes], fz[kLanes];
  double tix[kLanes], tiy[kLanes], tiz[kLanes], tjx[kLanes], tjy[kLanes], tjz[kLanes];
  // Where each lane goes back: list entry, j's force slot, row.
  std::uint32_t k[kLanes], slot[kLanes], row[kLanes];
  // Plane-wall lanes: wall = 1 (else 0), d holds the wall's unit normal, rj = 0, w_j = 0, and the
  // overlap r_i - (x_i - p).n comes in; k indexes wall_shear, slot is the wall.
  double wall[kLanes], wdelta[kLanes];
};

template <bool kCdt, bool kPeer>
[[gnu::always_inline]] inline void hm_lanes_compute(HmLanes& L, std::uint32_t nb, double dt) {
  for (std::uint32_t l = 0; l < nb; ++l) {
    // Geometry (as block_forces/ContactIn): n = d / |d|, R*, m* with one division.
    const double dx = L.dx[l], dy = L.dy[l], dz = L.dz[l];
    const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double ri = L.ri[l], rj = L.rj[l], mi = L.mi[l], mj = L.mj[l];
    const double rsum = rj + ri, msum = mi + mj;
    const double inv = 1.0 / (rsum * msum);
    const double id = 1.0 / dist;
    // A wall lane takes its normal, overlap, R* = r_i and m* = m_i as given (block_forces' walls).
    const bool wl = L.wall[l] != 0.0;
    const double delta = wl ? L.wdelta[l] : rsum - dist;
    const double r_eff = wl ? ri : ri * rj * msum * inv;
    const double m_eff = wl ? mi : mi * mj * rsum * inv;
    const double nx = wl ? dx : id * dx, ny = wl ? dy : id * dy, nz = wl ? dz : id * dz;
    // Lever arms (contact_forces): r, or r - delta/2 with the peer's conventions (a wall has none).
    const double arm_i = kPeer ? ri - 0.5 * delta : ri;
    const double arm_j = kPeer ? (rj > 0.0 ? rj - 0.5 * delta : 0.0) : rj;
    // Contact-point velocity: v_rel - (arm_i w_i + arm_j w_j) x n, split into normal and tangential.
    const double ax = arm_i * L.wix[l] + arm_j * L.wjx[l], ay = arm_i * L.wiy[l] + arm_j * L.wjy[l],
                 az = arm_i * L.wiz[l] + arm_j * L.wjz[l];
    const double vcx = L.vx[l] - (ay * nz - az * ny), vcy = L.vy[l] - (az * nx - ax * nz),
                 vcz = L.vz[l] - (ax * ny - ay * nx);
    const double vn = vcx * nx + vcy * ny + vcz * nz;
    const double vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;
    // Hertz normal law with damping from restitution (HertzNormal::eval).
    const double a = std::sqrt(r_eff * delta);
    const double snk = L.sn[l] * a;
    const double gn = L.damp[l] * std::sqrt(snk * m_eff);
    const double fn_el = L.hk[l] * a * delta;
    const double fn = fn_el + gn * -vn;
    const double kt = L.stc[l] * a;
    const double ct = gn * L.stsn[l];
    const double mu_load = std::fabs(fn);
    double ftx, fty, ftz;
    const double lim = L.mu[l] * mu_load;
    if constexpr (!kPeer) {
      // Tangential history turned into the tangent plane (kept when it is zero), plus v_t dt.
      double sx = L.sx[l], sy = L.sy[l], sz = L.sz[l];
      const double s2 = sx * sx + sy * sy + sz * sz;
      const double sdn = sx * nx + sy * ny + sz * nz;
      const double spx = sx - sdn * nx, spy = sy - sdn * ny, spz = sz - sdn * nz;
      const double sp2 = spx * spx + spy * spy + spz * spz;
      const double rs = std::sqrt(s2 / sp2);
      const bool turn = s2 > 0.0, flat = sp2 > 0.0;
      sx = turn ? (flat ? rs * spx : 0.0) : sx;
      sy = turn ? (flat ? rs * spy : 0.0) : sy;
      sz = turn ? (flat ? rs * spz : 0.0) : sz;
      sx += dt * vtx;
      sy += dt * vty;
      sz += dt * vtz;
      const double mkt = -kt;
      ftx = mkt * sx - ct * vtx, fty = mkt * sy - ct * vty, ftz = mkt * sz - ct * vtz;
      // Coulomb limit: slide at mu |fn|, the spring alone carrying it.
      const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
      const bool slide = ft2 > lim * lim;
      const double sc = lim / std::sqrt(ft2);
      ftx = slide ? ftx * sc : ftx;
      fty = slide ? fty * sc : fty;
      ftz = slide ? ftz * sc : ftz;
      const double ikt = -1.0 / kt;
      const bool pos = kt > 0.0;
      L.sx[l] = slide ? (pos ? ikt * ftx : 0.0) : sx;
      L.sy[l] = slide ? (pos ? ikt * fty : 0.0) : sy;
      L.sz[l] = slide ? (pos ? ikt * ftz : 0.0) : sz;
    } else {
      // The peer's history (contact_forces): add v_t dt, project onto the tangent plane; Coulomb test
      // on the spring alone, the dashpot only while sticking.
      double sx = L.sx[l] + dt * vtx, sy = L.sy[l] + dt * vty, sz = L.sz[l] + dt * vtz;
      const double sdn = sx * nx + sy * ny + sz * nz;
      sx -= sdn * nx;
      sy -= sdn * ny;
      sz -= sdn * nz;
      const double mkt = -kt;
      const double fex = mkt * sx, fey = mkt * sy, fez = mkt * sz;
      const double fs2 = fex * fex + fey * fey + fez * fez;
      const bool slide = fs2 > lim * lim;
      const double sc = lim / std::sqrt(fs2);
      ftx = slide ? fex * sc : fex - ct * vtx;
      fty = slide ? fey * sc : fey - ct * vty;
      ftz = slide ? fez * sc : fez - ct * vtz;
      const double ikt = -1.0 / kt;
      const bool pos = kt > 0.0;
      L.sx[l] = slide ? (pos ? ikt * ftx : 0.0) : sx;
      L.sy[l] = slide ? (pos ? ikt * fty : 0.0) : sy;
      L.sz[l] = slide ? (pos ? ikt * ftz : 0.0) : sz;
    }
    // Force on i and the torques of the tangential force about both centres.
    L.fx[l] = fn * nx + ftx;
    L.fy[l] = fn * ny + fty;
    L.fz[l] = fn * nz + ftz;
    const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
    const double mri = -arm_i, mrj = -arm_j;
    double tix = mri * cx, tiy = mri * cy, tiz = mri * cz;
    double tjx = mrj * cx, tjy = mrj * cy, tjz = mrj * cz;
    if constexpr (kCdt) {
      // CDT rolling torque from the relative angular velocity in the tangent plane (CdtRolling).
      const double wrx = L.wix[l] - L.wjx[l], wry = L.wiy[l] - L.wjy[l], wrz = L.wiz[l] - L.wjz[l];
      const double wdn = wrx * nx + wry * ny + wrz * nz;
      const double wx = wrx - wdn * nx, wy = wry - wdn * ny, wz = wrz - wdn * nz;
      const double w2 = kPeer ? wrx * wrx + wry * wry + wrz * wrz : wx * wx + wy * wy + wz * wz;
      const double s = -L.mur[l] * fn_el * r_eff / std::sqrt(w2);
      const bool roll = w2 > 0.0;
      const double trx = roll ? s * wx : 0.0, try_ = roll ? s * wy : 0.0, trz = roll ? s * wz : 0.0;
      tix += trx;
      tiy += try_;
      tiz += trz;
      tjx -= trx;
      tjy -= try_;
      tjz -= trz;
    } else {
      // NoRolling adds a zero torque; adding it keeps -0 + 0 = +0 as the scalar kernel does.
      tix += 0.0;
      tiy += 0.0;
      tiz += 0.0;
      tjx -= 0.0;
      tjy -= 0.0;
      tjz -= 0.0;
    }
    L.tix[l] = tix;
    L.tiy[l] = tiy;
    L.tiz[l] = tiz;
    L.tjx[l] = tjx;
    L.tjy[l] = tjy;
    L.tjz[l] = tjz;
  }
}

// The lane loop compiled for the host's widest vectors as well (picked once at load time). Without
// FMA contraction every variant does the same IEEE operations, so all give the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define TDK_DEM_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define TDK_DEM_CLONES
#endif
TDK_DEM_CLONES void hm_lanes_cdt(HmLanes& L, std::uint32_t nb, double dt) { hm_lanes_compute<true, false>(L, nb, dt); }
TDK_DEM_CLONES void hm_lanes_plain(HmLanes& L, std::uint32_t nb, double dt) {
  hm_lanes_compute<false, false>(L, nb, dt);
}
TDK_DEM_CLONES void hm_lanes_cdt_peer(HmLanes& L, std::uint32_t nb, double dt) {
  hm_lanes_compute<true, true>(L, nb, dt);
}
TDK_DEM_CLONES void hm_lanes_plain_peer(HmLanes& L, std::uint32_t nb, double dt) {
  hm_lanes_compute<false, true>(L, nb, dt);
}

/// One block with the batched Hertz-Mindlin kernel (same slots and addition order as block_forces).
template <bool kCdt, bool kPeer>
void block_forces_hm(const Model& model, State& s, std::size_t b, const WallNow* walls, Vec3* wacc) {
  const std::size_t n = s.size();
  const std::size_t nw = model.walls.size();
  const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
  const double dt = model.dt;
  const std::size_t nm = model.materials.size();
  const PairParams* pairs = model.pairs.data();

  const Vec3* X = s.x.data();
  const Vec3* V = s.v.data();
  const Vec3* W = s.w.data();
  const double* R = s.r.data();
  const double* M = s.m.data();
  const std::uint16_t* T = s.type.data();
  const std::uint32_t* row = s.nl.row.data();
  const std::uint32_t* J = s.nl.j.data();
  const std::uint32_t* slot = s.nl.w.data();
  Vec3* SH = s.nl.shear.data();
  Vec3* F = s.f.data();
  Vec3* TQ = s.t.data();

  for (std::size_t i = i0; i < i1; ++i) F[i] = TQ[i] = Vec3{};
  for (std::uint32_t q = s.nl.ovf_begin[b]; q < s.nl.ovf_begin[b + 1]; ++q) F[q] = TQ[q] = Vec3{};

  HmLanes L;
  std::uint32_t nb = 0;
  // One material pair (the usual case): its constants fill the lanes once, not per contact.
  const bool uniform = nm == 1;
  if (uniform)
    for (std::uint32_t l = 0; l < HmLanes::kLanes; ++l) {
      const PairParams& p = pairs[0];
      L.sn[l] = p.sn_coef, L.damp[l] = p.damp_coef, L.hk[l] = p.hertz_k, L.stc[l] = p.st_coef;
      L.stsn[l] = p.st_sn_sqrt, L.mu[l] = p.friction, L.mur[l] = p.rolling_friction;
    }
  std::size_t next_final = i0;  // the next row whose sums go into F, TQ
  Vec3 fi{}, ti{};              // sums of the row in progress (it may span two batches)

  // Row i is complete (its pairs and walls scattered): its sums into its slot.
  const auto finish_row = [&](std::size_t i) {
    F[i] += fi;
    TQ[i] += ti;
    fi = ti = Vec3{};
  };
  // Runs the lanes, scatters them in list order, and finishes the rows before `complete`.
  const auto flush = [&](std::size_t complete) {
    if constexpr (kCdt && kPeer)
      hm_lanes_cdt_peer(L, nb, dt);
    else if constexpr (kCdt)
      hm_lanes_cdt(L, nb, dt);
    else if constexpr (kPeer)
      hm_lanes_plain_peer(L, nb, dt);
    else
      hm_lanes_plain(L, nb, dt);
    for (std::uint32_t l = 0; l < nb; ++l) {
      while (next_final < L.row[l]) finish_row(next_final++);
      const Vec3 f{L.fx[l], L.fy[l], L.fz[l]};
      fi += f;
      ti += Vec3{L.tix[l], L.tiy[l], L.tiz[l]};
      const Vec3 tj{L.tjx[l], L.tjy[l], L.tjz[l]};
      if (L.wall[l] == 0.0) {
        const std::uint32_t sj = L.slot[l];
        F[sj] -= f;
        TQ[sj] += tj;
        SH[L.k[l]] = Vec3{L.sx[l], L.sy[l], L.sz[l]};
      } else {
        // Load on the wall (as block_forces): the reaction, its moment about the wall's pivot taken
        // at the contact point on the plane, the rolling reaction.
        const std::uint32_t q = L.slot[l];
        const WallNow& w = walls[q];
        const Vec3 xr = X[L.row[l]];
        const Vec3 xc = xr - dot(xr - w.point, w.normal) * w.normal;
        wacc[2 * q] -= f;
        wacc[2 * q + 1] += cross(xc - w.pivot, -f) + tj;
        s.wall_shear[L.k[l]] = Vec3{L.sx[l], L.sy[l], L.sz[l]};
      }
    }
    nb = 0;
    while (next_final < complete) finish_row(next_final++);
  };

  for (std::size_t i = i0; i < i1; ++i) {
    const Vec3 xi = X[i], vi = V[i], wi = W[i];
    const double ri = R[i], mi = M[i];
    const PairParams* prow = pairs + static_cast<std::size_t>(T[i]) * nm;
    // Screen row i in chunks (branch-free, clearing the history of entries that do not touch),
    // then gather the touching ones into lanes.
    for (std::uint32_t k0 = row[i]; k0 < row[i + 1]; k0 += kChunk) {
      const std::uint32_t k1 = std::min<std::uint32_t>(k0 + kChunk, row[i + 1]);
      std::uint32_t hit[kChunk];
      std::uint32_t nh = 0;
      for (std::uint32_t k = k0; k < k1; ++k) {
        const std::uint32_t j = J[k];
        const Vec3 d = xi - X[j];
        const double reach = R[j] + ri;
        const bool near = norm2(d) < reach * reach;
        hit[nh] = k;
        nh += near ? 1u : 0u;
        // An entry out of reach loses its history. Tested on the bits (no branch on `near`, which
        // would be mispredicted) and stored only when there is something to clear (rare), so the
        // history array is not rewritten every step.
        const std::uint64_t drop = static_cast<std::uint64_t>(near) - 1;
        const Vec3 sh = SH[k];
        const std::uint64_t bits = std::bit_cast<std::uint64_t>(sh.x) | std::bit_cast<std::uint64_t>(sh.y) |
                                   std::bit_cast<std::uint64_t>(sh.z);
        if ((bits & drop) != 0) [[unlikely]]
          SH[k] = Vec3{};
      }
      for (std::uint32_t h = 0; h < nh; ++h) {
        if (nb == HmLanes::kLanes) flush(i);
        const std::uint32_t k = hit[h];
        const std::uint32_t j = J[k];
        const Vec3 d = xi - X[j];
        const Vec3 vr = vi - V[j];
        L.dx[nb] = d.x, L.dy[nb] = d.y, L.dz[nb] = d.z;
        L.ri[nb] = ri, L.rj[nb] = R[j], L.mi[nb] = mi, L.mj[nb] = M[j];
        L.vx[nb] = vr.x, L.vy[nb] = vr.y, L.vz[nb] = vr.z;
        L.wix[nb] = wi.x, L.wiy[nb] = wi.y, L.wiz[nb] = wi.z;
        L.wjx[nb] = W[j].x, L.wjy[nb] = W[j].y, L.wjz[nb] = W[j].z;
        L.sx[nb] = SH[k].x, L.sy[nb] = SH[k].y, L.sz[nb] = SH[k].z;
        if (!uniform) {
          const PairParams& p = prow[T[j]];
          L.sn[nb] = p.sn_coef, L.damp[nb] = p.damp_coef, L.hk[nb] = p.hertz_k, L.stc[nb] = p.st_coef;
          L.stsn[nb] = p.st_sn_sqrt, L.mu[nb] = p.friction, L.mur[nb] = p.rolling_friction;
        }
        L.k[nb] = k, L.slot[nb] = slot[k], L.row[nb] = static_cast<std::uint32_t>(i);
        L.wall[nb] = 0.0, L.wdelta[nb] = 0.0;
        ++nb;
      }
    }
    // Plane walls this particle may touch, after its pairs (block_forces' order).
    for (std::uint32_t mask = s.nl.wall_mask[i]; mask != 0; mask &= mask - 1) {
      const std::uint32_t q = static_cast<std::uint32_t>(__builtin_ctz(mask));
      const WallNow& wl = walls[q];
      const double dist = dot(xi - wl.point, wl.normal);
      const double delta = ri - dist;
      const std::size_t iw = i * nw + q;
      if (!HertzNormal::touching(prow[wl.material], delta, ri, nullptr)) {
        s.wall_shear[iw] = Vec3{};
        continue;
      }
      if (nb == HmLanes::kLanes) flush(i);
      // As block_forces: the wall's velocity at the contact point on the plane (a turning plane:
      // v + omega x (x - pivot)) and its angular velocity.
      const Vec3 xc = xi - dist * wl.normal;
      const Vec3 vr = vi - wl.velocity_at(xc);
      const Vec3 sh = s.wall_shear[iw];
      L.dx[nb] = wl.normal.x, L.dy[nb] = wl.normal.y, L.dz[nb] = wl.normal.z;
      L.ri[nb] = ri, L.rj[nb] = 0.0, L.mi[nb] = mi, L.mj[nb] = mi;
      L.vx[nb] = vr.x, L.vy[nb] = vr.y, L.vz[nb] = vr.z;
      L.wix[nb] = wi.x, L.wiy[nb] = wi.y, L.wiz[nb] = wi.z;
      L.wjx[nb] = wl.omega.x, L.wjy[nb] = wl.omega.y, L.wjz[nb] = wl.omega.z;
      L.sx[nb] = sh.x, L.sy[nb] = sh.y, L.sz[nb] = sh.z;
      if (!uniform) {
        const PairParams& p = prow[wl.material];
        L.sn[nb] = p.sn_coef, L.damp[nb] = p.damp_coef, L.hk[nb] = p.hertz_k, L.stc[nb] = p.st_coef;
        L.stsn[nb] = p.st_sn_sqrt, L.mu[nb] = p.friction, L.mur[nb] = p.rolling_friction;
      }
      L.k[nb] = static_cast<std::uint32_t>(iw), L.slot[nb] = q, L.row[nb] = static_cast<std::uint32_t>(i);
      L.wall[nb] = 1.0, L.wdelta[nb] = delta;
      ++nb;
    }
  }
  flush(i1);
}

/// The block kernel of a combination: batched for Hertz-Mindlin (+ CDT), else the scalar one.
/// kPeer: every pair uses Conventions::kLiggghts (the scalar kernel reads each pair's own).
template <class Call, bool kPeer>
void run_block(const Model& model, State& s, std::size_t b, const WallNow* walls, Vec3* wacc) {
  if constexpr (std::is_same_v<Call, Fixed<HertzNormal, CdtRolling>>)
    block_forces_hm<true, kPeer>(model, s, b, walls, wacc);
  else if constexpr (std::is_same_v<Call, Fixed<HertzNormal, NoRolling>>)
    block_forces_hm<false, kPeer>(model, s, b, walls, wacc);
  else
    block_forces<Call>(model, s, b, walls, wacc);
}

template <class Call, bool kPeer = false>
void all_blocks(const Model& model, State& s, int threads, const WallNow* walls, std::vector<Vec3>& wacc) {
  const std::size_t nblocks = (s.size() + kBlock - 1) / kBlock;
  const std::size_t stride = 2 * model.walls.size();
  // A block is a unit any thread may take (core::parallel_chunks): the caller goes on alone when a
  // helper is descheduled, instead of waiting for it at a barrier.
  core::parallel_chunks(nblocks, threads,
                        [&](std::size_t b) { run_block<Call, kPeer>(model, s, b, walls, wacc.data() + b * stride); });
}

}  // namespace

std::vector<WallNow> walls_at(const Model& model, double t) {
  std::vector<WallNow> out;
  out.reserve(model.walls.size());
  for (const auto& w : model.walls) {
    const PlaneNow p = plane_at(w, t);
    out.push_back({p.point, p.normal, p.velocity, w.material, p.omega, p.pivot});
  }
  return out;
}

void compute_forces(const Model& model, State& s, int threads) {
  const std::size_t n = s.size();
  const std::size_t nw = model.walls.size();
  const std::size_t nblocks = (n + kBlock - 1) / kBlock;
  const std::vector<WallNow> walls = walls_at(model, static_cast<double>(s.step) * model.dt);
  std::vector<Vec3> wacc(nblocks * 2 * nw, Vec3{});

  // --- Pair and wall forces, block by block (one template instance for the whole pass) ---
  switch (model.combo) {
    case ModelCombo::kHertzNone:
      all_blocks<Fixed<HertzNormal, NoRolling>>(model, s, threads, walls.data(), wacc);
      break;
    case ModelCombo::kHertzCdt:
      all_blocks<Fixed<HertzNormal, CdtRolling>>(model, s, threads, walls.data(), wacc);
      break;
    case ModelCombo::kHertzNonePeer:
      all_blocks<Fixed<HertzNormal, NoRolling>, true>(model, s, threads, walls.data(), wacc);
      break;
    case ModelCombo::kHertzCdtPeer:
      all_blocks<Fixed<HertzNormal, CdtRolling>, true>(model, s, threads, walls.data(), wacc);
      break;
    case ModelCombo::kMixed: all_blocks<Mixed>(model, s, threads, walls.data(), wacc); break;
  }

  // --- Overflow slots into their particles, in ascending block order ---
  Vec3* F = s.f.data();
  Vec3* TQ = s.t.data();
  const std::uint32_t* orow = s.nl.ovf_row.data();
  const std::uint32_t* oslot = s.nl.ovf_slot.data();
  core::parallel_chunks(nblocks, threads, [&](std::size_t b) {
    for (std::size_t p = b * kBlock, pe = std::min<std::size_t>(n, p + kBlock); p < pe; ++p)
      for (std::uint32_t q = orow[p]; q < orow[p + 1]; ++q) {
        F[p] += F[oslot[q]];
        TQ[p] += TQ[oslot[q]];
      }
  });

  // --- Triangle-mesh walls: fixed particle chunks, loads summed in chunk order (mesh_wall.cpp) ---
  if (!model.meshes.empty()) add_mesh_wall_forces(model, s, threads);

  // --- Bonds, point loads, local damping: after every other force (bonded.cpp) ---
  add_bonded_forces(model, s, threads);

  // --- Wall loads: block partial sums in block order ---
  s.wall_force.assign(nw, Vec3{});
  s.wall_torque.assign(nw, Vec3{});
  for (std::size_t b = 0; b < nblocks; ++b)
    for (std::size_t q = 0; q < nw; ++q) {
      s.wall_force[q] += wacc[b * 2 * nw + 2 * q];
      s.wall_torque[q] += wacc[b * 2 * nw + 2 * q + 1];
    }
}

ContactOut pair_force_now(const Model& model, const State& s, std::uint32_t i, std::uint32_t k, bool& touching) {
  const std::uint32_t j = s.nl.j[k];
  const Vec3 d = s.x[i] - s.x[j];
  const double dist = norm(d);
  const double rsum = s.r[i] + s.r[j];
  const double delta = rsum - dist;
  const double r_eff = s.r[i] * s.r[j] / rsum;
  ContactAux aux = s.nl.aux.empty() ? ContactAux{} : s.nl.aux[k];
  const PairParams& p = model.pair(s.type[i], s.type[j]);
  touching = Mixed::touching(p, delta, r_eff, aux.v);
  if (!touching) return {};
  Vec3 shear = s.nl.shear[k];
  const ContactIn c{(1.0 / dist) * d, delta,  s.r[i], s.r[j], r_eff, s.m[i] * s.m[j] / (s.m[i] + s.m[j]),
                    s.v[i] - s.v[j],  s.w[i], s.w[j]};
  // dt = 0: the history is not advanced, so this is the force the last step applied (with the
  // current, full-step velocities in the dashpots).
  return Mixed::eval(p, c, 0.0, shear, aux.v);
}

double pair_energy(const PairParams& p, double delta, double r_eff, const double* aux) {
  return models_energy(p, delta, r_eff, aux);
}

bool pair_touching(const PairParams& p, double delta, double r_eff, const double* aux) {
  return Mixed::touching(p, delta, r_eff, aux);
}

}  // namespace tdk::dem

// Triangle-mesh walls in the force pass (see mesh_wall.hpp).
#include "tdk/dem/mesh_wall.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "tdk/core/parallel.hpp"
#include "tdk/dem/contact_models.hpp"
#include "tdk/dem/model.hpp"
#include "tdk/dem/state.hpp"

namespace tdk::dem {

MeshGeometry::MeshGeometry(TriangleMesh m, double cell)
    : mesh(std::move(m)), topo(build_topology(mesh)), index(mesh, cell) {
  mesh_bounds(mesh, lo, hi);
}

MeshWall make_mesh_wall(std::string name, TriangleMesh mesh, PrescribedMotion motion, int material, double cell) {
  MeshWall w;
  w.name = std::move(name);
  w.geometry = std::make_shared<const MeshGeometry>(std::move(mesh), cell);
  w.motion = std::move(motion);
  w.material = material;
  return w;
}

namespace {

// World positions of the corners of a mesh's body-frame bounds at a pose.
std::array<Vec3, 8> bounds_corners(const MeshWall& mw, const Pose& pose) {
  const MeshGeometry& g = *mw.geometry;
  std::array<Vec3, 8> c;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d b{(k & 1) ? g.hi.x() : g.lo.x(), (k & 2) ? g.hi.y() : g.lo.y(),
                            (k & 4) ? g.hi.z() : g.lo.z()};
    c[static_cast<std::size_t>(k)] = to_vec3(mw.motion.to_world(pose, b));
  }
  return c;
}

// Builds mesh q's candidate lists at the current positions and pose (MeshBroadPhase).
void build_mesh_candidates(const Model& model, const State& s, std::size_t q, const Pose& pose, double moved,
                           int threads, MeshBroadPhase::Mesh& bm) {
  const MeshWall& mw = model.meshes[q];
  const MeshGeometry& g = *mw.geometry;
  const std::size_t nm = model.materials.size(), n = s.size();
  bm.geometry = &g;
  bm.material = mw.material;
  bm.gap.resize(nm);
  double gap_max = 0.0;
  for (std::size_t a = 0; a < nm; ++a) {
    bm.gap[a] = model.pairs[a * nm + static_cast<std::size_t>(mw.material)].interaction_gap;
    gap_max = std::max(gap_max, bm.gap[a]);
  }
  bm.corners = bounds_corners(mw, pose);
  bm.moved_before = moved;
  // The skin with a margin far above rounding (1e-6 of it), so a contact at the edge of validity
  // is never lost to the last bit of a displacement.
  const double skin = model.skin * (1.0 + 1e-6);
  // A world box around the mesh's corners, grown by the largest reach, culls most particles before
  // the move into the body frame.
  Vec3 lo = bm.corners[0], hi = bm.corners[0];
  for (const Vec3& c : bm.corners) {
    lo = {std::min(lo.x, c.x), std::min(lo.y, c.y), std::min(lo.z, c.z)};
    hi = {std::max(hi.x, c.x), std::max(hi.y, c.y), std::max(hi.z, c.z)};
  }
  const double grow = s.r_max + gap_max + skin;
  lo = lo - Vec3{grow, grow, grow};
  hi = hi + Vec3{grow, grow, grow};
  // Chunk by chunk (the lists do not depend on the order of the chunks), then joined in order.
  const std::size_t nchunks = (n + kMeshChunk - 1) / kMeshChunk;
  std::vector<std::vector<int>> tris(nchunks);
  std::vector<std::uint32_t> count(n, 0);
  core::parallel_chunks(nchunks, std::max(1, threads), [&](std::size_t c) {
    std::vector<int> scratch;
    const std::size_t i1 = std::min(n, (c + 1) * kMeshChunk);
    for (std::size_t i = c * kMeshChunk; i < i1; ++i) {
      const Vec3& x = s.x[i];
      if (x.x < lo.x || x.y < lo.y || x.z < lo.z || x.x > hi.x || x.y > hi.y || x.z > hi.z) continue;
      const double radius = s.r[i] + bm.gap[s.type[i]] + skin;
      const Eigen::Vector3d xb = mw.motion.to_body(pose, to_eigen(x));
      if (((xb.array() + radius) < g.lo.array()).any() || ((xb.array() - radius) > g.hi.array()).any()) continue;
      const std::size_t before = tris[c].size();
      triangles_within(g.mesh, g.index, xb, radius, tris[c], scratch);
      count[i] = static_cast<std::uint32_t>(tris[c].size() - before);
    }
  });
  bm.start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) bm.start[i + 1] = bm.start[i] + count[i];
  bm.tris.clear();
  bm.tris.reserve(bm.start[n]);
  for (const auto& t : tris) bm.tris.insert(bm.tris.end(), t.begin(), t.end());
}

// Brings the broad phase up to date for this pass (see MeshBroadPhase).
void refresh_broad_phase(const Model& model, State& s, const std::vector<Pose>& poses, int threads) {
  MeshBroadPhase& bp = s.mesh_walls.broad;
  const std::size_t n = s.size(), nmesh = model.meshes.size(), nm = model.materials.size();
  bool valid =
      bp.nl_builds == s.nl.builds && bp.x_ref.size() == n && bp.meshes.size() == nmesh && bp.skin == model.skin;
  for (std::size_t q = 0; valid && q < nmesh; ++q) {
    const MeshBroadPhase::Mesh& bm = bp.meshes[q];
    const MeshWall& mw = model.meshes[q];
    valid = bm.geometry == mw.geometry.get() && bm.material == mw.material && bm.gap.size() == nm &&
            bm.start.size() == n + 1;
    for (std::size_t a = 0; valid && a < nm; ++a)
      valid = bm.gap[a] == model.pairs[a * nm + static_cast<std::size_t>(mw.material)].interaction_gap;
  }
  double moved = 0.0;
  if (valid) {
    double d2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) d2 = std::max(d2, norm2(s.x[i] - bp.x_ref[i]));
    moved = std::sqrt(d2);
  }
  if (!valid || 2.0 * moved > model.skin) {
    bp.nl_builds = s.nl.builds;
    bp.skin = model.skin;
    bp.x_ref = s.x;
    bp.meshes.resize(nmesh);
    for (std::size_t q = 0; q < nmesh; ++q) build_mesh_candidates(model, s, q, poses[q], 0.0, threads, bp.meshes[q]);
    ++bp.full_builds;
    return;
  }
  for (std::size_t q = 0; q < nmesh; ++q) {
    MeshBroadPhase::Mesh& bm = bp.meshes[q];
    const std::array<Vec3, 8> now = bounds_corners(model.meshes[q], poses[q]);
    double m2 = 0.0;
    for (std::size_t k = 0; k < 8; ++k) m2 = std::max(m2, norm2(now[k] - bm.corners[k]));
    if (moved + bm.moved_before + std::sqrt(m2) > model.skin) {
      build_mesh_candidates(model, s, q, poses[q], moved, threads, bm);
      ++bp.mesh_builds;
    }
  }
}

// What one chunk of particles produced: new histories (keys distinct per particle, so their
// merge order does not matter) and its share of every mesh's load.
struct ChunkOut {
  std::vector<std::pair<std::uint64_t, std::vector<MeshContactHistory>>> history;
  std::vector<Vec3> force, torque;  // per mesh
  long contacts = 0;
};
}  // namespace

void add_mesh_wall_forces(const Model& model, State& s, int threads) {
  const std::vector<MeshWall>& meshes = model.meshes;
  const std::vector<PairParams>& pairs = model.pairs;
  const std::size_t nm = model.materials.size();
  const double dt = model.dt, t = static_cast<double>(s.step) * dt;
  const std::vector<Vec3>&x = s.x, &v = s.v, &w = s.w;
  const std::vector<double>&r = s.r, &m = s.m;
  const std::vector<std::uint16_t>& type = s.type;
  const std::vector<std::uint32_t>& id = s.id;
  std::vector<Vec3>&f = s.f, &tq = s.t;
  MeshWallState& st = s.mesh_walls;
  const std::size_t nmesh = meshes.size();
  st.force.assign(nmesh, Vec3{});
  st.torque.assign(nmesh, Vec3{});
  st.contacts = 0;
  if (nmesh == 0) return;
  const double cos_match = std::cos(30.0 * std::numbers::pi / 180.0);

  // --- Poses, once per pass ---
  std::vector<Pose> poses(nmesh);
  std::vector<Vec3> pivots(nmesh), omegas(nmesh);
  for (std::size_t q = 0; q < nmesh; ++q) {
    poses[q] = meshes[q].motion.at(t);
    pivots[q] = to_vec3(meshes[q].motion.pivot() + poses[q].translation);
    omegas[q] = to_vec3(poses[q].omega);
  }

  // --- Broad phase: each particle's candidate triangles per mesh ---
  refresh_broad_phase(model, s, poses, threads);
  const MeshBroadPhase& bp = st.broad;

  // --- Contacts chunk by chunk: each chunk writes only its particles' f, tq and its ChunkOut ---
  const std::size_t n = x.size();
  const std::size_t nchunks = (n + kMeshChunk - 1) / kMeshChunk;
  std::vector<ChunkOut> out(nchunks);
  const auto& old_history = st.history;
  auto run_chunk = [&](std::size_t c) {
    ChunkOut& co = out[c];
    co.force.assign(nmesh, Vec3{});
    co.torque.assign(nmesh, Vec3{});
    std::vector<MeshContact> hits;
    const std::size_t i1 = std::min(n, (c + 1) * kMeshChunk);
    for (std::size_t i = c * kMeshChunk; i < i1; ++i)
      for (std::size_t q = 0; q < nmesh; ++q) {
        const std::vector<std::uint32_t>& cand = bp.meshes[q].start;
        if (cand[i + 1] == cand[i]) continue;  // no triangle within reach and skin
        const MeshWall& mw = meshes[q];
        const MeshGeometry& g = *mw.geometry;
        const Pose& pose = poses[q];
        const PairParams& p = pairs[static_cast<std::size_t>(type[i]) * nm + static_cast<std::size_t>(mw.material)];
        // Contacts are sought out to the pair's gap (a JKR neck acts at negative overlap).
        const double reach = r[i] + p.interaction_gap;
        // Into the body frame; a quick reject on the mesh bounds grown by the reach.
        const Eigen::Vector3d xb = mw.motion.to_body(pose, to_eigen(x[i]));
        if (((xb.array() + reach) < g.lo.array()).any() || ((xb.array() - reach) > g.hi.array()).any()) continue;
        sphere_mesh_contacts(g.mesh, g.topo, bp.meshes[q].tris, cand[i], cand[i + 1], xb, reach, hits);
        if (hits.empty()) continue;
        const std::uint64_t key = (static_cast<std::uint64_t>(id[i]) << 16) | q;
        const auto old = old_history.find(key);
        std::vector<MeshContactHistory> mine;
        for (const MeshContact& mc : hits) {
          const double overlap = r[i] - (xb - mc.point).norm();
          const Vec3 nrm = to_vec3(pose.rotation * mc.normal);
          const Vec3 xc = to_vec3(mw.motion.to_world(pose, mc.point));
          // History of the old contact with the closest normal, if any is close.
          MeshContactHistory h{nrm, {}, {}};
          if (old != old_history.end()) {
            double best = cos_match;
            for (const auto& o : old->second) {
              const double d = dot(o.normal, nrm);
              if (d > best) {
                best = d;
                h.shear = o.shear;
                h.aux = o.aux;
              }
            }
          }
          if (!models_touching(p, overlap, r[i], h.aux.v)) continue;
          const Vec3 vw = to_vec3(mw.motion.point_velocity(pose, to_eigen(xc)));
          const ContactIn in{nrm, overlap, r[i], 0.0, r[i], m[i], v[i] - vw, w[i], omegas[q]};
          const ContactOut o = models_contact(p, in, dt, h.shear, h.aux.v);
          f[i] += o.f;
          tq[i] += o.t_i;
          // The reaction on the mesh at the contact point, about its moving pivot, plus the rolling reaction.
          co.force[q] -= o.f;
          co.torque[q] += cross(xc - pivots[q], -o.f) + o.t_j;
          ++co.contacts;
          h.normal = nrm;
          mine.push_back(h);
        }
        if (!mine.empty()) co.history.emplace_back(key, std::move(mine));
      }
  };
  const int nt = std::max(1, threads);
  if (nt > 1 && nchunks > 1) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (std::size_t c = 0; c < nchunks; ++c) run_chunk(c);
  } else {
    for (std::size_t c = 0; c < nchunks; ++c) run_chunk(c);
  }

  // --- Loads in chunk order; the new histories replace the old ---
  decltype(st.history) next;
  for (ChunkOut& co : out) {
    for (std::size_t q = 0; q < nmesh; ++q) {
      st.force[q] += co.force[q];
      st.torque[q] += co.torque[q];
    }
    st.contacts += co.contacts;
    for (auto& [key, hs] : co.history) next.emplace(key, std::move(hs));
  }
  st.history.swap(next);
}

}  // namespace tdk::dem

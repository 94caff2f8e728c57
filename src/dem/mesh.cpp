// Triangle-mesh topology, closedness, winding number and sphere–triangle contacts (see mesh.hpp).
#include "tdk/dem/mesh.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

#include "tdk/core/error.hpp"

namespace tdk::dem {

using Eigen::Vector3d;

MeshTopology build_topology(const TriangleMesh& mesh) {
  MeshTopology t;
  const std::size_t nt = mesh.triangles.size();
  t.triangle_edges.resize(nt);
  t.normals.resize(nt);
  t.areas.resize(nt);
  std::map<std::pair<int, int>, int> edge_id;
  for (std::size_t k = 0; k < nt; ++k) {
    const auto& tri = mesh.triangles[k];
    // Normal and area from the cross product of two sides.
    const Vector3d c =
        (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]).cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    const double n2 = c.norm();
    t.areas[k] = 0.5 * n2;
    t.normals[k] = n2 > 0.0 ? Vector3d(c / n2) : Vector3d::Zero();
    // Edges, numbered in the order first met.
    for (int e = 0; e < 3; ++e) {
      const int a = tri[e], b = tri[(e + 1) % 3];
      const auto key = std::minmax(a, b);
      auto [it, fresh] = edge_id.try_emplace({key.first, key.second}, static_cast<int>(t.edges.size()));
      if (fresh) {
        t.edges.push_back({key.first, key.second});
        t.edge_triangles.push_back({-1, -1});
        t.edge_use_count.push_back(0);
      }
      const int id = it->second;
      t.triangle_edges[k][e] = id;
      auto& owners = t.edge_triangles[id];
      if (t.edge_use_count[id] < 2) owners[t.edge_use_count[id]] = static_cast<int>(k);
      ++t.edge_use_count[id];
    }
  }
  // Triangles around each vertex (CSR).
  t.vertex_triangle_start.assign(mesh.vertices.size() + 1, 0);
  for (const auto& tri : mesh.triangles)
    for (int v : tri) ++t.vertex_triangle_start[v + 1];
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) t.vertex_triangle_start[v + 1] += t.vertex_triangle_start[v];
  t.vertex_triangle_ids.resize(t.vertex_triangle_start.back());
  std::vector<int> fill(t.vertex_triangle_start.begin(), t.vertex_triangle_start.end() - 1);
  for (std::size_t k = 0; k < nt; ++k)
    for (int v : mesh.triangles[k]) t.vertex_triangle_ids[fill[v]++] = static_cast<int>(k);
  return t;
}

int weld_vertices(TriangleMesh& mesh, double tolerance) {
  // Snap to a grid of spacing `tolerance` (or exact coordinates) and merge equal keys; first come keeps.
  std::map<std::tuple<double, double, double>, int> seen;
  std::vector<int> remap(mesh.vertices.size());
  std::vector<Vector3d> kept;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vector3d& v = mesh.vertices[i];
    const auto key = tolerance > 0.0 ? std::make_tuple(std::round(v.x() / tolerance), std::round(v.y() / tolerance),
                                                       std::round(v.z() / tolerance))
                                     : std::make_tuple(v.x(), v.y(), v.z());
    auto [it, fresh] = seen.try_emplace(key, static_cast<int>(kept.size()));
    if (fresh) kept.push_back(v);
    remap[i] = it->second;
  }
  int dropped = 0;
  std::vector<std::array<int, 3>> tris;
  tris.reserve(mesh.triangles.size());
  for (auto tri : mesh.triangles) {
    for (int& v : tri) v = remap[v];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      ++dropped;
      continue;
    }
    tris.push_back(tri);
  }
  mesh.vertices = std::move(kept);
  mesh.triangles = std::move(tris);
  return dropped;
}

std::string ClosedCheck::message() const {
  if (closed) return "closed";
  std::string s;
  auto add = [&](int n, const char* what) {
    if (n == 0) return;
    if (!s.empty()) s += ", ";
    s += fmt::format("{} {}", n, what);
  };
  add(boundary_edges, boundary_edges == 1 ? "boundary edge (a hole)" : "boundary edges (holes)");
  add(non_manifold_edges, "edges shared by more than two triangles");
  add(misoriented_edges, "edges between triangles of opposite orientation");
  const Vector3d& m = first_bad_edge_midpoint;
  s += fmt::format("; first at ({:.4g}, {:.4g}, {:.4g}) mm", m.x() * 1e3, m.y() * 1e3, m.z() * 1e3);
  return s;
}

ClosedCheck check_closed(const TriangleMesh& mesh, const MeshTopology& topo) {
  ClosedCheck c;
  for (std::size_t e = 0; e < topo.edges.size(); ++e) {
    bool bad = false;
    const int uses = topo.edge_use_count[e];
    if (uses == 1) {
      ++c.boundary_edges;
      bad = true;
    } else if (uses > 2) {
      ++c.non_manifold_edges;
      bad = true;
    } else {
      // Consistent orientation: the two triangles traverse the edge in opposite directions.
      auto direction = [&](int tri) {
        const auto& t = mesh.triangles[tri];
        for (int k = 0; k < 3; ++k)
          if (t[k] == topo.edges[e][0]) return t[(k + 1) % 3] == topo.edges[e][1] ? 1 : -1;
        return 0;
      };
      if (direction(topo.edge_triangles[e][0]) == direction(topo.edge_triangles[e][1])) {
        ++c.misoriented_edges;
        bad = true;
      }
    }
    if (bad && c.closed) {
      c.closed = false;
      c.first_bad_edge_midpoint = 0.5 * (mesh.vertices[topo.edges[e][0]] + mesh.vertices[topo.edges[e][1]]);
    }
  }
  if (mesh.triangles.empty()) c.closed = false;
  return c;
}

void require_closed(const TriangleMesh& mesh, const MeshTopology& topo, const std::string& key) {
  const ClosedCheck c = check_closed(mesh, topo);
  if (c.closed) return;
  Problem p;
  p.file = mesh.name;
  p.key = key;
  p.message = mesh.triangles.empty() ? "the mesh has no triangles, a closed mesh is needed here"
                                     : "the mesh is not closed: " + c.message();
  p.hint = "close the surface in the CAD tool (or repair it, e.g. with meshlab/admesh) before using it as a volume";
  throw InputError(p);
}

double mesh_volume(const TriangleMesh& mesh) {
  double v = 0.0;
  for (const auto& t : mesh.triangles) v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  return v / 6.0;
}

double winding_number(const TriangleMesh& mesh, const Vector3d& p) {
  // Sum of signed solid angles: tan(Omega/2) = a.(b x c) / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|).
  double omega = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vector3d a = mesh.vertices[t[0]] - p, b = mesh.vertices[t[1]] - p, c = mesh.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    omega += 2.0 * std::atan2(num, den);
  }
  return omega / (4.0 * std::numbers::pi);
}

void mesh_bounds(const TriangleMesh& mesh, Vector3d& lo, Vector3d& hi) {
  lo = Vector3d::Constant(INFINITY);
  hi = Vector3d::Constant(-INFINITY);
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
}

void transform(TriangleMesh& mesh, const Eigen::Matrix3d& rotation, const Vector3d& translation) {
  for (auto& v : mesh.vertices) v = rotation * v + translation;
}

ClosestPoint closest_point_on_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  // Voronoi regions of the vertices, then edges, then the face (Ericson 2005, Real-Time Collision
  // Detection, §5.1.5). Edge locals: 0 = ab, 1 = bc, 2 = ca.
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Feature::kVertex, 0};
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Feature::kVertex, 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + ab * (d1 / (d1 - d3)), Feature::kEdge, 0};
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Feature::kVertex, 2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + ac * (d2 / (d2 - d6)), Feature::kEdge, 2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return {b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), Feature::kEdge, 1};
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), Feature::kFace, 0};
}

MeshIndex::MeshIndex(const TriangleMesh& mesh, double cell) {
  Vector3d lo, hi;
  mesh_bounds(mesh, lo, hi);
  const std::size_t nt = mesh.triangles.size();
  tri_lo_.resize(nt);
  tri_hi_.resize(nt);
  double mean_edge = 0.0;
  for (std::size_t k = 0; k < nt; ++k) {
    const auto& t = mesh.triangles[k];
    tri_lo_[k] = mesh.vertices[t[0]].cwiseMin(mesh.vertices[t[1]]).cwiseMin(mesh.vertices[t[2]]);
    tri_hi_[k] = mesh.vertices[t[0]].cwiseMax(mesh.vertices[t[1]]).cwiseMax(mesh.vertices[t[2]]);
    mean_edge += (tri_hi_[k] - tri_lo_[k]).maxCoeff();
  }
  if (nt == 0) return;
  mean_edge /= static_cast<double>(nt);
  const Vector3d ext = (hi - lo).cwiseMax(1e-12);
  cell_ = cell > 0.0 ? cell : std::max(mean_edge, ext.maxCoeff() / 64.0);
  // Cap the grid at about 2^21 cells so a fine cell on a large mesh stays in memory.
  while ((ext / cell_).array().ceil().prod() > 2.0e6) cell_ *= 1.5;
  lo_ = lo;
  for (int d = 0; d < 3; ++d) dims_[d] = std::max(1, static_cast<int>(std::ceil(ext[d] / cell_)));
  const std::size_t ncell = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  // Two passes (count, fill) into a CSR layout.
  std::vector<int> count(ncell + 1, 0);
  auto range = [&](std::size_t k, std::array<int, 3>& a, std::array<int, 3>& b) {
    for (int d = 0; d < 3; ++d) {
      a[d] = std::clamp(static_cast<int>(std::floor((tri_lo_[k][d] - lo_[d]) / cell_)), 0, dims_[d] - 1);
      b[d] = std::clamp(static_cast<int>(std::floor((tri_hi_[k][d] - lo_[d]) / cell_)), 0, dims_[d] - 1);
    }
  };
  auto cell_id = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * dims_[1] + j) * dims_[0] + i; };
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      start_.assign(ncell + 1, 0);
      for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] = start_[c] + count[c];
      ids_.resize(start_[ncell]);
      fill.assign(start_.begin(), start_.end() - 1);
    }
    for (std::size_t t = 0; t < nt; ++t) {
      std::array<int, 3> a, b;
      range(t, a, b);
      for (int k = a[2]; k <= b[2]; ++k)
        for (int j = a[1]; j <= b[1]; ++j)
          for (int i = a[0]; i <= b[0]; ++i) {
            if (pass == 0)
              ++count[cell_id(i, j, k)];
            else
              ids_[fill[cell_id(i, j, k)]++] = static_cast<int>(t);
          }
    }
  }
}

void MeshIndex::candidates(const Vector3d& p, double radius, std::vector<int>& out) const {
  if (start_.empty()) return;
  std::array<int, 3> a, b;
  for (int d = 0; d < 3; ++d) {
    const double l = (p[d] - radius - lo_[d]) / cell_, h = (p[d] + radius - lo_[d]) / cell_;
    if (h < 0.0 || l >= dims_[d]) return;  // outside the grid entirely
    a[d] = std::clamp(static_cast<int>(std::floor(l)), 0, dims_[d] - 1);
    b[d] = std::clamp(static_cast<int>(std::floor(h)), 0, dims_[d] - 1);
  }
  const std::size_t first = out.size();
  for (int k = a[2]; k <= b[2]; ++k)
    for (int j = a[1]; j <= b[1]; ++j)
      for (int i = a[0]; i <= b[0]; ++i) {
        const std::size_t c = (static_cast<std::size_t>(k) * dims_[1] + j) * dims_[0] + i;
        for (int s = start_[c]; s < start_[c + 1]; ++s) {
          const int t = ids_[s];
          if (((p.array() + radius) < tri_lo_[t].array()).any() || ((p.array() - radius) > tri_hi_[t].array()).any())
            continue;
          out.push_back(t);
        }
      }
  // A triangle spanning several cells is met once per cell: sort and unique the new tail.
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
}

void sphere_mesh_contacts(const TriangleMesh& mesh, const MeshTopology& topo, const MeshIndex& index, const Vector3d& p,
                          double r, std::vector<MeshContact>& out, std::vector<int>& scratch) {
  scratch.clear();
  index.candidates(p, r, scratch);
  sphere_mesh_contacts(mesh, topo, scratch, 0, scratch.size(), p, r, out);
}

void triangles_within(const TriangleMesh& mesh, const MeshIndex& index, const Vector3d& p, double radius,
                      std::vector<int>& out, std::vector<int>& scratch) {
  scratch.clear();
  index.candidates(p, radius, scratch);  // ascending, unique
  for (const int t : scratch) {
    const auto& tri = mesh.triangles[t];
    const ClosestPoint cp =
        closest_point_on_triangle(p, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
    if ((p - cp.point).squaredNorm() <= radius * radius) out.push_back(t);
  }
}

void sphere_mesh_contacts(const TriangleMesh& mesh, const MeshTopology& topo, const std::vector<int>& candidates,
                          std::size_t first, std::size_t last, const Vector3d& p, double r,
                          std::vector<MeshContact>& out) {
  out.clear();
  // Closest point of every candidate triangle within reach; `same_point_on` finds a triangle's by
  // linear search (a sphere meets a handful of triangles).
  std::vector<MeshContact>& hits = out;
  for (std::size_t k = first; k < last; ++k) {
    const int t = candidates[k];
    const auto& tri = mesh.triangles[t];
    const ClosestPoint cp =
        closest_point_on_triangle(p, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
    const Vector3d d = p - cp.point;
    const double dist2 = d.squaredNorm();
    if (dist2 >= r * r) continue;
    MeshContact c;
    c.feature = cp.feature;
    c.triangle = t;
    c.index = cp.feature == Feature::kFace   ? t
              : cp.feature == Feature::kEdge ? topo.triangle_edges[t][cp.local]
                                             : tri[cp.local];
    c.point = cp.point;
    const double dist = std::sqrt(dist2);
    c.normal = dist > 1e-14 * r ? Vector3d(d / dist) : topo.normals[t];  // centre on the surface: face normal
    c.overlap = r - dist;
    hits.push_back(c);
  }
  const double tol2 = 1e-16 * r * r;  // points 1e-8 r apart are the same point
  auto same_point_on = [&](int tri, const Vector3d& q) {
    for (const auto& h : hits)
      if (h.triangle == tri) return (h.point - q).squaredNorm() <= tol2;
    return false;  // out of reach: cannot happen for a triangle containing q, treat as closer
  };
  // Keep local minima: every triangle sharing the edge or vertex has its closest point there too.
  std::vector<MeshContact> kept;
  kept.reserve(hits.size());
  for (const auto& c : hits) {
    bool local_min = true;
    if (c.feature == Feature::kEdge) {
      for (int tri : topo.edge_triangles[c.index])
        if (tri >= 0 && !same_point_on(tri, c.point)) local_min = false;
    } else if (c.feature == Feature::kVertex) {
      for (int s = topo.vertex_triangle_start[c.index]; s < topo.vertex_triangle_start[c.index + 1]; ++s)
        if (!same_point_on(topo.vertex_triangle_ids[s], c.point)) local_min = false;
    }
    if (local_min) kept.push_back(c);
  }
  // One contact per point, in key order (faces, then edges, then vertices; deterministic).
  std::sort(kept.begin(), kept.end(), [](const MeshContact& a, const MeshContact& b) {
    return a.key() != b.key() ? a.key() < b.key() : a.triangle < b.triangle;
  });
  out.clear();
  for (const auto& c : kept) {
    const bool dup = std::any_of(out.begin(), out.end(),
                                 [&](const MeshContact& k) { return (k.point - c.point).squaredNorm() <= tol2; });
    if (!dup) out.push_back(c);
  }
}

}  // namespace tdk::dem

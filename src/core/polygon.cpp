// Plane polygons: simplicity by a sweep over x-extents, triangulation by ear clipping (Eberly 2002).
#include "tdk/core/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "tdk/core/error.hpp"

namespace tdk {

// Helpers in a named namespace: src/core is one unity build, and these names are common.
namespace polygon_impl {

// Twice the signed area of the triangle (a, b, c): > 0 when c lies left of a→b.
double orient(const Point2& a, const Point2& b, const Point2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

// Whether segments ab and cd share a point (endpoints and collinear overlaps included).
bool segments_touch(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a), d4 = orient(c, d, b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const Point2& p, const Point2& q, const Point2& r) {  // r on pq, given collinear
    return std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) && std::min(p[1], q[1]) <= r[1] &&
           r[1] <= std::max(p[1], q[1]);
  };
  return (d1 == 0 && on(a, b, c)) || (d2 == 0 && on(a, b, d)) || (d3 == 0 && on(c, d, a)) || (d4 == 0 && on(c, d, b));
}

// A vertex of the ring being clipped: a doubly linked list over `Node`s; a bridge duplicates two.
struct Node {
  Point2 p;
  std::uint32_t id;  // the vertex number in the output
  std::uint32_t prev = 0, next = 0;
  bool removed = false;
};

class EarClipper {
 public:
  EarClipper(const Ring& outer, const std::vector<Ring>& holes) {
    // Outer ring counter-clockwise, holes clockwise; ids in the caller's numbering either way.
    std::uint32_t base = 0;
    const std::uint32_t start = add_ring(outer, base, true);
    base += static_cast<std::uint32_t>(outer.size());
    std::vector<std::uint32_t> hole_start;
    for (const Ring& h : holes) {
      hole_start.push_back(add_ring(h, base, false));
      base += static_cast<std::uint32_t>(h.size());
    }
    start_ = start;
    // Holes from the rightmost leftwards, so that a later bridge may pass through an earlier hole's.
    std::vector<std::uint32_t> rightmost;
    for (std::uint32_t s : hole_start) rightmost.push_back(rightmost_of(s));
    std::vector<std::size_t> order(holes.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return n_[rightmost[a]].p[0] > n_[rightmost[b]].p[0]; });
    for (std::size_t k : order) bridge(rightmost[k]);
    build_grid();
  }

  std::vector<std::array<std::uint32_t, 3>> run() {
    std::vector<std::array<std::uint32_t, 3>> tri;
    std::size_t left = 0;
    for (const Node& q : n_) left += !q.removed;
    std::uint32_t ear = start_, stop = ear;
    bool degenerate = false;  // second pass: straight vertices (zero-area ears)
    while (left > 2) {
      const std::uint32_t a = n_[ear].prev, c = n_[ear].next;
      if (degenerate ? is_straight(ear) : is_ear(ear)) {
        tri.push_back({n_[a].id, n_[ear].id, n_[c].id});
        n_[a].next = c;
        n_[c].prev = a;
        n_[ear].removed = true;
        --left;
        ear = n_[c].next;  // skipping one spreads the ears round the ring
        stop = ear;
        degenerate = false;
        continue;
      }
      ear = c;
      if (ear == stop) {
        if (degenerate)
          throw RuntimeError(
              fmt::format("triangulate: no ear among the {} vertices left; the rings are not a "
                          "simple polygon with holes inside",
                          left));
        degenerate = true;
      }
    }
    return tri;
  }

 private:
  std::uint32_t add_ring(const Ring& r, std::uint32_t base, bool ccw) {
    const std::size_t m = r.size();
    if (m < 3) throw RuntimeError("triangulate: a ring has fewer than 3 points");
    const bool reverse = (ring_area2(r) > 0) != ccw;
    const auto first = static_cast<std::uint32_t>(n_.size());
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t j = reverse ? m - 1 - k : k;
      Node q;
      q.p = r[j];
      q.id = base + static_cast<std::uint32_t>(j);
      q.prev = first + static_cast<std::uint32_t>((k + m - 1) % m);
      q.next = first + static_cast<std::uint32_t>((k + 1) % m);
      n_.push_back(q);
    }
    return first;
  }

  std::uint32_t rightmost_of(std::uint32_t s) const {
    std::uint32_t best = s, q = s;
    do {
      if (n_[q].p[0] > n_[best].p[0] || (n_[q].p[0] == n_[best].p[0] && n_[q].p[1] < n_[best].p[1])) best = q;
      q = n_[q].next;
    } while (q != s);
    return best;
  }

  bool reflex_or_straight(std::uint32_t q) const { return orient(n_[n_[q].prev].p, n_[q].p, n_[n_[q].next].p) <= 0; }

  // Whether the segment from vertex a towards point b leaves a into the polygon's interior.
  bool locally_inside(std::uint32_t a, const Point2& b) const {
    const Point2& pa = n_[a].p;
    const Point2& pp = n_[n_[a].prev].p;
    const Point2& pn = n_[n_[a].next].p;
    if (orient(pp, pa, pn) > 0) return orient(pa, pn, b) >= 0 && orient(pa, b, pp) >= 0;  // convex
    return orient(pa, pn, b) >= 0 || orient(pa, b, pp) >= 0;                              // reflex
  }

  // Joins the hole whose rightmost vertex is h to the outer ring: a ray from h towards +x meets
  // the ring's nearest edge; its right end is visible from h unless a reflex vertex lies in the
  // triangle (h, hit, end), in which case the one of those seen at the smallest angle is taken.
  void bridge(std::uint32_t h) {
    const double hx = n_[h].p[0], hy = n_[h].p[1];
    double qx = HUGE_VAL;
    bool found = false;
    std::uint32_t m = 0, q = start_;
    do {
      const Point2& a = n_[q].p;
      const Point2& b = n_[n_[q].next].p;
      // Edges going up (counter-clockwise ring: the interior on their left, h on it).
      if (a[1] <= hy && hy <= b[1] && a[1] != b[1]) {
        const double x = a[0] + (hy - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
        if (x >= hx && x < qx) {
          qx = x;
          m = a[0] > b[0] ? q : n_[q].next;
          found = true;
        }
      }
      q = n_[q].next;
    } while (q != start_);
    if (!found) throw RuntimeError("triangulate: a hole is not inside the outer ring");
    if (qx > hx) {
      const Point2 hit{qx, hy}, hp{hx, hy};
      const Point2 mp = n_[m].p;
      double tan_min = HUGE_VAL;
      const std::uint32_t stop = m;
      q = m;
      do {
        const Point2& p = n_[q].p;
        if (p[0] >= hx && p[0] <= mp[0] && p[0] != hx && q != m) {
          // p in the triangle (h, hit, m), in either orientation.
          const double o1 = orient(hp, hit, p), o2 = orient(hit, mp, p), o3 = orient(mp, hp, p);
          const bool inside = (o1 >= 0 && o2 >= 0 && o3 >= 0) || (o1 <= 0 && o2 <= 0 && o3 <= 0);
          if (inside && locally_inside(q, n_[h].p)) {
            const double t = std::abs(hy - p[1]) / (p[0] - hx);
            if (t < tan_min || (t == tan_min && p[0] < n_[m].p[0])) {
              m = q;
              tan_min = t;
            }
          }
        }
        q = n_[q].next;
      } while (q != stop);
    }
    // Split: m → h → (the hole) → h' → m' → m's old next.
    Node m2 = n_[m], h2 = n_[h];
    const auto im2 = static_cast<std::uint32_t>(n_.size()), ih2 = im2 + 1;
    const std::uint32_t mn = n_[m].next, hp = n_[h].prev;
    n_[m].next = h;
    n_[h].prev = m;
    m2.next = mn;
    m2.prev = ih2;
    h2.next = im2;
    h2.prev = hp;
    n_.push_back(m2);
    n_.push_back(h2);
    n_[mn].prev = im2;
    n_[hp].next = ih2;
  }

  void build_grid() {
    lo_ = {HUGE_VAL, HUGE_VAL};
    Point2 hi{-HUGE_VAL, -HUGE_VAL};
    for (const Node& q : n_)
      for (int d = 0; d < 2; ++d) lo_[d] = std::min(lo_[d], q.p[d]), hi[d] = std::max(hi[d], q.p[d]);
    const double w = std::max(hi[0] - lo_[0], 1e-300), h = std::max(hi[1] - lo_[1], 1e-300);
    // About one vertex per cell on the ring's band: cells of the mean edge length's order.
    const double cell = std::max(std::sqrt(w * h / static_cast<double>(n_.size())), 1e-300);
    nx_ = std::clamp(static_cast<int>(w / cell) + 1, 1, 4096);
    ny_ = std::clamp(static_cast<int>(h / cell) + 1, 1, 4096);
    sx_ = nx_ / w;
    sy_ = ny_ / h;
    cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
    for (std::uint32_t k = 0; k < n_.size(); ++k) cells_[cell_of(n_[k].p[0], n_[k].p[1])].push_back(k);
  }
  int cx(double x) const { return std::clamp(static_cast<int>((x - lo_[0]) * sx_), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>((y - lo_[1]) * sy_), 0, ny_ - 1); }
  std::size_t cell_of(double x, double y) const {
    return static_cast<std::size_t>(cy(y)) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(cx(x));
  }

  // A convex vertex whose triangle holds no reflex vertex of the ring (bridge copies that sit on a
  // corner of the triangle do not count).
  bool is_ear(std::uint32_t b) const {
    const std::uint32_t a = n_[b].prev, c = n_[b].next;
    const Point2 &pa = n_[a].p, &pb = n_[b].p, &pc = n_[c].p;
    if (orient(pa, pb, pc) <= 0) return false;
    const int x0 = cx(std::min({pa[0], pb[0], pc[0]})), x1 = cx(std::max({pa[0], pb[0], pc[0]}));
    const int y0 = cy(std::min({pa[1], pb[1], pc[1]})), y1 = cy(std::max({pa[1], pb[1], pc[1]}));
    for (int j = y0; j <= y1; ++j)
      for (int i = x0; i <= x1; ++i)
        for (std::uint32_t q :
             cells_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)]) {
          const Node& v = n_[q];
          if (v.removed || q == a || q == b || q == c) continue;
          if (v.p == pa || v.p == pb || v.p == pc) continue;
          if (orient(pa, pb, v.p) >= 0 && orient(pb, pc, v.p) >= 0 && orient(pc, pa, v.p) >= 0 && reflex_or_straight(q))
            return false;
        }
    return true;
  }

  // A vertex on a straight line with its neighbours (to rounding: sin of the turn below 1e-9), cut
  // as a triangle of zero area when no proper ear is left.
  bool is_straight(std::uint32_t b) const {
    const Point2 &pa = n_[n_[b].prev].p, &pb = n_[b].p, &pc = n_[n_[b].next].p;
    const double la = std::hypot(pb[0] - pa[0], pb[1] - pa[1]), lc = std::hypot(pc[0] - pb[0], pc[1] - pb[1]);
    return std::abs(orient(pa, pb, pc)) <= 1e-9 * la * lc;
  }

  std::vector<Node> n_;
  std::uint32_t start_ = 0;
  Point2 lo_{};
  int nx_ = 1, ny_ = 1;
  double sx_ = 1.0, sy_ = 1.0;
  std::vector<std::vector<std::uint32_t>> cells_;
};

}  // namespace polygon_impl

double ring_area2(const Ring& r) {
  double a = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const Point2& p = r[k];
    const Point2& q = r[(k + 1) % r.size()];
    a += p[0] * q[1] - p[1] * q[0];
  }
  return a;
}

bool rings_are_simple(const std::vector<Ring>& rings) {
  struct Edge {
    const Point2 *a, *b;
    std::size_t ring, k, m;  // ring, index, ring size
    double lo, hi;
  };
  std::vector<Edge> e;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const std::size_t m = rings[r].size();
    if (m < 3) return false;
    for (std::size_t k = 0; k < m; ++k) {
      const Point2 &a = rings[r][k], &b = rings[r][(k + 1) % m];
      e.push_back({&a, &b, r, k, m, std::min(a[0], b[0]), std::max(a[0], b[0])});
    }
  }
  std::sort(e.begin(), e.end(), [](const Edge& x, const Edge& y) { return x.lo < y.lo; });
  for (std::size_t i = 0; i < e.size(); ++i)
    for (std::size_t j = i + 1; j < e.size() && e[j].lo <= e[i].hi; ++j) {
      const Edge &f = e[i], &g = e[j];
      if (f.ring == g.ring && ((f.k + 1) % f.m == g.k || (g.k + 1) % g.m == f.k)) {
        // Neighbours share one vertex; they touch elsewhere only when they fold back on each other.
        const Point2& shared = (f.k + 1) % f.m == g.k ? *f.b : *f.a;
        const Point2& fo = &shared == f.a ? *f.b : *f.a;
        const Point2& go = &shared == g.a ? *g.b : *g.a;
        if (polygon_impl::orient(shared, fo, go) == 0 &&
            (fo[0] - shared[0]) * (go[0] - shared[0]) + (fo[1] - shared[1]) * (go[1] - shared[1]) > 0)
          return false;
        continue;
      }
      if (polygon_impl::segments_touch(*f.a, *f.b, *g.a, *g.b)) return false;
    }
  return true;
}

std::vector<std::array<std::uint32_t, 3>> triangulate(const Ring& outer, const std::vector<Ring>& holes) {
  return polygon_impl::EarClipper(outer, holes).run();
}

}  // namespace tdk

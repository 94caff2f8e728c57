#include "tdk/gears/generation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"

namespace tdk::gears {

namespace {

using tdk::units::kNaN;
using tdk::units::kPi;

P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.y + b.y}; }
P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
P2 operator*(double k, P2 a) { return {k * a.x, k * a.y}; }
double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
double dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }
double norm(P2 a) { return std::hypot(a.x, a.y); }

// A cutter point in its own frame: position, outward normal of the cutter's material, the height
// tag of a flank point (NaN elsewhere) and the side of the tooth (−1 lower-s half, +1 upper-s half).
struct ToolPoint {
  P2 q, n;
  double tag = kNaN;
  int side = 0;
};

// A vertex of a generated curve.
struct V {
  P2 p;
  double tag = kNaN;  // flank height tag, NaN off the flank
  int side = 0;
};

// Segments a→b and c→d properly intersect at a + t(b − a) = c + u(d − c), t, u in [0, 1].
bool intersect(P2 a, P2 b, P2 c, P2 d, double& t, double& u) {
  const P2 r = b - a, s = d - c;
  const double den = cross(r, s);
  if (std::abs(den) < 1e-300) return false;
  const P2 ac = c - a;
  t = cross(ac, s) / den;
  u = cross(ac, r) / den;
  return t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
}

double lerp_tag(const V& a, const V& b, double t) {
  if (std::isnan(a.tag) || std::isnan(b.tag)) return kNaN;
  return a.tag + t * (b.tag - a.tag);
}

// Removes the self-intersection loops of an open polyline (the swallowtails of an envelope whose
// fillet cuts its flank), keeping the outermost path. Returns the area cut away.
double remove_loops(std::vector<V>& v) {
  const std::size_t n = v.size();
  if (n < 4) return 0.0;
  std::vector<V> out{v[0]};
  double removed = 0.0;
  std::size_t i = 0;  // current segment: out.back() → v[i + 1]
  while (i + 1 < n) {
    const V a = out.back();
    const V& b = v[i + 1];
    bool cut = false;
    for (std::size_t j = n - 2; j >= i + 2; --j) {
      double t, u;
      if (!intersect(a.p, b.p, v[j].p, v[j + 1].p, t, u)) continue;
      V x;
      x.p = a.p + t * (b.p - a.p);
      x.tag = lerp_tag(a, b, t);
      if (std::isnan(x.tag)) x.tag = lerp_tag(v[j], v[j + 1], u);
      x.side = std::isnan(lerp_tag(a, b, t)) ? v[j].side : a.side;
      // Area of the loop x → v[i+1] … v[j] → x.
      double area = cross(x.p, v[i + 1].p);
      for (std::size_t k = i + 1; k < j; ++k) area += cross(v[k].p, v[k + 1].p);
      area += cross(v[j].p, x.p);
      removed += 0.5 * std::abs(area);
      out.push_back(x);
      i = j;
      cut = true;
      break;
    }
    if (!cut) {
      out.push_back(b);
      ++i;
    }
  }
  v.swap(out);
  return removed;
}

// The rack cutter's tooth for one space (ISO-style basic rack with straight flanks at α and a tip
// round ρ), in rack coordinates: u along the rolling line from the space centre, h outward. With
// shift x the rack's reference line lies at h = x·m; `thicken` widens the rack tooth (m).
std::vector<ToolPoint> rack_tooth(const ToothSystem& ts, double m, double x, double thicken, int nf, int nr, bool& ok) {
  const double a = ts.pressure_angle, ta = std::tan(a), ca = std::cos(a), sa = std::sin(a);
  const double w0 = 0.25 * kPi * m + 0.5 * thicken;  // half width at the reference line
  const double h_ref = x * m;
  const double h_tip = h_ref - ts.dedendum * m;
  const double h_top = h_ref + (ts.addendum + 0.35) * m;  // above the gear's tip, so the tip curve clips it
  auto w = [&](double h) { return w0 + (h - h_ref) * ta; };
  const double rho_max = (w0 - ts.dedendum * m * ta) / (1.0 / ca - ta);
  double rho = ts.tip_radius * m;
  ok = rho_max > 0.0 && rho <= rho_max * (1.0 + 1e-12);
  rho = std::min(rho, std::max(0.0, rho_max));
  const double hc = h_tip + rho;
  const double uc = w(hc) - rho / ca;  // fillet centre at (±uc, hc)
  const double h_tan = hc - rho * sa;  // fillet meets the flank here
  std::vector<ToolPoint> half;         // lower-s half, from the top down to the centre line
  for (int k = 0; k < nf; ++k) {
    const double h = h_top + (h_tan - h_top) * k / (nf - 1.0);
    half.push_back({{-w(h), h}, {-ca, -sa}, h, -1});
  }
  for (int k = 1; k <= nr; ++k) {
    // The normal turns from the flank's to (0, −1); the fillet's envelope leaves the flank's steeply
    // (it is what cuts an undercut flank), so the steps are fine at both ends (the other half is
    // this one mirrored and reversed).
    const double f = 0.5 * (1.0 - std::cos(kPi * k / nr));
    const double phi = kPi + a + (0.5 * kPi - a) * f;
    half.push_back({{-uc + rho * std::cos(phi), hc + rho * std::sin(phi)}, {std::cos(phi), std::sin(phi)}, kNaN, -1});
  }
  const int nt = 3;
  for (int k = 1; k <= nt; ++k)
    half.push_back({{-uc * (1.0 - static_cast<double>(k) / nt), h_tip}, {0.0, -1.0}, kNaN, -1});
  half.back().side = 0;
  std::vector<ToolPoint> tooth = half;
  for (std::size_t k = half.size() - 1; k-- > 0;) {
    ToolPoint p = half[k];
    p.q.x = -p.q.x;
    p.n.x = -p.n.x;
    p.side = 1;
    tooth.push_back(p);
  }
  return tooth;
}

// Vertex normals of an open chain that runs counter-clockwise about the cutter's material (outward
// normal = the edge direction turned clockwise), with a fan of normals at each sharp interior corner
// (turn > 5°), so that a corner generates its trochoid.
std::vector<ToolPoint> with_normals(const std::vector<P2>& p, const std::vector<double>& tags) {
  const std::size_t n = p.size();
  std::vector<ToolPoint> out;
  auto edge_normal = [&](std::size_t k) {  // edge k → k+1
    const P2 d = p[k + 1] - p[k];
    const double l = norm(d);
    return P2{d.y / l, -d.x / l};
  };
  for (std::size_t k = 0; k < n; ++k) {
    const P2 n0 = edge_normal(k == 0 ? 0 : k - 1), n1 = edge_normal(k + 1 == n ? n - 2 : k);
    const double turn = std::atan2(cross(n0, n1), dot(n0, n1));
    const double tag = tags[k];
    if (std::abs(turn) > 5.0 * kPi / 180.0) {
      const int steps = std::max(2, static_cast<int>(std::ceil(std::abs(turn) / (3.0 * kPi / 180.0))));
      const double a0 = std::atan2(n0.y, n0.x);
      for (int q = 0; q <= steps; ++q) {
        const double f = 0.5 * (1.0 - std::cos(kPi * q / steps));  // fine steps at both sides
        const double a = a0 + turn * f;
        out.push_back({p[k], {std::cos(a), std::sin(a)}, q == 0 || q == steps ? tag : kNaN, 0});
      }
    } else {
      const P2 s = n0 + n1;
      out.push_back({p[k], (1.0 / norm(s)) * s, tag, 0});
    }
  }
  return out;
}

}  // namespace

double polygon_area(const std::vector<P2>& p) {
  double a = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) a += cross(p[k], p[(k + 1) % p.size()]);
  return 0.5 * a;
}

bool polygon_is_simple(const std::vector<P2>& p) {
  // Sweep by x-extent: sort edges by their left end, test only edges whose x ranges overlap.
  const std::size_t n = p.size();
  if (n < 3) return false;
  std::vector<std::size_t> idx(n);
  for (std::size_t k = 0; k < n; ++k) idx[k] = k;
  auto lo = [&](std::size_t k) { return std::min(p[k].x, p[(k + 1) % n].x); };
  auto hi = [&](std::size_t k) { return std::max(p[k].x, p[(k + 1) % n].x); };
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return lo(a) < lo(b); });
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t e = idx[i];
    for (std::size_t j = i + 1; j < n && lo(idx[j]) <= hi(e); ++j) {
      const std::size_t f = idx[j];
      if ((e + 1) % n == f || (f + 1) % n == e) continue;  // neighbours share a vertex
      double t, u;
      if (intersect(p[e], p[(e + 1) % n], p[f], p[(f + 1) % n], t, u)) return false;
    }
  }
  return true;
}

double shift_at(const GenerationSpec& g, double u) {
  if (g.shift_along.empty()) return g.shift;
  const auto k = static_cast<double>(g.shift_along.size());
  const double w = (u - std::floor(u)) * k;
  const auto i = static_cast<std::size_t>(std::floor(w)) % g.shift_along.size();
  const double f = w - std::floor(w);
  return (1.0 - f) * g.shift_along[i] + f * g.shift_along[(i + 1) % g.shift_along.size()];
}

ToothCount close_tooth_count(double perimeter, double module, Closure how, bool odd) {
  TDK_ASSERT(perimeter > 0 && module > 0);
  ToothCount c;
  const double zf = perimeter / (kPi * module);
  int z = std::max(3, static_cast<int>(std::lround(zf)));
  if (odd && z % 2 == 0) z += (zf > z ? 1 : -1);
  z = std::max(3, z);
  c.teeth = z;
  if (how == Closure::kAdjustModule) {
    c.module = perimeter / (kPi * z);
    c.note = fmt::format("z = {} ({:.3f} at the nominal module{}); module adjusted {:.4f} -> {:.4f} mm, curve kept", z,
                         zf, odd ? ", odd for identical gears" : "", module * 1e3, c.module * 1e3);
  } else {
    c.module = module;
    c.scale = kPi * module * z / perimeter;
    c.note = fmt::format(
        "z = {} ({:.3f} at the nominal module{}); curve and centre distance scaled by {:.6f}, module "
        "kept at {:.4f} mm",
        z, zf, odd ? ", odd for identical gears" : "", c.scale, module * 1e3);
  }
  return c;
}

namespace {

// The shaper cutter: an involute gear of z0 teeth generated by the basic rack on its pitch circle,
// with the addendum and dedendum exchanged (its tips cut the gear's root), thickened by `thicken`.
// Returns its tooth centred on the body's +x axis, from one half space to the other.
std::vector<ToolPoint> shaper_tooth(const GenerationSpec& g, double m, double thicken, std::vector<P2>& drawn,
                                    double& r0) {
  const int z0 = g.cutter.shaper_teeth;
  r0 = 0.5 * m * z0;
  GenerationSpec sg;
  sg.tooth = g.tooth;
  sg.tooth.addendum = g.tooth.dedendum;  // the shaper's tip reaches the gear's root
  sg.tooth.dedendum = g.tooth.addendum + 0.35 + std::max(0.0, g.shift);
  sg.tooth.tip_radius = 0.0;
  sg.thinning = -thicken;
  sg.tooth_at_start = true;
  sg.flank_points = g.flank_points;
  sg.fillet_points = 4;
  const GearTeeth sh = generate_teeth(Centrode::circle(r0), z0, sg);
  // Tags per outline vertex: reconstruct from the spaces' flank ranges is lossy, so tag by radius:
  // a shaper flank point at radius ρ sits at height ρ − r0 above its pitch circle; the gear point it
  // cuts sits that far below the gear's centrode (tag = r0 − ρ), within the shaper's involute part.
  std::vector<P2> pts;
  std::vector<double> tags;
  const double half = kPi / z0;
  const double rb = r0 * std::cos(g.tooth.pressure_angle);
  for (const P2& p : sh.outline) {
    const double a = std::atan2(p.y, p.x);
    if (std::abs(a) > half) continue;
    pts.push_back(p);
    const double rho = norm(p);
    tags.push_back(rho > rb && rho < r0 + sh.tip_offset - 1e-9 * m ? r0 - rho : kNaN);
  }
  // Order by polar angle (the tooth straddles θ = 0, where the outline wraps).
  std::vector<std::size_t> idx(pts.size());
  for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = k;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return std::atan2(pts[a].y, pts[a].x) < std::atan2(pts[b].y, pts[b].x);
  });
  std::vector<P2> tp;
  std::vector<double> tt;
  for (std::size_t k : idx) {
    tp.push_back(pts[k]);
    tt.push_back(tags[k]);
  }
  drawn = tp;
  return with_normals(tp, tt);  // sides are set from the contact positions
}

struct Placed {
  double s;
  P2 x;
};

// Where the envelope of a straight flank folds back (the undercut's swallowtail), its velocity along
// the cutter's flank changes sign (Litvin & Fuentes 2004, §6.3: the generated curve has a singular
// point). The fold can be far shorter than the flank's sampling, so for each flank half the sign of
// f(h) = dX/dh · (the flank's direction in the gear) is checked at every sample, the singular height
// found by bisection, and the flank below it resampled densely, so that the fillet's crossing of the
// folded part is resolved.
template <class PlaceX, class Frame>
bool refine_folds(std::vector<ToolPoint>& tool, PlaceX&& place_x, Frame&& frame) {
  bool folded = false;
  for (int side : {-1, 1}) {
    std::vector<std::size_t> idx;  // this half's flank points, in tool order
    for (std::size_t k = 0; k < tool.size(); ++k)
      if (tool[k].side == side && !std::isnan(tool[k].tag)) idx.push_back(k);
    if (idx.size() < 3) continue;
    const ToolPoint& a = tool[idx.front()];
    const ToolPoint& b = tool[idx.back()];
    const double ha = a.tag, hb = b.tag;
    auto at = [&](double h) {  // the straight flank at height h
      ToolPoint t = a;
      const double w = (h - ha) / (hb - ha);
      t.q = a.q + w * (b.q - a.q);
      t.tag = h;
      return t;
    };
    const P2 dq = (1.0 / (hb - ha)) * (b.q - a.q);  // dq/dh
    const double d = 1e-6 * std::abs(hb - ha);
    auto f = [&](double h) {
      const auto [t, n] = frame(at(h));
      const P2 dg = dq.x * t + dq.y * n;
      return dot(place_x(at(h + d)) - place_x(at(h - d)), dg);
    };
    const double h_low = std::min(ha, hb), h_high = std::max(ha, hb);
    if (f(h_low + d) > 0.0) continue;  // regular down to the fillet
    // The singular height: f > 0 above it, ≤ 0 below.
    double lo = h_low + d, hi = h_high - d;
    if (f(hi) <= 0.0) continue;  // folded everywhere: nothing to resolve
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (f(mid) > 0.0 ? hi : lo) = mid;
    }
    const double hs = hi;
    // Resample from a little above the singular height down to the fillet: 32 points.
    const double top = std::min(h_high, hs + 0.05 * (h_high - h_low));
    folded = true;
    std::vector<ToolPoint> dense;
    for (int q = 0; q <= 32; ++q) dense.push_back(at(top + (h_low - top) * q / 32.0));  // downwards
    // The start of the fillet, too: its envelope leaves the fold fast. The arc through the flank's
    // last point and the first fillet point (centre c, radius ρ; ρ = 0 for a sharp corner) is
    // sampled at geometric steps of the normal's turn.
    const std::size_t kb = ha > hb ? idx.back() + 1 : idx.front() - 1;  // first fillet point
    if (kb < tool.size() && std::isnan(tool[kb].tag)) {
      const ToolPoint& e = ha > hb ? b : a;  // the flank's lowest point
      const ToolPoint& g1 = tool[kb];
      const double dn = norm(g1.n - e.n);
      const double rho = dn > 0 ? norm(g1.q - e.q) / dn : 0.0;
      const P2 cc = e.q - rho * e.n;
      const double a0 = std::atan2(e.n.y, e.n.x), a1 = std::atan2(g1.n.y, g1.n.x);
      const double turn = std::remainder(a1 - a0, 2 * kPi);
      for (double fr : {1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3}) {
        const double an = a0 + fr * turn;
        ToolPoint t = g1;
        t.n = {std::cos(an), std::sin(an)};
        t.q = cc + rho * t.n;
        dense.push_back(t);
      }
    }
    std::vector<ToolPoint> out;
    const bool down = ha > hb;                            // the lower half runs down the flank, the upper half up it
    if (!down) std::reverse(dense.begin(), dense.end());  // the fillet start then comes first
    for (std::size_t k = 0; k < tool.size(); ++k) {
      const bool drop = tool[k].side == side && !std::isnan(tool[k].tag) && tool[k].tag < top;
      if (!down && k == idx.front()) out.insert(out.end(), dense.begin(), dense.end());
      if (!drop) out.push_back(tool[k]);
      if (down && k == idx.back()) out.insert(out.end(), dense.begin(), dense.end());
    }
    tool.swap(out);
  }
  return folded;
}

}  // namespace

GearTeeth generate_teeth(const Centrode& c, int z, const GenerationSpec& g) {
  TDK_ASSERT(z >= 3 && g.flank_points >= 2 && g.fillet_points >= 1);
  GearTeeth out;
  const double L = c.length();
  const double p = L / z;
  const double m = p / kPi;
  out.teeth = z;
  out.module = m;
  out.tip_offset = (g.tooth.addendum + g.shift) * m;
  const bool rack = g.cutter.kind == CutterKind::kRack;
  if (!rack && g.cutter.shaper_teeth < 12)
    throw RuntimeError(fmt::format("shaper cutter with {} teeth: at least 12 are needed", g.cutter.shaper_teeth));
  const double phase = g.tooth_at_start ? 0.5 : 0.0;  // space k centred at (k + phase)·p
  double r0 = 0.0;
  std::vector<ToolPoint> shaper;
  if (!rack) shaper = shaper_tooth(g, m, g.thinning, out.cutter, r0);
  out.cutter_pitch_radius = r0;

  // Where a cutter point touches the gear and where it is then (body frame), for the space at sj.
  auto place = [&](const ToolPoint& t, double sj) -> Placed {
    if (rack) {
      const double uf = t.q.x - t.q.y * t.n.x / t.n.y;  // foot of the normal on the rolling line
      const double s = sj + uf;
      const auto f = c.at(s);
      return {s, f.p + (t.q.x - uf) * f.t + t.q.y * f.n};
    }
    // Shaper: the normal meets the pitch circle at angle β_f; the contact is there when the shaper
    // has rolled r0·(β0 − β_f) past sj (β0 = 0, the tooth's axis).
    const double qn = dot(t.q, t.n);
    const double disc = std::max(0.0, qn * qn - dot(t.q, t.q) + r0 * r0);
    const double t1 = -qn + std::sqrt(disc), t2 = -qn - std::sqrt(disc);
    const double tt = std::abs(t1) < std::abs(t2) ? t1 : t2;
    const P2 foot = t.q + tt * t.n;
    const double bf = std::atan2(foot.y, foot.x);
    const double s = sj - r0 * bf;
    const auto f = c.at(s);
    const double bc = -(s - sj) / r0;  // body angle of the shaper's contact point
    const double psi = std::atan2(-f.n.y, -f.n.x) - bc;
    const P2 centre = f.p + r0 * f.n;
    const double cs = std::cos(psi), sn = std::sin(psi);
    return {s, centre + P2{cs * t.q.x - sn * t.q.y, sn * t.q.x + cs * t.q.y}};
  };

  // The tip curve near sj: the centrode offset outward by (h_a + x)·m, with its arc parameter.
  auto tip_point = [&](double s) {
    const auto f = c.at(s);
    const double x = shift_at(g, s / L);
    return f.p + (g.tooth.addendum + x) * m * f.n;
  };

  // 1. Every space: the envelope of one cutter tooth, its swallowtails trimmed, clipped by the tip curve.
  struct Gen {
    std::vector<V> v;
    double s_in = 0.0, s_out = 0.0;  // tip-curve arc parameters where the curve enters and leaves
  };
  std::vector<Gen> gen(static_cast<std::size_t>(z));
  out.spaces.resize(static_cast<std::size_t>(z));
  const int tip_samples = 48;
  for (int j = 0; j < z; ++j) {
    const double sj = (j + phase) * p;
    const double x = shift_at(g, sj / L);
    bool fits = true;
    std::vector<ToolPoint> tool =
        rack ? rack_tooth(g.tooth, m, x, g.thinning, g.flank_points, g.fillet_points, fits) : shaper;
    if (!fits)
      throw RuntimeError(fmt::format("the rack cutter's tip radius {:.3f}·m does not fit its tooth (module {:.4f} mm)",
                                     g.tooth.tip_radius, m * 1e3));
    bool folded = false;
    if (rack)
      folded = refine_folds(
          tool, [&](const ToolPoint& t) { return place(t, sj).x; },
          [&](const ToolPoint& t) {
            const auto f = c.at(place(t, sj).s);
            return std::pair{f.t, f.n};
          });
    std::vector<Placed> pl(tool.size());
    for (std::size_t k = 0; k < tool.size(); ++k) pl[k] = place(tool[k], sj);
    if (pl.front().s > pl.back().s) {  // traverse the space in increasing s
      std::reverse(tool.begin(), tool.end());
      std::reverse(pl.begin(), pl.end());
    }
    if (!rack) {  // shaper halves by contact position
      for (std::size_t k = 0; k < tool.size(); ++k) tool[k].side = pl[k].s < sj ? -1 : 1;
    }
    Gen& G = gen[static_cast<std::size_t>(j)];
    G.v.resize(tool.size());
    for (std::size_t k = 0; k < tool.size(); ++k) {
      G.v[k].p = pl[k].x;
      G.v[k].tag = tool[k].tag;
      G.v[k].side = tool[k].side;
    }
    Space& sp = out.spaces[static_cast<std::size_t>(j)];
    sp.s = sj;
    sp.undercut_area = remove_loops(G.v);
    sp.undercut = folded || sp.undercut_area > 1e-9 * m * m;
    // Clip: the first crossing of the tip curve from the start, the last from the end.
    std::vector<P2> tip(tip_samples + 1);
    std::vector<double> ts(tip_samples + 1);
    for (int q = 0; q <= tip_samples; ++q) {
      ts[q] = sj - 0.9 * p + 1.8 * p * q / tip_samples;
      tip[q] = tip_point(ts[q]);
    }
    auto cross_tip = [&](std::size_t k, double& tk, double& s_at) {
      for (int q = 0; q < tip_samples; ++q) {
        double t, u;
        if (intersect(G.v[k].p, G.v[k + 1].p, tip[q], tip[q + 1], t, u)) {
          tk = t;
          s_at = ts[q] + u * (ts[q + 1] - ts[q]);
          return true;
        }
      }
      return false;
    };
    std::size_t k_in = 0, k_out = G.v.size() - 2;
    double t_in = 0.0, t_out = 1.0;
    G.s_in = sj - 0.25 * p;
    G.s_out = sj + 0.25 * p;
    for (std::size_t k = 0; k + 1 < G.v.size(); ++k)
      if (cross_tip(k, t_in, G.s_in)) {
        k_in = k;
        break;
      }
    for (std::size_t k = G.v.size() - 1; k-- > 0;)
      if (cross_tip(k, t_out, G.s_out)) {
        k_out = k;
        break;
      }
    std::vector<V> clipped;
    V a;
    a.p = G.v[k_in].p + t_in * (G.v[k_in + 1].p - G.v[k_in].p);
    a.tag = lerp_tag(G.v[k_in], G.v[k_in + 1], t_in);
    a.side = G.v[k_in].side;
    clipped.push_back(a);
    for (std::size_t k = k_in + 1; k <= k_out; ++k) clipped.push_back(G.v[k]);
    V b;
    b.p = G.v[k_out].p + t_out * (G.v[k_out + 1].p - G.v[k_out].p);
    b.tag = lerp_tag(G.v[k_out], G.v[k_out + 1], t_out);
    b.side = G.v[k_out + 1].side;
    clipped.push_back(b);
    G.v.swap(clipped);
  }

  // 2. Teeth: between space j and j + 1 the tip land, unless the two flanks cross below the tip.
  out.tooth.resize(static_cast<std::size_t>(z));
  std::vector<std::vector<P2>> land(static_cast<std::size_t>(z));
  for (int j = 0; j < z; ++j) {
    Gen& A = gen[static_cast<std::size_t>(j)];
    Gen& B = gen[static_cast<std::size_t>((j + 1) % z)];
    const double shiftB = (j + 1 == z) ? L : 0.0;  // B's arc parameters continue past L
    Tooth& t = out.tooth[static_cast<std::size_t>(g.tooth_at_start ? (j + 1) % z : j)];
    t.s = (j + 1 + phase - 0.5) * p;
    if (t.s >= L) t.s -= L;
    // Crossing of A's upper flank and B's lower flank (pointed tooth).
    bool crossed = false;
    for (std::size_t ka = A.v.size() - 1; ka-- > A.v.size() / 2 && !crossed;)
      for (std::size_t kb = 0; kb + 1 < B.v.size() / 2 + 1 && !crossed; ++kb) {
        double ta, tb;
        if (!intersect(A.v[ka].p, A.v[ka + 1].p, B.v[kb].p, B.v[kb + 1].p, ta, tb)) continue;
        V x;
        x.p = A.v[ka].p + ta * (A.v[ka + 1].p - A.v[ka].p);
        V xa = x, xb = x;
        xa.tag = lerp_tag(A.v[ka], A.v[ka + 1], ta);
        xa.side = 1;
        xb.tag = lerp_tag(B.v[kb], B.v[kb + 1], tb);
        xb.side = -1;
        A.v.resize(ka + 1);
        A.v.push_back(xa);
        B.v.erase(B.v.begin(), B.v.begin() + static_cast<std::ptrdiff_t>(kb + 1));
        B.v.insert(B.v.begin(), xb);
        crossed = true;
      }
    const double s0 = A.s_out, s1 = B.s_in + shiftB;
    if (crossed || s1 <= s0) {
      t.pointed = true;
      t.top_land = 0.0;
      continue;
    }
    const int nl = std::max(2, static_cast<int>(std::ceil((s1 - s0) / (p / 24.0))));
    double len = 0.0;
    P2 prev = A.v.back().p;
    for (int q = 1; q < nl; ++q) {
      const P2 pt = tip_point(s0 + (s1 - s0) * q / nl);
      land[static_cast<std::size_t>(j)].push_back(pt);
      len += norm(pt - prev);
      prev = pt;
    }
    len += norm(B.v.front().p - prev);
    t.top_land = len;
  }

  // 3. The outline: space 0, land, space 1, … (counter-clockwise), and each flank's active range.
  for (int j = 0; j < z; ++j) {
    Space& sp = out.spaces[static_cast<std::size_t>(j)];
    const Gen& G = gen[static_cast<std::size_t>(j)];
    sp.begin = out.outline.size();
    double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    double hi[2] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const V& v : G.v) {
      out.outline.push_back(v.p);
      if (std::isnan(v.tag) || v.side == 0) continue;
      const int k = v.side < 0 ? 0 : 1;
      lo[k] = std::min(lo[k], v.tag);
      hi[k] = std::max(hi[k], v.tag);
    }
    sp.end = out.outline.size();
    sp.lower = {lo[0], hi[0]};
    sp.upper = {lo[1], hi[1]};
    for (const P2& q : land[static_cast<std::size_t>(j)]) out.outline.push_back(q);
  }
  if (rack) {
    bool ok = true;
    for (const ToolPoint& t : rack_tooth(g.tooth, m, g.shift, g.thinning, g.flank_points, g.fillet_points, ok))
      out.cutter.push_back(t.q);
  }
  return out;
}

}  // namespace tdk::gears

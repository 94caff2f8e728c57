#include "tdk/gears/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"

namespace tdk::gears {

namespace {

using tdk::units::kInf;
using tdk::units::kPi;

double dist_segment(P2 p, P2 a, P2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
}

// Crossing-number test of p against a closed polygon.
bool inside(P2 p, const std::vector<P2>& poly) {
  bool in = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const P2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

double boundary_distance(P2 p, const std::vector<P2>& loop) {
  double d = kInf;
  for (std::size_t i = 0; i < loop.size(); ++i) d = std::min(d, dist_segment(p, loop[i], loop[(i + 1) % loop.size()]));
  return d;
}

std::string list_teeth(const std::vector<int>& t) {
  if (t.empty()) return "none";
  std::string s;
  for (std::size_t i = 0; i < t.size() && i < 24; ++i) s += fmt::format("{}{}", i ? ", " : "", t[i]);
  if (t.size() > 24) s += fmt::format(" … ({} in all)", t.size());
  return s;
}

// The teeth on either side of space j.
std::pair<int, int> teeth_of_space(const GearTeeth& g, int j, bool tooth_at_start) {
  const int z = g.teeth;
  return tooth_at_start ? std::pair{j, (j + 1) % z} : std::pair{(j + z - 1) % z, j};
}

ToothCheck tooth_check(std::string id, std::string gear, std::string name, std::string unit) {
  ToothCheck c;
  c.id = std::move(id);
  c.gear = std::move(gear);
  c.name = std::move(name);
  c.unit = std::move(unit);
  return c;
}

void add_unique(std::vector<int>& v, int k) {
  if (std::find(v.begin(), v.end(), k) == v.end()) v.push_back(k);
}

// The checks of one gear on its own: undercut, pointed teeth, concave centrode parts, rim.
void gear_checks(const std::string& name, const Centrode& c, const GearTeeth& g, const GenerationSpec& spec,
                 const std::vector<P2>& bore_body, const ToothLimits& lim, ToothChecks& out) {
  const double m = g.module;
  const int z = g.teeth;
  const double p = c.length() / z;
  // Undercut: the area the fillet cut into the flank envelope (the swallowtails of the generation).
  // Anything above 1e-9 m² per module² is a real loop; below it is rounding of the intersection.
  {
    ToothCheck k =
        tooth_check("undercut", name, "undercut (from the generation): largest area cut into a flank", "mm²");
    double worst = 0.0;
    for (int j = 0; j < z; ++j) {
      const double a = g.spaces[static_cast<std::size_t>(j)].undercut_area;
      worst = std::max(worst, a);
      if (g.spaces[static_cast<std::size_t>(j)].undercut) {
        const auto [t0, t1] = teeth_of_space(g, j, spec.tooth_at_start);
        add_unique(k.failing, t0);
        add_unique(k.failing, t1);
      }
    }
    std::sort(k.failing.begin(), k.failing.end());
    k.value = worst * 1e6;
    k.lower = 0.0;
    k.upper = 0.0;
    k.pass = k.failing.empty();
    k.note = fmt::format("undercut teeth: {}", list_teeth(k.failing));
    out.checks.push_back(k);
  }
  // The outline must be one simple closed loop (what a DXF, a wire-cutter and a solid need); it is
  // not where the cutter cannot generate the centrode (concave parts) and the spaces overlap.
  {
    ToothCheck k = tooth_check("outline", name, "the outline is one simple closed loop (no self-intersection)", "");
    k.value = polygon_is_simple(g.outline) ? 1.0 : 0.0;
    k.lower = 1.0;
    k.upper = 1.0;
    k.pass = k.value == 1.0;
    k.note = k.pass ? "simple" : "the outline crosses itself: no solid or DXF loop can be made from it";
    out.checks.push_back(k);
  }
  // Pointed teeth: top land ≥ k·m.
  {
    ToothCheck k = tooth_check("pointed", name, fmt::format("smallest top land (≥ {:.2f}·m)", lim.min_top_land), "mm");
    double worst = kInf;
    for (int t = 0; t < z; ++t) {
      const Tooth& th = g.tooth[static_cast<std::size_t>(t)];
      worst = std::min(worst, th.top_land);
      if (th.pointed || th.top_land < lim.min_top_land * m) k.failing.push_back(t);
    }
    k.value = worst * 1e3;
    k.lower = lim.min_top_land * m * 1e3;
    k.upper = kInf;
    k.pass = k.failing.empty();
    k.note = fmt::format("teeth with a short or no top land: {}", list_teeth(k.failing));
    out.checks.push_back(k);
  }
  // Concave parts of the centrode against the cutter: a rack generates none, a shaper those whose
  // radius of curvature exceeds its pitch radius.
  {
    const bool rack = spec.cutter.kind == CutterKind::kRack;
    const double r0 = g.cutter_pitch_radius;
    ToothCheck k = tooth_check("concave", name,
                               rack ? "teeth on concave centrode parts (a rack cannot generate them)"
                                    : "teeth on concave parts sharper than the shaper's pitch radius",
                               "teeth");
    double min_cc = kInf;
    for (int t = 0; t < z; ++t) {
      const double st = g.tooth[static_cast<std::size_t>(t)].s;
      bool bad = false;
      for (int q = 0; q <= 8; ++q) {
        const double kap = c.at(st - 0.5 * p + p * q / 8.0).curvature;
        if (kap < 0) {
          min_cc = std::min(min_cc, -1.0 / kap);
          if (rack || -1.0 / kap < r0) bad = true;
        }
      }
      if (bad) k.failing.push_back(t);
    }
    k.value = static_cast<double>(k.failing.size());
    k.lower = 0.0;
    k.upper = 0.0;
    k.pass = k.failing.empty();
    k.note =
        std::isfinite(min_cc)
            ? fmt::format("smallest concave radius of curvature {:.2f} mm{}; teeth: {}", min_cc * 1e3,
                          rack ? "" : fmt::format(" (shaper pitch radius {:.2f} mm)", r0 * 1e3), list_teeth(k.failing))
            : "the centrode is convex everywhere";
    out.checks.push_back(k);
  }
  // Rim: from each space's root to the bore and keyway (or to the centre without a bore).
  {
    ToothCheck k = tooth_check("rim", name, fmt::format("thinnest rim under the root (≥ {:.2f}·m)", lim.min_rim), "mm");
    double worst = kInf;
    for (int j = 0; j < z; ++j) {
      const Space& sp = g.spaces[static_cast<std::size_t>(j)];
      double d = kInf;
      for (std::size_t v = sp.begin; v < sp.end; ++v) {
        const P2 q = g.outline[v];
        d = std::min(d, bore_body.empty() ? std::hypot(q.x, q.y)
                                          : (inside(q, bore_body) ? -boundary_distance(q, bore_body)
                                                                  : boundary_distance(q, bore_body)));
      }
      worst = std::min(worst, d);
      if (d < lim.min_rim * m) {
        const auto [t0, t1] = teeth_of_space(g, j, spec.tooth_at_start);
        add_unique(k.failing, t0);
        add_unique(k.failing, t1);
      }
    }
    std::sort(k.failing.begin(), k.failing.end());
    k.value = worst * 1e3;
    k.lower = lim.min_rim * m * 1e3;
    k.upper = kInf;
    k.pass = k.failing.empty();
    k.note =
        fmt::format("{}; teeth over a thin rim: {}",
                    bore_body.empty() ? "no bore: rim to the centre" : "to the bore and keyway", list_teeth(k.failing));
    out.checks.push_back(k);
  }
}

std::vector<P2> mirrored(const std::vector<P2>& v) {
  std::vector<P2> o(v.rbegin(), v.rend());
  for (P2& q : o) q.y = -q.y;
  return o;
}

}  // namespace

std::vector<P2> bore_outline(const Bore& b, int segments) {
  std::vector<P2> o;
  if (b.diameter <= 0.0) return o;
  const double r = 0.5 * b.diameter;
  const double hw = 0.5 * std::min(b.keyway_width, 1.8 * r);
  const bool key = b.keyway_width > 0.0 && b.keyway_depth > 0.0;
  // The circle from the keyway's upper edge round to its lower edge, then the keyway's three sides.
  const double a0 = key ? std::asin(hw / r) : 0.0;
  const int n = std::max(8, segments);
  for (int k = 0; k <= n; ++k) {
    const double a = a0 + (2 * kPi - 2 * a0) * k / n;
    if (!key && k == n) break;
    o.push_back({r * std::cos(a), r * std::sin(a)});
  }
  if (key) {
    const double d = r + b.keyway_depth;
    o.push_back({d, -hw});
    o.push_back({d, hw});
  }
  const double c = std::cos(b.keyway_angle), s = std::sin(b.keyway_angle);
  for (P2& q : o) q = {c * q.x - s * q.y, s * q.x + c * q.y};
  return o;
}

bool ToothChecks::all_pass() const {
  return std::all_of(checks.begin(), checks.end(), [](const ToothCheck& c) { return c.pass; });
}

CheckList ToothChecks::to_checks() const {
  CheckList l;
  for (const auto& c : checks) {
    Check k =
        make_check("teeth." + c.gear + "." + c.id, c.gear + ": " + c.name, c.unit, c.value, c.lower, c.upper, c.note);
    k.pass = c.pass;  // the check decides (a count of failing teeth, not only the value)
    l.add(k);
  }
  return l;
}

std::vector<P2> MeshedPair::driven_body() const { return mirrored(driven.outline); }

void MeshedPair::angles(double s, double& theta1, double& theta2) const {
  theta1 = centrodes[0].theta_at(s);
  theta2 = centrodes[1].theta_at(s);
}

void pose_pair(const MeshedPair& m, double s, std::vector<P2>& a, std::vector<P2>& b) {
  double t1, t2;
  m.angles(s, t1, t2);
  const double c1 = std::cos(-t1), s1 = std::sin(-t1), c2 = std::cos(kPi + t2), s2 = std::sin(kPi + t2);
  a.resize(m.driver.outline.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const P2 q = m.driver.outline[k];
    a[k] = {c1 * q.x - s1 * q.y, s1 * q.x + c1 * q.y};
  }
  const std::size_t n = m.driven.outline.size();
  b.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const P2 q0 = m.driven.outline[n - 1 - k];  // mirrored, reversed: counter-clockwise
    const P2 q{q0.x, -q0.y};
    b[k] = {m.center_distance + c2 * q.x - s2 * q.y, s2 * q.x + c2 * q.y};
  }
}

double penetration(const std::vector<P2>& a, P2 ca, const std::vector<P2>& b, P2 cb, P2 at, double window) {
  // The other outline's chain near `at`, contiguous from its vertex nearest to `at`, closed through its centre.
  auto local = [&](const std::vector<P2>& v, P2 centre) {
    const std::size_t n = v.size();
    std::size_t best = 0;
    double bd = kInf;
    for (std::size_t k = 0; k < n; ++k) {
      const double d = std::hypot(v[k].x - at.x, v[k].y - at.y);
      if (d < bd) bd = d, best = k;
    }
    const double w = 1.5 * window;
    std::size_t lo = best, hi = best, steps = 0;
    while (steps++ < n && std::hypot(v[(lo + n - 1) % n].x - at.x, v[(lo + n - 1) % n].y - at.y) < w)
      lo = (lo + n - 1) % n;
    steps = 0;
    while (steps++ < n && std::hypot(v[(hi + 1) % n].x - at.x, v[(hi + 1) % n].y - at.y) < w) hi = (hi + 1) % n;
    std::vector<P2> chain;
    for (std::size_t k = lo;; k = (k + 1) % n) {
      chain.push_back(v[k]);
      if (k == hi || chain.size() > n) break;
    }
    chain.push_back(centre);
    return chain;
  };
  const std::vector<P2> pa = local(a, ca), pb = local(b, cb);
  // Farthest chain point from its centre: a vertex farther from that centre cannot be inside.
  auto reach = [](const std::vector<P2>& poly) {
    double r = 0.0;
    const P2 c = poly.back();
    for (const P2& q : poly) r = std::max(r, std::hypot(q.x - c.x, q.y - c.y));
    return r;
  };
  const double ra = reach(pa), rb = reach(pb);
  double worst = 0.0;
  auto probe = [&](const std::vector<P2>& pts, const std::vector<P2>& poly, double r) {
    const P2 c = poly.back();
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {  // the centre (last) is not a boundary point
      const P2 q = pts[k];
      if (std::hypot(q.x - at.x, q.y - at.y) > window || std::hypot(q.x - c.x, q.y - c.y) > r || !inside(q, poly))
        continue;
      double d = kInf;
      for (std::size_t i = 0; i + 2 < poly.size(); ++i) d = std::min(d, dist_segment(q, poly[i], poly[i + 1]));
      worst = std::max(worst, d);
    }
  };
  probe(pa, pb, rb);
  probe(pb, pa, ra);
  return worst;
}

double involute_contact_ratio(int z1, int z2, double m, double alpha, double ha) {
  const double r1 = 0.5 * m * z1, r2 = 0.5 * m * z2;
  const double ra1 = r1 + ha * m, ra2 = r2 + ha * m, rb1 = r1 * std::cos(alpha), rb2 = r2 * std::cos(alpha);
  const double a = r1 + r2;
  return (std::sqrt(ra1 * ra1 - rb1 * rb1) + std::sqrt(ra2 * ra2 - rb2 * rb2) - a * std::sin(alpha)) /
         (kPi * m * std::cos(alpha));
}

MeshedPair mesh_pair(const PitchPair& p, const PairSpec& s) {
  return mesh_pair(p.driver, p.driven, p.center_distance, s);
}

MeshedPair mesh_pair(const PitchCurve& driver, const PitchCurve& driven, double a, const PairSpec& s) {
  MeshedPair out;
  // 1. Tooth count closure on the driver; the driven count from its perimeter.
  const double L1 = Centrode(driver).length();
  out.count = close_tooth_count(L1, s.driver.tooth.module, s.closure, s.identical);
  const double k = out.count.scale;
  out.centrodes.emplace_back(driver, k);
  out.centrodes.emplace_back(driven, k);
  const Centrode& c1 = out.centrodes[0];
  const Centrode& c2 = out.centrodes[1];
  out.center_distance = a * k;
  const int z1 = out.count.teeth;
  const double pitch = c1.length() / z1;
  const double z2f = c2.length() / pitch;
  const int z2 = static_cast<int>(std::lround(z2f));
  if (z2 < 3 || std::abs(z2f - z2) > 1e-4)
    throw RuntimeError(
        fmt::format("{} and {}: the driven centrode holds {:.5f} of the driver's pitches, not a whole number; "
                    "the pair cannot close",
                    s.driver_name, s.driven_name, z2f));
  out.driven_teeth = z2;
  // 2. Generation: a driver tooth and a driven space at s = 0; each tooth thinned by half the backlash.
  GenerationSpec g1 = s.driver, g2 = s.driven;
  g1.thinning = g2.thinning = 0.5 * s.backlash;
  g1.tooth_at_start = true;
  g2.tooth_at_start = false;
  out.driver = generate_teeth(c1, z1, g1);
  out.driven = generate_teeth(c2, z2, g2);
  out.driver_bore = bore_outline(s.driver_bore);
  out.driven_bore = bore_outline(s.driven_bore);
  // 3. Each gear's own checks (the driven's in its unmirrored frame: its bore mirrored back).
  gear_checks(s.driver_name, c1, out.driver, g1, out.driver_bore, s.limits, out.checks);
  gear_checks(s.driven_name, c2, out.driven, g2, mirrored(out.driven_bore), s.limits, out.checks);
  const std::string pair = s.driver_name + "/" + s.driven_name;
  // 4. Contact ratio of every tooth pair through the common rack: heights h on the driver are −h on
  // the driven; the pair is in contact while h lies on both active flanks, and the rack travels
  // Δh/(sin α cos α) meanwhile (Litvin et al. 2009: the contact ratio of noncircular gears as the
  // rolled arc of action over the pitch).
  const int cycle = std::lcm(z1, z2);
  const double alpha = s.driver.tooth.pressure_angle;
  auto eps = [&](const FlankRange& f1, const FlankRange& f2) {
    const double lo = std::max(f1.form, -f2.tip), hi = std::min(f1.tip, -f2.form);
    return std::max(0.0, hi - lo) / (std::sin(alpha) * std::cos(alpha)) / pitch;
  };
  out.contact_ratio.assign(static_cast<std::size_t>(z1), kInf);
  for (int n = 0; n < cycle; ++n) {
    const auto i1 = static_cast<std::size_t>(n % z1), i1m = static_cast<std::size_t>((n + z1 - 1) % z1);
    const auto i2 = static_cast<std::size_t>(n % z2);
    const double ea = eps(out.driver.spaces[i1].lower, out.driven.spaces[i2].upper);
    const double eb = eps(out.driver.spaces[i1m].upper, out.driven.spaces[i2].lower);
    double& e = out.contact_ratio[i1];
    e = std::min({e, ea, eb});
  }
  {
    ToothCheck kc =
        tooth_check("contact_ratio", pair,
                    fmt::format("smallest contact ratio of a tooth pair (≥ {:.2f})", s.limits.min_contact_ratio), "");
    kc.value = *std::min_element(out.contact_ratio.begin(), out.contact_ratio.end());
    for (int t = 0; t < z1; ++t)
      if (out.contact_ratio[static_cast<std::size_t>(t)] < s.limits.min_contact_ratio) kc.failing.push_back(t);
    kc.lower = s.limits.min_contact_ratio;
    kc.upper = kInf;
    kc.pass = kc.failing.empty();
    kc.note = fmt::format("{} teeth; below the limit: {}", s.driver_name, list_teeth(kc.failing));
    out.checks.checks.push_back(kc);
  }
  // 5. Interference: the two outlines posed at every mesh position over the whole cycle.
  const int per = std::max(1, s.limits.positions_per_tooth);
  const int npos = cycle * per;
  out.mesh_s.resize(static_cast<std::size_t>(npos));
  out.penetration.resize(static_cast<std::size_t>(npos));
  std::vector<P2> A, B;
  ToothCheck ki = tooth_check("interference", pair, "deepest penetration of the two outlines over the cycle", "mm");
  for (int q = 0; q < npos; ++q) {
    const double sq = pitch * q / per;
    pose_pair(out, sq, A, B);
    const double r1 = c1.radius(c1.theta_at(sq));
    const double d = penetration(A, {0.0, 0.0}, B, {out.center_distance, 0.0}, {r1, 0.0}, 2.0 * pitch);
    out.mesh_s[static_cast<std::size_t>(q)] = sq;
    out.penetration[static_cast<std::size_t>(q)] = d;
    if (d > s.limits.interference_tolerance) add_unique(ki.failing, static_cast<int>(std::lround(sq / pitch)) % z1);
  }
  std::sort(ki.failing.begin(), ki.failing.end());
  ki.value = *std::max_element(out.penetration.begin(), out.penetration.end()) * 1e3;
  ki.lower = -kInf;
  ki.upper = s.limits.interference_tolerance * 1e3;
  ki.pass = ki.failing.empty();
  ki.note = fmt::format("{} positions over {} pitches; {} teeth at interfering positions: {}", npos, cycle,
                        s.driver_name, list_teeth(ki.failing));
  out.checks.checks.push_back(ki);
  return out;
}

}  // namespace tdk::gears

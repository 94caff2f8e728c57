// Bulk measures: solid fraction (exact sphere–box volumes), coordination, heap angle; see bulk.hpp.
#include "tdk/dem/bulk.hpp"
#include "tdk/core/units.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace tdk::dem {
namespace {

using tdk::units::kPi;

// Gauss–Legendre nodes and weights on [0, 1], by Newton's method on P_n (n = 24).
struct GaussLegendre {
  static constexpr int kN = 24;
  std::array<double, kN> t{}, w{};
  GaussLegendre() {
    for (int i = 0; i < kN; ++i) {
      double x = std::cos(kPi * (i + 0.75) / (kN + 0.5));
      double dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = x;
        for (int k = 2; k <= kN; ++k) {
          const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = kN * (x * p1 - p0) / (x * x - 1.0);
        const double dx = p1 / dp;
        x -= dx;
        if (std::fabs(dx) < 1e-16) break;
      }
      t[static_cast<std::size_t>(i)] = 0.5 * (1.0 - x);
      w[static_cast<std::size_t>(i)] = 1.0 / ((1.0 - x * x) * dp * dp);  // = 2/((1-x^2)P'^2) / 2
    }
  }
};
const GaussLegendre& gauss() {
  static const GaussLegendre g;
  return g;
}

// Area of the disk X^2 + Y^2 <= rho^2 with X <= x and Y <= y. Integrates the chord length in Y
// over X with the primitive H(X) = (X sqrt(rho^2 - X^2) + rho^2 asin(X/rho)) / 2 of the half chord.
double disk_quadrant(double rho, double x, double y) {
  if (rho <= 0.0 || x <= -rho || y <= -rho) return 0.0;
  const auto H = [rho](double X) {
    X = std::clamp(X, -rho, rho);
    return 0.5 * (X * std::sqrt(std::max(0.0, rho * rho - X * X)) + rho * rho * std::asin(X / rho));
  };
  const double xh = std::min(x, rho);
  if (y >= rho) return 2.0 * (H(xh) - H(-rho));
  // |X| < xc: the chord crosses Y = y, the column holds y + s(X); |X| >= xc: the whole chord
  // (2 s) when y >= 0, nothing when y < 0.
  const double xc = std::sqrt(rho * rho - y * y);
  const bool outer_full = y >= 0.0;
  double a = 0.0;
  if (double b = std::min(xh, -xc); b > -rho && outer_full) a += 2.0 * (H(b) - H(-rho));
  if (double b = std::min(xh, xc); b > -xc) a += y * (b + xc) + H(b) - H(-xc);
  if (xh > xc && outer_full) a += 2.0 * (H(xh) - H(xc));
  return a;
}

}  // namespace

double disk_rectangle_area(double rho, double x0, double x1, double y0, double y1) {
  if (!(x1 > x0) || !(y1 > y0) || rho <= 0.0) return 0.0;
  const double a =
      disk_quadrant(rho, x1, y1) - disk_quadrant(rho, x0, y1) - disk_quadrant(rho, x1, y0) + disk_quadrant(rho, x0, y0);
  return std::clamp(a, 0.0, kPi * rho * rho);
}

double sphere_box_volume(const Vec3& c, double r, const Vec3& lo, const Vec3& hi) {
  // Box in coordinates centred on the sphere.
  const double x0 = lo.x - c.x, x1 = hi.x - c.x, y0 = lo.y - c.y, y1 = hi.y - c.y;
  const double za = std::max(lo.z - c.z, -r), zb = std::min(hi.z - c.z, r);
  if (!(zb > za) || !(x1 > x0) || !(y1 > y0)) return 0.0;
  if (x0 >= r || x1 <= -r || y0 >= r || y1 <= -r) return 0.0;
  // Whole sphere inside: exact.
  if (x0 <= -r && x1 >= r && y0 <= -r && y1 >= r && za <= -r && zb >= r) return 4.0 / 3.0 * kPi * r * r * r;

  // Heights where the slice circle rho(z) = sqrt(r^2 - z^2) meets an edge line or a corner: the
  // slice area is smooth between them.
  std::vector<double> cuts = {za, zb};
  const auto add = [&](double d2) {
    if (d2 < r * r) {
      const double z = std::sqrt(r * r - d2);
      for (double zz : {-z, z})
        if (zz > za && zz < zb) cuts.push_back(zz);
    }
  };
  for (double e : {x0, x1, y0, y1}) add(e * e);
  for (double ex : {x0, x1})
    for (double ey : {y0, y1}) add(ex * ex + ey * ey);
  std::sort(cuts.begin(), cuts.end());

  // Each piece: z = a + (b - a) u(t), u = 3t^2 - 2t^3, so endpoint terms in (z - a)^{3/2} become
  // smooth in t; then Gauss–Legendre.
  const GaussLegendre& g = gauss();
  double v = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    if (!(b > a)) continue;
    double piece = 0.0;
    for (int q = 0; q < GaussLegendre::kN; ++q) {
      const double t = g.t[static_cast<std::size_t>(q)];
      const double z = a + (b - a) * t * t * (3.0 - 2.0 * t);
      const double jac = (b - a) * 6.0 * t * (1.0 - t);
      const double rho = std::sqrt(std::max(0.0, r * r - z * z));
      piece += g.w[static_cast<std::size_t>(q)] * jac * disk_rectangle_area(rho, x0, x1, y0, y1);
    }
    v += piece;
  }
  return v;
}

SolidFraction solid_fraction(const std::vector<Vec3>& x, const std::vector<double>& r, const Vec3& lo, const Vec3& hi) {
  SolidFraction out;
  out.region_volume = std::max(0.0, hi.x - lo.x) * std::max(0.0, hi.y - lo.y) * std::max(0.0, hi.z - lo.z);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v = sphere_box_volume(x[i], r[i], lo, hi);
    if (v > 0.0) {
      out.solid_volume += v;
      ++out.particles;
    }
  }
  out.fraction = out.region_volume > 0.0 ? out.solid_volume / out.region_volume : 0.0;
  return out;
}

Coordination coordination(const std::vector<Vec3>& x, const std::vector<double>& r, const Vec3& lo, const Vec3& hi,
                          double gap) {
  Coordination out;
  const std::size_t n = x.size();
  if (n == 0) return out;
  // Hash grid of cell 2 r_max + gap: a contact partner lies in the 27 cells around a particle.
  double rmax = 0.0;
  for (double ri : r) rmax = std::max(rmax, ri);
  const double cell = 2.0 * rmax + gap;
  // Exact cell keys (21 bits per axis, clamped), so distinct cells never share a bucket.
  const auto key = [cell](const Vec3& p, int dx, int dy, int dz) {
    const auto idx = [cell](double v, int d) {
      const double c = std::clamp(std::floor(v / cell), -1048000.0, 1048000.0);
      return static_cast<std::int64_t>(c) + d + 1048576;
    };
    return idx(p.x, dx) | (idx(p.y, dy) << 21) | (idx(p.z, dz) << 42);
  };
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
  grid.reserve(n);
  for (std::size_t i = 0; i < n; ++i) grid[key(x[i], 0, 0, 0)].push_back(static_cast<std::uint32_t>(i));
  const auto inside = [&](const Vec3& p) {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  };
  long contacts = 0, contacts_loaded = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!inside(x[i])) continue;
    long zi = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = grid.find(key(x[i], dx, dy, dz));
          if (it == grid.end()) continue;
          for (std::uint32_t j : it->second) {
            if (j == i) continue;
            const double reach = r[i] + r[j] + gap;
            if (norm2(x[i] - x[j]) < reach * reach) ++zi;
          }
        }
    ++out.particles;
    contacts += zi;
    if (zi < 2)
      ++out.rattlers;
    else
      contacts_loaded += zi;
  }
  out.mean = out.particles > 0 ? static_cast<double>(contacts) / static_cast<double>(out.particles) : 0.0;
  const long loaded = out.particles - out.rattlers;
  out.mean_without_rattlers = loaded > 0 ? static_cast<double>(contacts_loaded) / static_cast<double>(loaded) : 0.0;
  return out;
}

void theil_sen(const std::vector<double>& s, const std::vector<double>& h, double& slope, double& intercept) {
  const auto median = [](std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    const std::size_t m = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
    const double hi = v[m];
    if (v.size() % 2 == 1) return hi;
    return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)));
  };
  std::vector<double> slopes;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      if (s[j] != s[i]) slopes.push_back((h[j] - h[i]) / (s[j] - s[i]));
  slope = median(slopes);
  std::vector<double> c(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) c[i] = h[i] - slope * s[i];
  intercept = median(c);
}

namespace {

// Fits the bins [first, last] (inclusive, walking away from the crest) whose height lies in the
// band; stops at the first bin below the band's lower end (the toe).
HeapFlank fit_flank(const HeapProfile& p, int crest, int step, double lo_h, double hi_h) {
  HeapFlank f;
  const int nb = static_cast<int>(p.s.size());
  std::vector<double> s, h;
  for (int b = crest; b >= 0 && b < nb; b += step) {
    const double hb = p.h[static_cast<std::size_t>(b)];
    if (std::isnan(hb)) continue;
    if (hb < lo_h) break;
    if (hb > hi_h) continue;
    f.bins.push_back(b);
    s.push_back(p.s[static_cast<std::size_t>(b)]);
    h.push_back(hb);
  }
  if (f.bins.size() < 3) {
    f.angle = std::numeric_limits<double>::quiet_NaN();
    return f;
  }
  theil_sen(s, h, f.slope, f.intercept);
  f.angle = std::atan(std::fabs(f.slope));
  double ss = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) ss += std::pow(h[k] - (f.intercept + f.slope * s[k]), 2);
  f.rms_residual = std::sqrt(ss / static_cast<double>(s.size()));
  return f;
}

}  // namespace

HeapProfile fit_heap(const std::vector<Vec3>& x, const std::vector<double>& r, const HeapSpec& spec) {
  HeapProfile p;
  const bool radial = spec.profile == HeapSpec::Profile::kRadial;
  const int sectors = radial ? std::max(1, spec.sectors) : 1;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.angle = nan;
  p.left.angle = p.right.angle = nan;
  if (x.empty() || !(spec.bin_width > 0.0)) {
    p.message = "no particles or no bin width";
    return p;
  }

  // --- Surface height per (bin, sector): the highest particle top ---
  const auto coord = [&](const Vec3& q, int& sector) {
    if (!radial) {
      sector = 0;
      return q.x;
    }
    const double dx = q.x - spec.axis.x, dy = q.y - spec.axis.y;
    const double phi = std::atan2(dy, dx) + kPi;  // [0, 2 pi]
    sector = std::min(sectors - 1, static_cast<int>(phi / (2.0 * kPi) * sectors));
    return std::hypot(dx, dy);
  };
  double smin = std::numeric_limits<double>::infinity(), smax = -smin;
  for (const auto& q : x) {
    int sec = 0;
    const double s = coord(q, sec);
    smin = std::min(smin, s);
    smax = std::max(smax, s);
  }
  if (radial) smin = 0.0;
  const double s0 = std::floor(smin / spec.bin_width) * spec.bin_width;
  const int nb = std::max(1, static_cast<int>(std::ceil((smax - s0) / spec.bin_width)) + 1);
  std::vector<double> top(static_cast<std::size_t>(nb * sectors), -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < x.size(); ++i) {
    int sec = 0;
    const double s = coord(x[i], sec);
    const int b = std::clamp(static_cast<int>((s - s0) / spec.bin_width), 0, nb - 1);
    double& t = top[static_cast<std::size_t>(b * sectors + sec)];
    t = std::max(t, x[i].z + r[i] - spec.floor_z);
  }

  // --- Bin height: the median over occupied sectors ---
  p.s.resize(static_cast<std::size_t>(nb));
  p.h.assign(static_cast<std::size_t>(nb), nan);
  int crest = -1;
  for (int b = 0; b < nb; ++b) {
    p.s[static_cast<std::size_t>(b)] = s0 + (b + 0.5) * spec.bin_width;
    std::vector<double> v;
    for (int k = 0; k < sectors; ++k) {
      const double t = top[static_cast<std::size_t>(b * sectors + k)];
      if (std::isfinite(t)) v.push_back(t);
    }
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    p.h[static_cast<std::size_t>(b)] = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
    if (crest < 0 || p.h[static_cast<std::size_t>(b)] > p.height) {
      p.height = p.h[static_cast<std::size_t>(b)];
      crest = b;
    }
  }
  if (crest < 0 || !(p.height > 0.0)) {
    p.message = "no particle above the floor";
    return p;
  }
  p.crest_s = p.s[static_cast<std::size_t>(crest)];

  // --- Flanks: the band [fit_from H, fit_to H] on each side of the crest ---
  const double lo_h = spec.fit_from * p.height, hi_h = spec.fit_to * p.height;
  p.right = fit_flank(p, crest, +1, lo_h, hi_h);
  if (radial) {
    p.angle = p.right.angle;
  } else {
    p.left = fit_flank(p, crest, -1, lo_h, hi_h);
    const bool l = std::isfinite(p.left.angle), rr = std::isfinite(p.right.angle);
    p.angle = l && rr ? 0.5 * (p.left.angle + p.right.angle) : l ? p.left.angle : p.right.angle;
  }
  if (!std::isfinite(p.angle))
    p.message = "fewer than 3 bins on the flank between the toe and the crest: use narrower bins or a larger heap";
  return p;
}

}  // namespace tdk::dem

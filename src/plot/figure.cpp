#include "tdk/plot/figure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "colormap.hpp"
#include "svg_writer.hpp"
#include "tdk/plot/contour.hpp"

namespace tdk::plot {

// ---- building ---------------------------------------------------------------------------------

Figure::Figure(std::string t, std::string x, std::string y)
    : title(std::move(t)), xlabel(std::move(x)), ylabel(std::move(y)) {}

Style Style::limit() {
  Style s;
  s.color = "#cc0000";
  s.dash = "6 3";
  return s;
}

Style Style::outline() {
  Style s;
  s.color = "#555555";
  s.width = 1.0;
  return s;
}

Style Style::points(std::string marker, double size) {
  Style s;
  s.marker = std::move(marker);
  s.marker_size = size;
  s.color = "#d55e00";
  return s;
}

Style Style::dashed(std::string dash) {
  Style s;
  s.dash = std::move(dash);
  return s;
}

Figure& Figure::line(std::vector<double> x, std::vector<double> y, std::string label, Style s) {
  lines_.push_back({std::move(x), std::move(y), std::move(label), std::move(s), true});
  return *this;
}
Figure& Figure::scatter(std::vector<double> x, std::vector<double> y, std::string label, Style s) {
  if (s.marker.empty()) s.marker = "o";
  lines_.push_back({std::move(x), std::move(y), std::move(label), std::move(s), false});
  return *this;
}
Figure& Figure::bar(std::vector<std::string> categories, std::vector<double> values, std::string label, Style s) {
  bars_.push_back({std::move(categories), std::move(values), std::move(label), std::move(s)});
  return *this;
}
Figure& Figure::contour(Grid g, std::vector<double> levels, bool filled, std::string colorbar_label) {
  ContourSeries c;
  c.grid = std::move(g);
  c.levels = std::move(levels);
  c.filled = filled;
  c.colorbar_label = std::move(colorbar_label);
  contours_.push_back(std::move(c));
  return *this;
}
Figure& Figure::heatmap(Grid g, std::string colorbar_label, bool annotate) {
  HeatmapSeries h;
  h.grid = std::move(g);
  h.colorbar_label = std::move(colorbar_label);
  h.annotate = annotate;
  heatmaps_.push_back(std::move(h));
  return *this;
}
Figure& Figure::hline(double y, std::string label, Style s) {
  reflines_.push_back({true, y, std::move(label), std::move(s)});
  return *this;
}
Figure& Figure::vline(double x, std::string label, Style s) {
  reflines_.push_back({false, x, std::move(label), std::move(s)});
  return *this;
}
Figure& Figure::annotate(double x, double y, std::string text) {
  annotations_.push_back({x, y, std::move(text)});
  return *this;
}

// ---- helpers ----------------------------------------------------------------------------------

const std::vector<std::string>& palette() {
  static const std::vector<std::string> p = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                             "#E69F00", "#56B4E9", "#000000", "#F0E442"};
  return p;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!(std::isfinite(lo) && std::isfinite(hi))) return t;
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-300) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  double step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
  // Integer multiples of the step (no accumulated rounding: 0.1 * 3, not 0.1 + 0.1 + 0.1); a step
  // that leaves fewer than max(2, target / 2) ticks in the range goes down the 1-2-5 ladder.
  const std::size_t want = static_cast<std::size_t>(std::max(2, target / 2));
  for (int guard = 0; guard < 8; ++guard) {
    t.clear();
    const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
    for (double k = k0; k <= k1; k += 1.0) t.push_back(k == 0.0 ? 0.0 : k * step);
    if (t.size() >= want) break;
    const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    step *= m < 1.5 ? 0.5 : m < 3.0 ? 0.5 : 0.4;  // 1 -> 0.5, 2 -> 1, 5 -> 2
  }
  return t;
}

std::string tick_label(double v, double step) {
  if (std::fabs(v) < 1e-9 * std::fabs(step)) v = 0.0;  // rounding noise of a zero tick
  const double a = std::fabs(v);
  if (a != 0.0 && (a >= 1e6 || std::fabs(step) < 1e-4)) return fmt::format("{:.3g}", v);
  // The fewest decimals that write the step exactly (0.25 needs 2, 0.5 needs 1, 20 needs 0).
  int decimals = 0;
  step = std::fabs(step);
  if (step > 0 && std::isfinite(step))
    while (decimals < 8) {
      const double s = step * std::pow(10.0, decimals);
      if (std::fabs(s - std::round(s)) <= 1e-6 * s) break;
      ++decimals;
    }
  std::string out = fmt::format("{:.{}f}", v, decimals);
  if (out.find_first_not_of("-0.") == std::string::npos && out[0] == '-') out.erase(0, 1);  // no "-0.0"
  return out;
}

namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

// SVG path data of closed rings in pixels.
std::string ring_path(const std::vector<Path>& rings, const Transform& T) {
  std::string d;
  for (const auto& r : rings) {
    for (std::size_t i = 0; i < r.x.size(); ++i) {
      d += i == 0 ? "M" : "L";
      d += f2(T.px(r.x[i])) + "," + f2(T.py(r.y[i]));
    }
    d += "Z";
  }
  return d;
}

double widest(const std::vector<double>& ticks, double size) {
  double w = 0;
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (double v : ticks) w = std::max(w, text_width(tick_label(v, step), size));
  return w;
}

// The levels of a contour series: given, or about 10 nice ones strictly inside the data range.
std::vector<double> contour_levels(const ContourSeries& c, const Range& rz) {
  if (!c.levels.empty()) {
    std::vector<double> l = c.levels;
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
    return l;
  }
  std::vector<double> l;
  for (double v : nice_ticks(rz.lo, rz.hi, 10))
    if (v > rz.lo && v < rz.hi) l.push_back(v);
  return l;
}

// Level labels along iso-lines: at the middle of each long enough piece, rotated with the line,
// skipped where they would overlap a label already placed or the frame.
struct LabelPlacer {
  std::vector<std::array<double, 4>> boxes;  // x0, y0, x1, y1 in px
  bool place(SvgWriter& w, const std::vector<double>& X, const std::vector<double>& Y, const std::string& text,
             const Transform& T) {
    std::vector<double> s(X.size(), 0.0);
    for (std::size_t i = 1; i < X.size(); ++i) s[i] = s[i - 1] + std::hypot(X[i] - X[i - 1], Y[i] - Y[i - 1]);
    const double len = s.empty() ? 0 : s.back(), tw = text_width(text, 9);
    if (len < tw * 2.5) return false;
    for (double frac : {0.5, 0.25, 0.75}) {
      const double target = frac * len;
      std::size_t k = 1;
      while (k + 1 < s.size() && s[k] < target) ++k;
      const double u = s[k] > s[k - 1] ? (target - s[k - 1]) / (s[k] - s[k - 1]) : 0.0;
      const double x = X[k - 1] + u * (X[k] - X[k - 1]), y = Y[k - 1] + u * (Y[k] - Y[k - 1]);
      // Direction from points about one label width apart, kept upright.
      std::size_t a = k - 1, b = k;
      while (a > 0 && target - s[a] < tw / 2) --a;
      while (b + 1 < s.size() && s[b] - target < tw / 2) ++b;
      double ang = -std::atan2(Y[b] - Y[a], X[b] - X[a]) * 180.0 / M_PI;
      if (ang > 90) ang -= 180;
      if (ang < -90) ang += 180;
      const double hw = tw / 2 + 3, hh = 8;
      const std::array<double, 4> box = {x - hw, y - hh, x + hw, y + hh};
      if (box[0] < T.ml || box[2] > T.ml + T.pw || box[1] < T.mt || box[3] > T.mt + T.ph) continue;
      bool clash = false;
      for (const auto& o : boxes) clash = clash || !(box[2] < o[0] || box[0] > o[2] || box[3] < o[1] || box[1] > o[3]);
      if (clash) continue;
      boxes.push_back(box);
      w.text_angle(x, y, text, 9, ang, "#222222", true);
      return true;
    }
    return false;
  }
};

// How much of the figure's data a legend box at (x, y, w, h) px would hide: points and line
// samples every few px inside it, plus bar area inside it (in units of 16 px^2).
double legend_overlap(const Figure& f, const Transform& T, double x, double y, double w, double h, std::size_t ncat) {
  double n = 0;
  auto inside = [&](double X, double Y) { return X >= x - 4 && X <= x + w + 4 && Y >= y - 4 && Y <= y + h + 4; };
  for (const auto& l : f.lines()) {
    const std::size_t m = std::min(l.x.size(), l.y.size());
    for (std::size_t i = 0; i < m; ++i) {
      if (!std::isfinite(l.x[i]) || !std::isfinite(l.y[i])) continue;
      const double X = T.px(l.x[i]), Y = T.py(l.y[i]);
      n += inside(X, Y);
      if (!l.draw_line || i + 1 >= m || !std::isfinite(l.x[i + 1]) || !std::isfinite(l.y[i + 1])) continue;
      const double X1 = T.px(l.x[i + 1]), Y1 = T.py(l.y[i + 1]);
      const int steps = std::min(200, static_cast<int>(std::hypot(X1 - X, Y1 - Y) / 4));
      for (int k = 1; k < steps; ++k) n += inside(X + (X1 - X) * k / steps, Y + (Y1 - Y) * k / steps);
    }
  }
  // A reference line's label (its line may pass under the legend's translucent box).
  for (const auto& r : f.reflines()) {
    if (r.label.empty()) continue;
    const double tw = text_width(r.label, 10);
    const double rx = r.horizontal ? T.ml + T.pw - 4 - tw : T.px(r.value) + 4;
    const double ry = r.horizontal ? T.py(r.value) - 14 : T.mt + 2;
    const double ox = std::max(0.0, std::min(rx + tw, x + w) - std::max(rx, x));
    const double oy = std::max(0.0, std::min(ry + 14, y + h) - std::max(ry, y));
    n += ox * oy;
  }
  const auto& bars = f.bars();
  for (std::size_t bi = 0; bi < bars.size(); ++bi) {
    const double group = 0.8, bw = group / static_cast<double>(bars.size());
    for (std::size_t k = 0; k < bars[bi].values.size() && k < ncat; ++k) {
      const double xc = static_cast<double>(k) - group / 2 + bw * (static_cast<double>(bi) + 0.5);
      const double ax = T.px(xc - bw / 2), bx = T.px(xc + bw / 2);
      const double ay = T.py(std::max(0.0, bars[bi].values[k])), by = T.py(std::min(0.0, bars[bi].values[k]));
      const double ox = std::max(0.0, std::min(bx, x + w) - std::max(ax, x));
      const double oy = std::max(0.0, std::min(by, y + h) - std::max(ay, y));
      n += ox * oy / 16.0;
    }
  }
  return n;
}

}  // namespace

// ---- rendering --------------------------------------------------------------------------------

std::string Figure::svg() const {
  SvgWriter w(width, height, font_family);
  const bool has_bars = !bars_.empty();
  const bool has_field = !contours_.empty() || !heatmaps_.empty();

  // Data ranges.
  Range rx, ry, rz;
  for (const auto& l : lines_) {
    for (std::size_t i = 0; i < l.x.size() && i < l.y.size(); ++i)
      if (std::isfinite(l.x[i]) && std::isfinite(l.y[i])) rx.add(l.x[i]), ry.add(l.y[i]);
  }
  for (const auto& c : contours_) {
    for (double v : c.grid.x) rx.add(v);
    for (double v : c.grid.y) ry.add(v);
    for (double v : c.grid.z) rz.add(v);
  }
  for (const auto& h : heatmaps_) {
    // A heat map's cells extend half a spacing beyond the outer nodes.
    const auto& g = h.grid;
    for (const auto* axis : {&g.x, &g.y}) {
      Range& r = axis == &g.x ? rx : ry;
      const auto& a = *axis;
      const double half = a.size() > 1 ? 0.5 * (a[1] - a[0]) : 0.5,
                   half_end = a.size() > 1 ? 0.5 * (a.back() - a[a.size() - 2]) : 0.5;
      if (!a.empty()) r.add(a.front() - half), r.add(a.back() + half_end);
    }
    for (double v : g.z) rz.add(v);
  }
  std::size_t ncat = 0;
  if (has_bars) {
    ncat = bars_.front().categories.size();
    rx.add(-0.5);
    rx.add(static_cast<double>(ncat) - 0.5);
    ry.add(0.0);
    for (const auto& b : bars_)
      for (double v : b.values) ry.add(v);
  }
  for (const auto& r : reflines_) (r.horizontal ? ry : rx).add(r.value);
  if (!rx.valid()) rx.add(0), rx.add(1);
  if (!ry.valid()) ry.add(0), ry.add(1);

  // Legend entries and size (the outside position needs it for the layout).
  std::vector<std::pair<std::size_t, bool>> entries;  // index, is_bar
  for (std::size_t k = 0; k < lines_.size(); ++k)
    if (!lines_[k].label.empty()) entries.push_back({k, false});
  for (std::size_t k = 0; k < bars_.size(); ++k)
    if (!bars_[k].label.empty()) entries.push_back({k, true});
  double legend_w = 0;
  for (auto [k, is_bar] : entries)
    legend_w = std::max(legend_w, text_width(is_bar ? bars_[k].label : lines_[k].label, 11));
  legend_w += 42;
  const double legend_h = 18.0 * static_cast<double>(entries.size()) + 8;
  const bool show_legend = legend != LegendPos::kNone && !entries.empty();
  const bool legend_outside = show_legend && legend == LegendPos::kOutsideRight;

  // Axis limits: pad lines by 2 % (x) and 5 % (y), keep fields tight, bars from zero.
  double x0 = rx.lo, x1 = rx.hi, y0 = ry.lo, y1 = ry.hi;
  if (!has_field && !has_bars) {
    const double px = (x1 - x0) * 0.02, py = (y1 - y0) * 0.05;
    x0 -= px, x1 += px, y0 -= py, y1 += py;
  } else if (has_bars) {
    y1 += (y1 - y0) * 0.08;
    if (ry.lo < 0) y0 -= (y1 - y0) * 0.05;
  }
  if (x1 - x0 < 1e-300) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-300) y0 -= 0.5, y1 += 0.5;
  if (xmin) x0 = *xmin;
  if (xmax) x1 = *xmax;
  if (ymin) y0 = *ymin;
  if (ymax) y1 = *ymax;

  // Colour-bar ticks: the levels of a filled contour (when few), else nice values.
  const ContourSeries* filled = nullptr;
  for (const auto& c : contours_)
    if (c.filled) filled = &c;
  std::vector<double> fill_levels = filled ? contour_levels(*filled, rz) : std::vector<double>{};
  std::vector<double> zt;
  if (has_field && rz.valid()) {
    if (filled && !fill_levels.empty() && fill_levels.size() <= 12) {
      for (double v : fill_levels)
        if (v >= rz.lo && v <= rz.hi) zt.push_back(v);
    } else {
      zt = nice_ticks(rz.lo, rz.hi, 6);
    }
  }
  std::string field_label;
  Colormap field_cmap = Colormap::kViridis;
  for (const auto& h : heatmaps_) field_label = h.colorbar_label, field_cmap = h.cmap;
  for (const auto& c : contours_) field_label = c.colorbar_label, field_cmap = c.cmap;

  // Layout: the left margin fits the widest y tick label and the y label; the right margin the
  // colour bar with its labels and an outside legend.
  double mt = title.empty() ? 14 : 38, mb = xlabel.empty() ? 34 : 52;
  double ph = height - mt - mb;
  auto yticks = [&](double h) { return nice_ticks(y0, y1, std::max(4, static_cast<int>(h / 55))); };
  auto yt = yticks(ph);
  double ml = std::max(44.0, widest(yt, 11) + 14 + (ylabel.empty() ? 4 : 22));
  double mr = 16;
  const double zt_step = zt.size() > 1 ? zt[1] - zt[0] : 1.0;
  double zt_w = 0;
  for (double v : zt) zt_w = std::max(zt_w, text_width(tick_label(v, zt_step), 10));
  const double cbar_w = has_field ? 16 + 14 + 7 + zt_w + (field_label.empty() ? 10 : 26) : 0.0;
  if (has_field) mr = cbar_w;
  if (legend_outside) mr = std::max(mr, cbar_w) + legend_w + 12;
  double pw = width - ml - mr;
  // x ticks: as many as fit without their labels touching.
  auto xticks = [&](double wpx) {
    std::vector<double> t;
    for (int target = std::max(4, static_cast<int>(wpx / 80)); target >= 2; --target) {
      t = nice_ticks(x0, x1, target);
      if (t.size() < 2) break;
      const double spacing = (t[1] - t[0]) / (x1 - x0) * wpx;
      if (widest(t, 11) + 10 < spacing) break;
    }
    return t;
  };
  if (equal_aspect) {  // shrink the plot box in one direction so units match
    const double sx = pw / (x1 - x0), sy = ph / (y1 - y0);
    if (sx > sy) {
      const double npw = sy * (x1 - x0);
      ml += (pw - npw) / 2;
      pw = npw;
    } else {
      const double nph = sx * (y1 - y0);
      mt += (ph - nph) / 2;
      ph = nph;
      yt = yticks(ph);
    }
  }
  const auto xt = has_bars ? std::vector<double>{} : xticks(pw);
  const Transform T{ml, mt, pw, ph, x0, x1, y0, y1};

  // Legend position: "best" is the inside corner that hides the least data; when every corner
  // hides some, the legend goes outside on the right.
  double lx = ml + pw - legend_w - 8, ly = mt + 8;
  if (show_legend) {
    const double cx[4] = {ml + pw - legend_w - 8, ml + 8, ml + pw - legend_w - 8, ml + 8};
    const double cy[4] = {mt + 8, mt + 8, mt + ph - legend_h - 8, mt + ph - legend_h - 8};
    int c = 0;
    switch (legend) {
      case LegendPos::kUpperLeft: c = 1; break;
      case LegendPos::kLowerRight: c = 2; break;
      case LegendPos::kLowerLeft: c = 3; break;
      default: c = 0;
    }
    if (legend == LegendPos::kBest) {
      double best_n = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 4; ++k) {
        const double n = legend_overlap(*this, T, cx[k], cy[k], legend_w, legend_h, ncat);
        if (n < best_n) best_n = n, c = k;
      }
      if (best_n > 0 || legend_w > 0.45 * pw || legend_h > 0.6 * ph) {
        Figure f = *this;
        f.legend = LegendPos::kOutsideRight;
        return f.svg();
      }
    }
    lx = cx[c];
    ly = cy[c];
    if (legend_outside) lx = ml + pw + cbar_w + 12, ly = mt;  // beside the axes (and colour bar)
  }

  w.begin_clip("plotarea", ml, mt, pw, ph);

  // Grid lines.
  if (grid) {
    for (double v : xt) w.line(T.px(v), mt, T.px(v), mt + ph, "#e3e3e3", 0.8);
    for (double v : yt) w.line(ml, T.py(v), ml + pw, T.py(v), "#e3e3e3", 0.8);
  }

  // Heat maps: one rectangle per node, edges half-way between nodes.
  for (const auto& h : heatmaps_) {
    const auto& g = h.grid;
    const std::size_t nx = g.x.size(), ny = g.y.size();
    auto edge = [](const std::vector<double>& a, std::size_t i, bool upper) {
      const std::size_t n = a.size();
      if (!upper) return i == 0 ? a[0] - (n > 1 ? (a[1] - a[0]) / 2 : 0.5) : (a[i - 1] + a[i]) / 2;
      return i + 1 == n ? a[i] + (n > 1 ? (a[i] - a[i - 1]) / 2 : 0.5) : (a[i] + a[i + 1]) / 2;
    };
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const double z = g.at(i, j);
        if (!std::isfinite(z)) continue;
        const double xa = edge(g.x, i, false), xb = edge(g.x, i, true), ya = edge(g.y, j, false),
                     yb = edge(g.y, j, true);
        const double t = rz.hi > rz.lo ? (z - rz.lo) / (rz.hi - rz.lo) : 0.5;
        // 0.4 px overlap hides the anti-aliasing seams between neighbouring cells.
        w.rect(T.px(xa), T.py(yb), T.px(xb) - T.px(xa) + 0.4, T.py(ya) - T.py(yb) + 0.4, colormap(h.cmap, t), "none",
               0);
        if (h.annotate)
          w.text(T.px((xa + xb) / 2), T.py((ya + yb) / 2) + 4, fmt::format("{:.3g}", z), 10, "middle",
                 t > 0.55 ? "#000000" : "#ffffff");
      }
  }

  // Contours: filled bands first (one path per band), then the iso-lines with their labels
  // (which keep clear of an inside legend).
  LabelPlacer placer;
  if (show_legend && !legend_outside) placer.boxes.push_back({lx, ly, lx + legend_w, ly + legend_h});
  for (const auto& c : contours_) {
    const std::vector<double> levels = contour_levels(c, rz);
    if (c.filled) {
      const std::size_t nb = levels.size() + 1;
      for (std::size_t b = 0; b < nb; ++b) {
        const double lo = b == 0 ? -std::numeric_limits<double>::infinity() : levels[b - 1];
        const double hi = b == levels.size() ? std::numeric_limits<double>::infinity() : levels[b];
        const auto rings = isoband(c.grid, lo, hi);
        if (rings.empty()) continue;
        const std::string col = colormap(c.cmap, (static_cast<double>(b) + 0.5) / static_cast<double>(nb));
        // A hairline of the band's own colour closes the anti-aliasing seam to the next band.
        w.path(ring_path(rings, T), col, col, 0.4);
      }
    }
    for (double lv : levels) {
      const double t = rz.hi > rz.lo ? (lv - rz.lo) / (rz.hi - rz.lo) : 0.5;
      const std::string col = c.filled ? "#303030" : colormap(c.cmap, 0.85 * t);
      for (const auto& p : isolines(c.grid, lv)) {
        std::vector<double> X(p.x.size()), Y(p.y.size());
        for (std::size_t i = 0; i < p.x.size(); ++i) X[i] = T.px(p.x[i]), Y[i] = T.py(p.y[i]);
        w.polyline_px(X, Y, p.closed, col, c.filled ? 0.6 : 1.2);
        if (c.labels) {
          if (p.closed && !X.empty()) X.push_back(X.front()), Y.push_back(Y.front());
          placer.place(w, X, Y, tick_label(lv, levels.size() > 1 ? levels[1] - levels[0] : lv), T);
        }
      }
    }
  }

  // Bars.
  std::size_t ci = 0;
  std::vector<std::string> bar_colors(bars_.size());
  for (std::size_t bi = 0; bi < bars_.size(); ++bi) {
    const auto& b = bars_[bi];
    bar_colors[bi] = b.style.color.empty() ? palette()[ci++ % palette().size()] : b.style.color;
    const double group = 0.8, bw = group / static_cast<double>(bars_.size());
    for (std::size_t k = 0; k < b.values.size() && k < ncat; ++k) {
      const double xc = static_cast<double>(k) - group / 2 + bw * (static_cast<double>(bi) + 0.5);
      const double ya = std::min(0.0, b.values[k]), yb = std::max(0.0, b.values[k]);
      w.rect(T.px(xc - bw / 2 * 0.92), T.py(yb), T.px(xc + bw / 2 * 0.92) - T.px(xc - bw / 2 * 0.92),
             T.py(ya) - T.py(yb), bar_colors[bi], "#333333", 0.5);
    }
  }
  if (has_bars && y0 < 0 && y1 > 0) w.line(ml, T.py(0), ml + pw, T.py(0), "#222222", 0.8);

  // Reference lines.
  for (const auto& r : reflines_) {
    const std::string col = r.style.color.empty() ? "#555555" : r.style.color;
    const std::string dash = r.style.dash.empty() ? "5 4" : r.style.dash;
    if (r.horizontal) {
      w.line(ml, T.py(r.value), ml + pw, T.py(r.value), col, r.style.width, dash);
      // The label above the line, or below it when the line runs close to the top of the frame.
      const double ty = T.py(r.value) - 4 < mt + 12 ? T.py(r.value) + 13 : T.py(r.value) - 4;
      if (!r.label.empty()) w.text(ml + pw - 4, ty, r.label, 10, "end", col, true);
    } else {
      w.line(T.px(r.value), mt, T.px(r.value), mt + ph, col, r.style.width, dash);
      if (!r.label.empty()) w.text(T.px(r.value) + 4, mt + 12, r.label, 10, "start", col, true);
    }
  }

  // Lines and markers.
  std::vector<std::string> colors(lines_.size());
  for (std::size_t k = 0; k < lines_.size(); ++k) {
    const auto& l = lines_[k];
    colors[k] = l.style.color.empty() ? palette()[ci++ % palette().size()] : l.style.color;
    if (l.draw_line) w.polyline(T, l.x, l.y, colors[k], l.style.width, l.style.dash, l.style.opacity);
    if (!l.style.marker.empty())
      for (std::size_t i = 0; i < l.x.size() && i < l.y.size(); ++i)
        if (std::isfinite(l.x[i]) && std::isfinite(l.y[i]))
          w.marker(T.px(l.x[i]), T.py(l.y[i]), l.style.marker, l.style.marker_size, colors[k]);
  }
  for (const auto& a : annotations_) w.text(T.px(a.x) + 4, T.py(a.y) - 4, a.text, 10, "start", "#222222", true);
  w.end_clip();

  // Frame, ticks and labels.
  w.rect(ml, mt, pw, ph, "none", "#222222", 1.0);
  for (double v : xt) {
    if (v < std::min(x0, x1) || v > std::max(x0, x1)) continue;
    w.line(T.px(v), mt + ph, T.px(v), mt + ph + 5, "#222222", 1.0);
    w.text(T.px(v), mt + ph + 18, tick_label(v, xt.size() > 1 ? xt[1] - xt[0] : 1.0), 11, "middle");
  }
  if (has_bars)
    for (std::size_t k = 0; k < ncat; ++k)
      w.text(T.px(static_cast<double>(k)), mt + ph + 18, bars_.front().categories[k], 11, "middle");
  for (double v : yt) {
    if (v < std::min(y0, y1) || v > std::max(y0, y1)) continue;
    w.line(ml - 5, T.py(v), ml, T.py(v), "#222222", 1.0);
    w.text(ml - 8, T.py(v) + 4, tick_label(v, yt.size() > 1 ? yt[1] - yt[0] : 1.0), 11, "end");
  }
  if (!xlabel.empty()) w.text(ml + pw / 2, mt + ph + 40, xlabel, 13, "middle");
  if (!ylabel.empty()) w.text_rotated(ml - widest(yt, 11) - 16, mt + ph / 2, ylabel, 13);
  if (!title.empty()) w.text(ml + pw / 2, 24, title, 14, "middle", "#000000", false, true);

  // Colour bar: discrete bands for a filled contour, a continuous ramp otherwise.
  if (has_field && rz.valid() && rz.hi > rz.lo) {
    const double bx = ml + pw + 16, bw = 14;
    auto bar_y = [&](double v) { return mt + ph * (1 - (v - rz.lo) / (rz.hi - rz.lo)); };
    if (filled) {
      const std::size_t nb = fill_levels.size() + 1;
      for (std::size_t b = 0; b < nb; ++b) {
        const double lo = std::max(rz.lo, b == 0 ? rz.lo : fill_levels[b - 1]);
        const double hi = std::min(rz.hi, b == fill_levels.size() ? rz.hi : fill_levels[b]);
        if (hi <= lo) continue;
        w.rect(bx, bar_y(hi), bw, bar_y(lo) - bar_y(hi) + 0.3,
               colormap(field_cmap, (static_cast<double>(b) + 0.5) / static_cast<double>(nb)), "none", 0);
      }
    } else {
      const int nseg = 64;
      for (int k = 0; k < nseg; ++k) {
        const double t0 = static_cast<double>(k) / nseg;
        w.rect(bx, mt + ph * (1 - t0 - 1.0 / nseg), bw, ph / nseg + 0.5, colormap(field_cmap, t0 + 0.5 / nseg), "none",
               0);
      }
    }
    w.rect(bx, mt, bw, ph, "none", "#222222", 0.8);
    for (double v : zt) {
      const double yy = bar_y(v);
      w.line(bx + bw, yy, bx + bw + 4, yy, "#222222", 0.8);
      w.text(bx + bw + 7, yy + 4, tick_label(v, zt_step), 10, "start");
    }
    if (!field_label.empty()) w.text_rotated(bx + bw + 7 + zt_w + 18, mt + ph / 2, field_label, 12);
  }

  // Legend.
  if (show_legend) {
    w.rect(lx, ly, legend_w, legend_h, "#ffffff", "#999999", 0.6, 0.9);
    double yy = ly + 17;
    for (auto [k, is_bar] : entries) {
      if (is_bar) {
        w.rect(lx + 8, yy - 9, 22, 10, bar_colors[k], "#333333", 0.5);
        w.text(lx + 36, yy, bars_[k].label, 11, "start");
      } else {
        const auto& l = lines_[k];
        if (l.draw_line) w.line(lx + 6, yy - 4, lx + 32, yy - 4, colors[k], l.style.width, l.style.dash);
        if (!l.style.marker.empty()) w.marker(lx + 19, yy - 4, l.style.marker, l.style.marker_size, colors[k]);
        w.text(lx + 36, yy, l.label, 11, "start");
      }
      yy += 18;
    }
  }
  return w.finish();
}

}  // namespace tdk::plot

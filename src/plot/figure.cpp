#include "tdk/plot/figure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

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

Figure& Figure::line_right(std::vector<double> x, std::vector<double> y, std::string label, Style s) {
  lines_.push_back({std::move(x), std::move(y), std::move(label), std::move(s), true, true});
  return *this;
}

Figure& Figure::apply(const FigureStyle& st) {
  constexpr double kPxPerMm = 96.0 / 25.4, kPxPerPt = 96.0 / 72.0;
  if (!st.font_family.empty()) font_family = st.font_family;
  if (st.font_size_pt > 0) font_size = st.font_size_pt * kPxPerPt;
  if (st.width_mm > 0) width = st.width_mm * kPxPerMm;
  if (st.height_mm > 0) height = st.height_mm * kPxPerMm;
  if (st.cmap) {
    for (auto& c : contours_) c.cmap = *st.cmap;
    for (auto& h : heatmaps_) h.cmap = *st.cmap;
  }
  return *this;
}

std::optional<Colormap> colormap_from_name(const std::string& name) {
  if (name == "viridis") return Colormap::kViridis;
  if (name == "coolwarm") return Colormap::kCoolWarm;
  if (name == "gray" || name == "grey") return Colormap::kGray;
  return std::nullopt;
}

}  // namespace tdk::plot

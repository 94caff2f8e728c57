#pragma once
// tdk's own plotting: journal-style 2-D figures rendered to SVG (PNG through rsvg-convert).
// One Figure is one set of axes. Labels take any UTF-8 text (Chinese axis labels included).
//
//   plot::Figure f;
//   f.title = "Follower displacement"; f.xlabel = "cam angle (deg)"; f.ylabel = "s (mm)";
//   f.line(phi_deg, s_mm, "harmonic");
//   std::string svg = f.svg();
#include <optional>
#include <string>
#include <vector>

#include "tdk/core/text.hpp"

namespace tdk::plot {

/// A colour as an SVG colour string ("#1f77b4"). Empty: the next colour of the palette.
struct Style {
  std::string color{};
  double width = 1.6;        ///< line width, px
  std::string dash{};        ///< SVG dash array ("6 3"), empty for solid
  std::string marker{};      ///< "", "o", "s", "^", "x", "+", "d"
  double marker_size = 4.0;  ///< px (radius)
  double opacity = 1.0;

  // Named styles, so that one kind of line looks the same in every figure.
  /// A limit or requirement line: red, dashed.
  static Style limit();
  /// Reference geometry (walls, outlines): grey, thin.
  static Style outline();
  /// Points marked on the data: orange `marker`s of radius `size`, no line.
  static Style points(std::string marker = "o", double size = 4.5);
  /// A second reading of a curve (a model beside measurements, a slice): dashed, palette colour.
  static Style dashed(std::string dash = "5 3");
};

enum class Colormap { kViridis, kCoolWarm, kGray };

/// A regular grid of values z(x_i, y_j), stored row-major by y: z[j * x.size() + i].
struct Grid {
  std::vector<double> x, y, z;
  double at(std::size_t i, std::size_t j) const { return z[j * x.size() + i]; }
};

struct LineSeries {
  std::vector<double> x, y;
  std::string label;
  Style style;
  bool draw_line = true;
  bool right_axis = false;  ///< drawn against the second (right) y axis, which has its own unit
};
struct BarSeries {
  std::vector<std::string> categories;
  std::vector<double> values;
  std::string label;
  Style style;
};
struct ContourSeries {
  Grid grid;
  std::vector<double> levels;  ///< empty: about 10 nice levels
  bool filled = false;
  bool labels = true;  ///< level values along the lines
  Colormap cmap = Colormap::kViridis;
  std::string colorbar_label;
};
struct HeatmapSeries {
  Grid grid;
  Colormap cmap = Colormap::kViridis;
  std::string colorbar_label;
  bool annotate = false;  ///< print the value in each cell
};
struct RefLine {
  bool horizontal = true;
  double value = 0.0;
  std::string label;
  Style style;
};
/// A label of the data point (x, y): drawn beside the point, moved away from other labels, markers
/// and the legend, and kept inside the frame (with a thin leader when it had to move far).
struct Annotation {
  double x = 0, y = 0;
  std::string text;
};

/// Where the legend goes. kBest: the inside corner that hides no data, else below the plot.
/// kOutsideRight: beside the plot when the legend is narrow, else below it.
enum class LegendPos { kBest, kUpperRight, kUpperLeft, kLowerRight, kLowerLeft, kOutsideRight, kBelow, kNone };

/// The look of every figure of a run: the `[figure]` section of a study file.
struct FigureStyle {
  std::string font_family = "DejaVu Sans, Noto Sans CJK SC, sans-serif";
  double font_size_pt = 0;       ///< tick-label size in pt; 0: the figure's own (11 px)
  double width_mm = 0;           ///< 0: the figure's own width
  double height_mm = 0;          ///< 0: the figure's own height
  double png_dpi = 192;          ///< resolution of the PNG copies (--png)
  std::optional<Colormap> cmap;  ///< unset: each figure's own
};
/// Colour map by name ("viridis", "coolwarm", "gray"); nullopt for an unknown name.
std::optional<Colormap> colormap_from_name(const std::string& name);

class Figure {
 public:
  Figure() = default;
  /// The common figure: a title and the two axis labels (each with its unit, "time t (s)").
  Figure(std::string title, std::string xlabel, std::string ylabel);

  std::string title;   ///< wraps onto two lines, then shrinks, when wider than the figure
  std::string xlabel;  ///< with unit, e.g. "time (s)"
  std::string ylabel;
  std::string y2label;  ///< the right axis, for series added with line_right()/scatter_right()
  double width = 640;   ///< px (1 px = 1/96 in; see FigureStyle for mm)
  double height = 420;  ///< px
  std::optional<double> xmin, xmax, ymin, ymax, y2min, y2max;
  bool xlog = false, ylog = false;  ///< base-10 logarithmic axes (non-positive values are left out)
  double font_size = 11;            ///< tick labels and legend; axis labels +2, title +3, point labels -1
  bool equal_aspect = false;        ///< one unit on x the same length as on y (trajectories, gears)
  bool grid = true;
  LegendPos legend = LegendPos::kBest;
  std::string font_family = "DejaVu Sans, Noto Sans CJK SC, sans-serif";

  Figure& line(std::vector<double> x, std::vector<double> y, std::string label = {}, Style s = {});
  Figure& scatter(std::vector<double> x, std::vector<double> y, std::string label = {}, Style s = {});
  /// A curve in another unit, against the right y axis (`y2label`).
  Figure& line_right(std::vector<double> x, std::vector<double> y, std::string label = {}, Style s = {});
  /// Grouped bars: every bar series shares the categories of the first.
  Figure& bar(std::vector<std::string> categories, std::vector<double> values, std::string label = {}, Style s = {});
  Figure& contour(Grid g, std::vector<double> levels = {}, bool filled = false, std::string colorbar_label = {});
  Figure& heatmap(Grid g, std::string colorbar_label = {}, bool annotate = false);
  Figure& hline(double y, std::string label = {}, Style s = {});
  Figure& vline(double x, std::string label = {}, Style s = {});
  Figure& annotate(double x, double y, std::string text);

  /// The figure as a standalone SVG document.
  std::string svg() const;
  /// Applies a house style (font, size, colour map) to this figure.
  Figure& apply(const FigureStyle& st);

  const std::vector<LineSeries>& lines() const { return lines_; }
  const std::vector<BarSeries>& bars() const { return bars_; }
  const std::vector<ContourSeries>& contours() const { return contours_; }
  const std::vector<HeatmapSeries>& heatmaps() const { return heatmaps_; }
  const std::vector<RefLine>& reflines() const { return reflines_; }
  const std::vector<Annotation>& annotations() const { return annotations_; }

 private:
  std::vector<LineSeries> lines_;
  std::vector<BarSeries> bars_;
  std::vector<ContourSeries> contours_;
  std::vector<HeatmapSeries> heatmaps_;
  std::vector<RefLine> reflines_;
  std::vector<Annotation> annotations_;
};

/// "Nice" tick positions covering [lo, hi] with about `target` ticks (1-2-5 steps).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
/// Tick label text: shortest form that distinguishes the ticks.
std::string tick_label(double v, double step);
/// XML-escapes text for SVG/HTML (the core helper, here for the plot code).
using tdk::xml_escape;
/// The default palette (colour-blind safe, Okabe–Ito order).
const std::vector<std::string>& palette();

}  // namespace tdk::plot

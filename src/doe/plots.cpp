#include "tdk/doe/plots.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "tdk/doe/diagnostics.hpp"
#include "tdk/plot/figure.hpp"
#include "tdk/plot/surface.hpp"

namespace tdk::doe {

namespace {
// Runs shown in a scatter: all up to kMaxMarkers, else every stride-th (an SVG of 10^6 markers is
// ~60 MB and shows nothing more); the caption says so.
constexpr Eigen::Index kMaxMarkers = 5000;
Eigen::Index marker_stride(Eigen::Index n) { return n <= kMaxMarkers ? 1 : (n + kMaxMarkers - 1) / kMaxMarkers; }
std::string runs_label(Eigen::Index n) {
  const Eigen::Index k = marker_stride(n);
  return k == 1 ? std::string("runs") : fmt::format("runs (1 in {} of {} shown)", k, n);
}
}  // namespace

std::string main_effects_svg(const doe::RangeResult& r, const AnalyzeSpec& s, const std::string& title,
                             const std::string& ylabel) {
  // A factor's display name (from its column or term name), for the panel titles.
  auto shown = [&](const std::string& name) {
    for (std::size_t i = 0; i < s.factors.size(); ++i)
      if (s.factors[i] == name || (i < s.names.size() && s.names[i] == name)) return doe::factor_display(s, i);
    return name;
  };
  // One panel per factor on a common y range (Minitab's layout), the grand mean dashed.
  double lo = r.mean, hi = r.mean;
  for (const auto& fac : r.factors)
    for (double k : fac.k) lo = std::min(lo, k), hi = std::max(hi, k);
  const double pad = 0.08 * std::max(hi - lo, 1e-12);
  std::vector<std::string> svgs;
  for (const auto& fac : r.factors) {
    plot::Figure f;
    f.width = 250;
    f.height = 260;
    f.title = shown(fac.factor);
    std::string lv;
    for (double v : fac.level_values) lv += fmt::format("{}{:g}", lv.empty() ? "" : ", ", v);
    f.xlabel = "level: " + lv;
    f.ylabel = svgs.empty() ? ylabel : "";
    f.ymin = lo - pad;
    f.ymax = hi + pad;
    const double s = static_cast<double>(fac.k.size());
    // Limits chosen so the ticks fall on the whole levels 1..s.
    f.xmin = s > 2 ? 0.5 : 0.0;
    f.xmax = s > 2 ? s + 0.5 : s + 1.0;
    f.legend = plot::LegendPos::kNone;
    std::vector<double> x;
    for (std::size_t i = 0; i < fac.k.size(); ++i) x.push_back(static_cast<double>(i + 1));
    plot::Style st;
    st.marker = "o";
    st.color = plot::palette()[0];
    f.line(x, fac.k, fac.factor, st);
    plot::Style m;
    m.color = "#777777";
    m.dash = "5 3";
    m.width = 1.0;
    f.hline(r.mean, "", m);
    svgs.push_back(f.svg());
  }
  return plot::panels(svgs, static_cast<int>(std::min<std::size_t>(svgs.size(), 4)), "Main effects: " + title, true);
}

namespace {

// One pair (a, b) of factors of a fitted model, the others held at `slice` (coded units).
struct PairView {
  const RegressionResult& f;
  const Data& d;
  const AnalyzeSpec& s;
  const std::vector<double>& slice;
  std::size_t a, b;

  double actual(std::size_t i, double x) const { return d.centre.empty() ? x : d.centre[i] + d.half[i] * x; }
  std::string label(std::size_t i) const { return doe::factor_display(s, i); }
  // The model over an n × n grid of the pair's coded range, in actual units on the axes.
  plot::Grid grid(int n) const {
    plot::Grid g;
    std::vector<double> x = slice;
    for (int i = 0; i < n; ++i) {
      const double c = -1.0 + 2.0 * i / (n - 1);
      g.x.push_back(actual(a, c));
      g.y.push_back(actual(b, c));
    }
    for (int jy = 0; jy < n; ++jy)
      for (int ix = 0; ix < n; ++ix) {
        x[a] = -1.0 + 2.0 * ix / (n - 1);
        x[b] = -1.0 + 2.0 * jy / (n - 1);
        g.z.push_back(predict(f, x.data()));
      }
    return g;
  }
  std::string title(const std::string& resp) const {
    std::string held;
    for (std::size_t o = 0; o < s.names.size(); ++o)
      if (o != a && o != b)
        held += fmt::format("{}{} = {:.4g}", held.empty() ? "" : ", ", s.names[o], actual(o, slice[o]));
    return fmt::format("{} over {} and {}{}", resp, label(a), label(b), held.empty() ? "" : " (" + held + ")");
  }
};

// Filled contours over the pair, with the design points (thinned above kMaxMarkers) and the optimum.
plot::Figure pair_contour(const PairView& v, const std::string& resp, const std::vector<double>& px,
                          const std::vector<double>& py, bool mark_optimum) {
  constexpr int kGrid = 61;
  plot::Figure fig;
  fig.title = v.title(resp);
  fig.xlabel = v.label(v.a);
  fig.ylabel = v.label(v.b);
  fig.contour(v.grid(kGrid), {}, true, resp);
  const Eigen::Index n = v.d.x.rows();
  plot::Style ps;
  ps.color = "#000000";
  ps.marker = "o";
  ps.marker_size = 2.5;
  fig.scatter(px, py, marker_stride(n) == 1 ? "design points" : "design points, " + runs_label(n), ps);
  if (mark_optimum) {
    plot::Style os;
    os.color = "#d55e00";
    os.marker = "x";
    os.marker_size = 6;
    os.width = 2.4;
    fig.scatter({v.actual(v.a, v.slice[v.a])}, {v.actual(v.b, v.slice[v.b])}, "optimum", os);
  }
  fig.legend = plot::LegendPos::kNone;
  return fig;
}

// The same slice as a 3-D response surface, with the runs that lie on it. A coarser grid than the
// contour's keeps the SVG small (25 × 25 points).
std::string pair_surface(const PairView& v, const std::string& resp, int r, const std::vector<double>& px,
                         const std::vector<double>& py) {
  constexpr int kSurf = 25;
  plot::SurfaceFigure sf(v.grid(kSurf));
  sf.title = v.title(resp);
  sf.xlabel = v.label(v.a);
  sf.ylabel = v.label(v.b);
  sf.zlabel = resp;
  const Data& d = v.d;
  std::vector<double> sx, sy, sz;
  for (Eigen::Index i = 0, j = 0; i < d.x.rows(); i += marker_stride(d.x.rows()), ++j) {
    bool on = true;
    for (std::size_t o = 0; o < v.s.names.size(); ++o)
      if (o != v.a && o != v.b && std::fabs(d.x(i, static_cast<Eigen::Index>(o)) - v.slice[o]) > 1e-9) on = false;
    if (!on) continue;
    sx.push_back(px[static_cast<std::size_t>(j)]);
    sy.push_back(py[static_cast<std::size_t>(j)]);
    sz.push_back(d.y[static_cast<std::size_t>(r)](i));
  }
  if (!sx.empty()) sf.points(sx, sy, sz, runs_label(d.x.rows()));
  return sf.svg();
}

// Above kMaxMarkers runs: predicted vs actual (with the 1:1 line) and the internally studentized
// residuals vs predicted, their markers thinned.
void large_data_diagnostics(const RegressionResult& f, const Eigen::VectorXd& y, const std::string& resp,
                            std::vector<std::pair<std::string, std::string>>& out) {
  {
    plot::Figure fig;
    fig.title = f.response + ": predicted vs actual";
    fig.xlabel = "actual " + resp;
    fig.ylabel = "predicted " + resp;
    std::vector<double> ya, yp;
    for (Eigen::Index i = 0; i < y.size(); i += marker_stride(y.size()))
      ya.push_back(y(i)), yp.push_back(f.lf.fitted(i));
    const double lo = std::min(*std::min_element(ya.begin(), ya.end()), *std::min_element(yp.begin(), yp.end()));
    const double hi = std::max(*std::max_element(ya.begin(), ya.end()), *std::max_element(yp.begin(), yp.end()));
    plot::Style l;
    l.color = "#777777";
    l.dash = "5 3";
    fig.line({lo, hi}, {lo, hi}, "1:1", l);
    plot::Style p;
    p.marker = "o";
    fig.scatter(ya, yp, runs_label(y.size()), p);
    fig.legend = plot::LegendPos::kUpperLeft;
    out.emplace_back(f.response + "_predicted_vs_actual.svg", fig.svg());
  }
  {
    plot::Figure fig;
    fig.title = f.response + ": residuals vs predicted";
    fig.xlabel = "predicted " + resp;
    fig.ylabel = "internally studentized residual";
    std::vector<double> xp, rs;
    const double sd = std::sqrt(f.lf.mse);
    for (Eigen::Index i = 0; i < f.lf.fitted.size(); i += marker_stride(f.lf.fitted.size())) {
      xp.push_back(f.lf.fitted(i));
      rs.push_back(f.lf.residuals(i) / (sd * std::sqrt(std::max(1e-300, 1.0 - f.lf.leverage(i)))));
    }
    plot::Style p;
    p.marker = "o";
    fig.scatter(xp, rs, runs_label(f.lf.fitted.size()), p);
    plot::Style z;
    z.color = "#777777";
    z.width = 1.0;
    fig.hline(0.0, "", z);
    fig.legend = plot::LegendPos::kNone;
    out.emplace_back(f.response + "_residuals.svg", fig.svg());
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> regression_svgs(const RegressionResult& f, const Data& d, int r,
                                                                 const AnalyzeSpec& s, const std::vector<double>& slice,
                                                                 bool mark_optimum) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::size_t k = s.names.size();
  const std::string resp = doe::response_display(s, f.response);
  // Contours and surfaces over each pair of factors, the others held at the slice (the optimum, or the centre).
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = a + 1; b < k; ++b) {
      const PairView v{f, d, s, slice, a, b};
      std::vector<double> px, py;  // the design points of this pair, thinned
      for (Eigen::Index i = 0; i < d.x.rows(); i += marker_stride(d.x.rows())) {
        px.push_back(v.actual(a, d.x(i, static_cast<Eigen::Index>(a))));
        py.push_back(v.actual(b, d.x(i, static_cast<Eigen::Index>(b))));
      }
      out.emplace_back(fmt::format("{}_contour_{}_{}.svg", f.response, s.names[a], s.names[b]),
                       pair_contour(v, resp, px, py, mark_optimum).svg());
      out.emplace_back(fmt::format("{}_surface_{}_{}.svg", f.response, s.names[a], s.names[b]),
                       pair_surface(v, resp, r, px, py));
    }
  // The diagnostics (normal plot, residuals, predicted vs actual, Box–Cox, influence, perturbation,
  // interactions); above kMaxMarkers runs only the two that thin their markers.
  const Eigen::VectorXd& y = d.y[static_cast<std::size_t>(r)];
  if (y.size() > kMaxMarkers) {
    large_data_diagnostics(f, y, resp, out);
    return out;
  }
  doe::DiagnosticLabels labels;
  for (std::size_t i = 0; i < k; ++i) labels.factors.push_back(doe::factor_display(s, i));
  labels.response = resp;
  for (auto& [stem, fig] : doe::diagnostic_figures(f, d.x, y, labels)) {
    const std::string name = stem == "residuals_vs_predicted" ? "residuals" : stem;
    out.emplace_back(f.response + "_" + name + ".svg", fig.svg());
  }
  return out;
}

}  // namespace tdk::doe

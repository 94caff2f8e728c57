#include "tdk/feeding/figures.hpp"

#include <cmath>

#include <fmt/format.h>

#include "tdk/core/units.hpp"
#include "tdk/feeding/tables.hpp"

namespace tdk::feeding {

namespace u = units;

namespace {
std::vector<double> to_mm(std::vector<double> v) {
  for (auto& x : v) x = u::to_mm(x);
  return v;
}

// Y1 and Y2 (percent) against x: lines or markers, labels with `suffix`.
void add_rates(plot::Figure& fig, const std::vector<double>& x, const std::vector<double>& y1,
               const std::vector<double>& y2, bool lines, const std::string& suffix, double marker_size) {
  plot::Style m1, m2;
  m1.marker = "o";
  m2.marker = "s";
  m1.marker_size = m2.marker_size = marker_size;
  const std::string l1 = "Y1 synchronisation" + suffix, l2 = "Y2 feeding and picking success" + suffix;
  if (lines) {
    fig.line(x, y1, l1, m1);
    fig.line(x, y2, l2, m2);
  } else {
    fig.scatter(x, y1, l1, m1);
    fig.scatter(x, y2, l2, m2);
  }
}
}  // namespace

plot::Figure timing_figure(const FeedSpec& spec, const std::vector<BlockEvent>& ev, const CycleTiming& ct) {
  plot::Figure fig;
  fig.title = fmt::format("One line, one frame ({} rows × {} blocks), nominal blocks", spec.device.frame_rows,
                          spec.device.blocks_per_row);
  fig.xlabel = "time (s)";
  fig.ylabel = "distance to the pick-up point (mm)";
  fig.width = 820;
  fig.height = 480;
  fig.legend = plot::LegendPos::kOutsideRight;
  const auto paths = block_paths(spec, ev, 0, ct.period, 0.04);
  std::vector<double> px, py;
  std::size_t b = 0;
  for (const auto& e : ev) {
    if (e.line != 0) continue;
    const Path& p = paths[b++];
    plot::Style s;
    s.color = plot::palette()[static_cast<std::size_t>(e.row) % plot::palette().size()];
    s.width = 1.2;
    if (!p.first.empty()) fig.line(p.first, p.second, e.index == 0 ? fmt::format("row {}", e.row + 1) : "", s);
    if (e.fate != Fate::kDoubleFeed && !std::isnan(e.ready)) px.push_back(e.leave), py.push_back(0.0);
  }
  plot::Style ms;
  ms.color = "#000000";
  ms.marker = "x";
  fig.scatter(px, py, "pick", ms);
  plot::Style bar;
  bar.color = "#555555";
  bar.width = 1.0;
  bar.dash = "5 3";
  fig.hline(u::to_mm(spec.device.conveyor_length), "stop bar", bar);
  return fig;
}

plot::Figure lateral_push_figure(const FeedSpec& spec, const PushTrace& pt) {
  plot::Figure lat;
  lat.title = fmt::format("Lateral push of the frame ({} law)", spec.device.push_law);
  lat.xlabel = "time (s)";
  lat.ylabel = "frame displacement (mm)";
  lat.line(pt.t, to_mm(pt.x), "displacement");
  lat.legend = plot::LegendPos::kNone;
  return lat;
}

Table lateral_push_table(const PushTrace& pt) {
  return Table::from_columns({"time_s", "displacement_mm", "speed_mm_per_s", "acceleration_m_per_s2"},
                             {pt.t, to_mm(pt.x), to_mm(pt.v), pt.a});
}

plot::Figure replicate_figure(const SimResult& sr) {
  plot::Figure fig;
  fig.title = "Simulated success rate over replicate loads";
  fig.xlabel = "replicate";
  fig.ylabel = "rate (%)";
  std::vector<double> i, y1, y2;
  for (std::size_t k = 0; k < sr.replicates.size(); ++k) {
    i.push_back(static_cast<double>(k + 1));
    y1.push_back(100 * sr.replicates[k].sync_rate);
    y2.push_back(100 * sr.replicates[k].success_rate);
  }
  add_rates(fig, i, y1, y2, false, "", 2.5);
  return fig;
}

plot::Figure sweep_curve(const SweepSpec& w, const SweepResult& res) {
  plot::Figure fig;
  fig.title = "Simulated responses against " + w.labels[0];
  fig.xlabel = w.labels[0];
  fig.ylabel = "rate (%)";
  std::vector<double> x, y1, y2;
  for (std::size_t r = 0; r < res.runs.size(); ++r) {
    x.push_back(w.actual(r, 0));
    y1.push_back(100 * res.runs[r].sync_rate.mean);
    y2.push_back(100 * res.runs[r].success_rate.mean);
  }
  add_rates(fig, x, y1, y2, true, " (simulated)", 3);
  return fig;
}

plot::Figure sweep_surface(const SweepSpec& w, const doe::RegressionResult& model, const ResponseModel& m, int a, int b,
                           const std::string& who, bool filled) {
  const int N = 25;
  const auto code = [](int i) { return -1.0 + 2.0 * i / (N - 1); };
  const auto actual = [&w](int f, double c) {
    const auto k = static_cast<std::size_t>(f);
    return 0.5 * (w.low[k] + w.high[k]) + 0.5 * (w.high[k] - w.low[k]) * c;
  };
  plot::Grid g;
  for (int i = 0; i < N; ++i) {
    g.x.push_back(actual(a, code(i)));
    g.y.push_back(actual(b, code(i)));
  }
  std::vector<double> x0(w.keys.size(), 0.0);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      x0[static_cast<std::size_t>(a)] = code(i);
      x0[static_cast<std::size_t>(b)] = code(j);
      g.z.push_back(doe::predict(model, x0.data()));
    }
  plot::Figure f;
  f.title = who + ": " + m.label;
  f.xlabel = w.labels[static_cast<std::size_t>(a)];
  f.ylabel = w.labels[static_cast<std::size_t>(b)];
  f.width = 520;
  f.height = 420;
  f.contour(g, {}, filled, m.name);
  return f;
}

}  // namespace tdk::feeding

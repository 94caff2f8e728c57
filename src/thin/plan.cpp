// Groups, trips and the pairing of source and target groups.
#include "tdk/thin/plan.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "tdk/thin/route.hpp"

namespace tdk::thin {

namespace {

// Position along the finger axis and the line across it.
int along(CellRef c, FingerAxis a) { return a == FingerAxis::kLong ? c.col : c.row; }
int line(CellRef c, FingerAxis a) { return a == FingerAxis::kLong ? c.row : c.col; }
CellRef cell_at(int ln, int al, FingerAxis a) { return a == FingerAxis::kLong ? CellRef{ln, al} : CellRef{al, ln}; }

Point tool_centre(const PlacedTray& t, const Group& g, const PlanOptions& o) {
  Point p = cell_centre(t, g.cells.front());
  const double off = 0.5 * (o.fingers - 1) * g.spacing;
  p[o.axis == FingerAxis::kLong ? 0 : 1] += off;
  return p;
}

bool contains(const std::vector<CellRef>& v, CellRef c) { return std::find(v.begin(), v.end(), c) != v.end(); }

std::string cell_name(CellRef c) { return fmt::format("r{}c{}", c.row + 1, c.col + 1); }

}  // namespace

std::vector<Group> make_groups(const PlacedTray& t, const std::vector<CellRef>& cells, const PlanOptions& o,
                               int stride) {
  std::vector<CellRef> sorted = cells;
  std::sort(sorted.begin(), sorted.end(), [&](CellRef a, CellRef b) {
    return std::pair{line(a, o.axis), along(a, o.axis)} < std::pair{line(b, o.axis), along(b, o.axis)};
  });
  std::vector<CellRef> taken;
  std::vector<Group> out;
  const double spacing = stride * axis_pitch(t.tray, o.axis);
  for (CellRef c : sorted) {
    if (contains(taken, c)) continue;
    Group g;
    g.spacing = spacing;
    g.cells.push_back(c);
    taken.push_back(c);
    for (int k = 1; k < o.fingers; ++k) {
      const CellRef n = cell_at(line(c, o.axis), along(c, o.axis) + k * stride, o.axis);
      if (!contains(sorted, n) || contains(taken, n)) break;
      g.cells.push_back(n);
      taken.push_back(n);
    }
    g.tool = tool_centre(t, g, o);
    out.push_back(std::move(g));
  }
  return out;
}

Plan make_plan(const PlacedTray& source, const std::vector<CellRef>& picks, const PlacedTray& target,
               const std::vector<CellRef>& fills, const PlanOptions& o, const LegTime& leg) {
  Plan p;
  p.source_selected = static_cast<int>(picks.size());
  p.target_selected = static_cast<int>(fills.size());
  int left = std::min(p.source_selected, p.target_selected);
  if (o.plants > 0) left = std::min(left, o.plants);
  p.plants = left;
  std::vector<Group> src = make_groups(source, picks, o, o.source_stride);
  std::vector<Group> tgt = make_groups(target, fills, o, o.target_stride);

  // Pair the largest groups first (ties: the first in line order); split the longer one.
  auto largest = [](const std::vector<Group>& v) {
    std::size_t best = v.size();
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!v[i].cells.empty() && (best == v.size() || v[i].cells.size() > v[best].cells.size())) best = i;
    return best;
  };
  auto take = [&](std::vector<Group>& v, std::size_t i, std::size_t m, const PlacedTray& t) {
    Group head = v[i];
    head.cells.resize(m);
    head.tool = tool_centre(t, head, o);
    v[i].cells.erase(v[i].cells.begin(), v[i].cells.begin() + static_cast<std::ptrdiff_t>(m));
    if (!v[i].cells.empty()) v[i].tool = tool_centre(t, v[i], o);
    return head;
  };
  while (left > 0) {
    const std::size_t i = largest(src), j = largest(tgt);
    if (i == src.size() || j == tgt.size()) break;
    const std::size_t m = std::min({src[i].cells.size(), tgt[j].cells.size(), static_cast<std::size_t>(left)});
    Trip tr;
    tr.pick = take(src, i, m, source);
    tr.place = take(tgt, j, m, target);
    p.trips.push_back(std::move(tr));
    left -= static_cast<int>(m);
  }

  // Among trips of one size, the target groups go to the source groups for the least transfer.
  std::map<std::size_t, std::vector<std::size_t>> by_size;
  for (std::size_t k = 0; k < p.trips.size(); ++k) by_size[p.trips[k].pick.cells.size()].push_back(k);
  for (const auto& [size, idx] : by_size) {
    const int n = static_cast<int>(idx.size());
    if (n < 2) continue;
    std::vector<double> cost(static_cast<std::size_t>(n * n));
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        cost[static_cast<std::size_t>(a * n + b)] = leg(p.trips[idx[static_cast<std::size_t>(a)]].pick.tool,
                                                        p.trips[idx[static_cast<std::size_t>(b)]].place.tool);
    const auto col = min_cost_assignment(cost, n);
    std::vector<Group> places;
    for (std::size_t k : idx) places.push_back(p.trips[k].place);
    for (int a = 0; a < n; ++a)
      p.trips[idx[static_cast<std::size_t>(a)]].place =
          places[static_cast<std::size_t>(col[static_cast<std::size_t>(a)])];
  }
  for (const auto& t : p.trips)
    if (static_cast<int>(t.pick.cells.size()) == o.fingers) ++p.full_trips;
  p.source_left = p.source_selected - p.plants;
  p.target_left = p.target_selected - p.plants;
  return p;
}

std::vector<std::string> plan_problems(const Plan& p, const PlacedTray& source, const std::vector<CellRef>& picks,
                                       const PlacedTray& target, const std::vector<CellRef>& fills,
                                       const PlanOptions& o) {
  std::vector<std::string> out;
  std::vector<CellRef> used_src, used_tgt;
  int moved = 0;
  for (std::size_t k = 0; k < p.trips.size(); ++k) {
    const Trip& t = p.trips[k];
    if (t.pick.cells.size() != t.place.cells.size())
      out.push_back(
          fmt::format("trip {}: {} cells picked, {} placed", k + 1, t.pick.cells.size(), t.place.cells.size()));
    if (t.pick.cells.empty() || static_cast<int>(t.pick.cells.size()) > o.fingers)
      out.push_back(fmt::format("trip {}: {} cells for {} fingers", k + 1, t.pick.cells.size(), o.fingers));
    moved += static_cast<int>(t.pick.cells.size());
    for (auto [g, tr, stride, rule, used, what] :
         {std::tuple{&t.pick, &source, o.source_stride, &picks, &used_src, "source"},
          std::tuple{&t.place, &target, o.target_stride, &fills, &used_tgt, "target"}}) {
      const double want = stride * axis_pitch(tr->tray, o.axis);
      if (std::abs(g->spacing - want) > 1e-12)
        out.push_back(fmt::format("trip {}: {} spacing {:.3f} mm is not stride × pitch {:.3f} mm", k + 1, what,
                                  g->spacing * 1e3, want * 1e3));
      for (std::size_t i = 0; i < g->cells.size(); ++i) {
        const CellRef c = g->cells[i];
        if (!contains(*rule, c))
          out.push_back(fmt::format("trip {}: {} cell {} is not selected", k + 1, what, cell_name(c)));
        if (contains(*used, c)) out.push_back(fmt::format("trip {}: {} cell {} used twice", k + 1, what, cell_name(c)));
        used->push_back(c);
        // Finger i stands i spacings along the axis from finger 0: the cells must be there.
        const CellRef c0 = g->cells.front();
        const Point a = cell_centre(*tr, c0), b = cell_centre(*tr, c);
        const int ax = o.axis == FingerAxis::kLong ? 0 : 1;
        if (std::abs(b[ax] - a[ax] - static_cast<double>(i) * g->spacing) > 1e-9 ||
            std::abs(b[1 - ax] - a[1 - ax]) > 1e-9)
          out.push_back(fmt::format("trip {}: {} cell {} is not under finger {}", k + 1, what, cell_name(c), i + 1));
      }
    }
  }
  if (moved != p.plants) out.push_back(fmt::format("{} plants moved, the plan says {}", moved, p.plants));
  const int expect = std::min(static_cast<int>(picks.size()), static_cast<int>(fills.size()));
  if (o.plants == 0 && moved != expect) out.push_back(fmt::format("{} plants moved, {} could be", moved, expect));
  return out;
}

}  // namespace tdk::thin

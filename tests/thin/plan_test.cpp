// The pick-and-place plan on random tray pairs: every target filled once, every source used at
// most once, groups on one line at stride × pitch; the odd remainder and a partly filled target.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "tdk/thin/plan.hpp"

using namespace tdk::thin;

namespace {

tdk::tray::Tray make_tray(int rows, int cols, double pitch_long, double pitch_short) {
  tdk::tray::Tray t;
  t.name = "t";
  t.rows = rows;
  t.cols = cols;
  t.cells = rows * cols;
  t.length = pitch_long * cols + 0.01;
  t.width = pitch_short * rows + 0.01;
  return t;
}

double chebyshev(Point a, Point b) { return std::max(std::abs(a[0] - b[0]), std::abs(a[1] - b[1])); }

// The checks written out here, independently of plan_problems().
void expect_valid(const Plan& p, const PlacedTray& s, const std::vector<CellRef>& picks, const PlacedTray& t,
                  const std::vector<CellRef>& fills, const PlanOptions& o) {
  std::vector<int> src_use(static_cast<std::size_t>(s.tray.rows * s.tray.cols), 0);
  std::vector<int> tgt_use(static_cast<std::size_t>(t.tray.rows * t.tray.cols), 0);
  int moved = 0;
  for (const auto& trip : p.trips) {
    ASSERT_EQ(trip.pick.cells.size(), trip.place.cells.size());
    ASSERT_GE(trip.pick.cells.size(), 1u);
    ASSERT_LE(static_cast<int>(trip.pick.cells.size()), o.fingers);
    moved += static_cast<int>(trip.pick.cells.size());
    for (auto [g, tr, stride, use] : {std::tuple{&trip.pick, &s, o.source_stride, &src_use},
                                      std::tuple{&trip.place, &t, o.target_stride, &tgt_use}}) {
      const double pitch = o.axis == FingerAxis::kLong ? tdk::tray::pitch(tr->tray, tdk::tray::Side::kLong)
                                                       : tdk::tray::pitch(tr->tray, tdk::tray::Side::kShort);
      EXPECT_NEAR(g->spacing, stride * pitch, 1e-15);
      for (std::size_t i = 0; i < g->cells.size(); ++i) {
        const CellRef c = g->cells[i], c0 = g->cells.front();
        // Same line, i strides along the axis from the first cell.
        if (o.axis == FingerAxis::kLong) {
          EXPECT_EQ(c.row, c0.row);
          EXPECT_EQ(c.col, c0.col + static_cast<int>(i) * stride);
        } else {
          EXPECT_EQ(c.col, c0.col);
          EXPECT_EQ(c.row, c0.row + static_cast<int>(i) * stride);
        }
        ++(*use)[static_cast<std::size_t>(c.row * tr->tray.cols + c.col)];
      }
    }
  }
  for (const auto& c : picks) EXPECT_LE(src_use[static_cast<std::size_t>(c.row * s.tray.cols + c.col)], 1);
  int src_total = 0, tgt_total = 0;
  for (int u : src_use) src_total += u;
  for (int u : tgt_use) tgt_total += u;
  EXPECT_EQ(src_total, moved);
  EXPECT_EQ(tgt_total, moved);
  // Only selected cells are used; when the source suffices, every target cell is filled once.
  for (int r = 0; r < s.tray.rows; ++r)
    for (int c = 0; c < s.tray.cols; ++c)
      if (src_use[static_cast<std::size_t>(r * s.tray.cols + c)]) {
        EXPECT_NE(std::find(picks.begin(), picks.end(), CellRef{r, c}), picks.end());
      }
  for (int r = 0; r < t.tray.rows; ++r)
    for (int c = 0; c < t.tray.cols; ++c) {
      const bool sel = std::find(fills.begin(), fills.end(), CellRef{r, c}) != fills.end();
      const int u = tgt_use[static_cast<std::size_t>(r * t.tray.cols + c)];
      if (!sel) {
        EXPECT_EQ(u, 0);
      } else if (picks.size() >= fills.size() && o.plants == 0) {
        EXPECT_EQ(u, 1) << "target r" << r << "c" << c;
      }
    }
  EXPECT_EQ(moved, std::min(picks.size(), fills.size()));
  EXPECT_TRUE(plan_problems(p, s, picks, t, fills, o).empty());
}

}  // namespace

TEST(Plan, RandomTrayPairsGiveValidPlans) {
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> rows(1, 8), cols(1, 16), fingers(1, 4), stride(1, 2), pattern(0, 3), coin(0, 9);
  std::uniform_real_distribution<double> pitch(0.02, 0.06);
  for (int trial = 0; trial < 60; ++trial) {
    PlacedTray s{make_tray(rows(rng), cols(rng), pitch(rng), pitch(rng)), 0.0, 0.0};
    PlacedTray t{make_tray(rows(rng), cols(rng), pitch(rng), pitch(rng)), 0.0, 0.4};
    PlanOptions o;
    o.fingers = fingers(rng);
    o.axis = trial % 2 ? FingerAxis::kShort : FingerAxis::kLong;
    o.source_stride = stride(rng);
    o.target_stride = stride(rng);
    CellRule pr, fr;
    pr.pattern = static_cast<Pattern>(pattern(rng));
    fr.pattern = static_cast<Pattern>(pattern(rng));
    // About one cell in ten of the source has no seedling, one in ten of the target is full.
    for (int r = 0; r < s.tray.rows; ++r)
      for (int c = 0; c < s.tray.cols; ++c)
        if (coin(rng) == 0) pr.exclude.push_back({r, c});
    for (int r = 0; r < t.tray.rows; ++r)
      for (int c = 0; c < t.tray.cols; ++c)
        if (coin(rng) == 0) fr.exclude.push_back({r, c});
    const auto picks = select_cells(s.tray, pr), fills = select_cells(t.tray, fr);
    const Plan p = make_plan(s, picks, t, fills, o, chebyshev);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_valid(p, s, picks, t, fills, o);
  }
}

TEST(Plan, OddRemainderAndPartlyFilledTarget) {
  // 3 × 5 source (15 plants, 5 per row: two pairs and one single per row) into a 4 × 4 target with
  // two cells already filled (14 to fill): 14 plants, the source keeps one.
  PlacedTray s{make_tray(3, 5, 0.03, 0.03), 0.0, 0.0};
  PlacedTray t{make_tray(4, 4, 0.045, 0.045), 0.0, 0.2};
  CellRule fr;
  fr.exclude = {{0, 0}, {2, 3}};
  PlanOptions o;
  const auto picks = select_cells(s.tray, {}), fills = select_cells(t.tray, fr);
  ASSERT_EQ(fills.size(), 14u);
  const Plan p = make_plan(s, picks, t, fills, o, chebyshev);
  expect_valid(p, s, picks, t, fills, o);
  EXPECT_EQ(p.plants, 14);
  EXPECT_EQ(p.source_left, 1);
  EXPECT_EQ(p.target_left, 0);
  int singles = 0;
  for (const auto& tr : p.trips) singles += tr.pick.cells.size() == 1;
  // The target's two gaps leave two odd rows (3 cells each): two singles are unavoidable.
  EXPECT_EQ(singles, 2);
  // A source shorter than the target leaves the target partly filled.
  PlanOptions few;
  few.plants = 5;
  const Plan q = make_plan(s, picks, t, fills, few, chebyshev);
  EXPECT_EQ(q.plants, 5);
  EXPECT_EQ(q.target_left, 9);
  EXPECT_TRUE(plan_problems(q, s, picks, t, fills, few).empty());
}

TEST(Plan, PatternsSelectTheRightCells) {
  const auto t = make_tray(4, 6, 0.03, 0.03);
  CellRule r;
  r.pattern = Pattern::kEveryOtherRow;
  EXPECT_EQ(select_cells(t, r).size(), 12u);
  r.phase = 1;
  EXPECT_EQ(select_cells(t, r).front().row, 1);
  r.pattern = Pattern::kCheckerboard;
  EXPECT_EQ(select_cells(t, r).size(), 12u);
  r.pattern = Pattern::kAll;
  r.rows = {0};
  r.cols = {1, 2};
  EXPECT_EQ(select_cells(t, r).size(), 2u);
  r.pattern = Pattern::kEveryOtherRow;  // phase 1 takes rows 2, 4, …: row 1 alone gives none
  EXPECT_TRUE(select_cells(t, r).empty());
}

// Cells of the trays on the table, and the cells a rule selects.
#include "tdk/thin/layout.hpp"

#include <algorithm>

namespace tdk::thin {

Point cell_centre(const PlacedTray& t, CellRef c) {
  // Cells centred in the footprint: the rim is what the pitch leaves of each side.
  const double pl = tray::pitch(t.tray, tray::Side::kLong), ps = tray::pitch(t.tray, tray::Side::kShort);
  const double rim_l = 0.5 * (t.tray.length - pl * t.tray.cols), rim_s = 0.5 * (t.tray.width - ps * t.tray.rows);
  return {t.x + rim_l + (c.col + 0.5) * pl, t.y + rim_s + (c.row + 0.5) * ps};
}

const char* to_string(Pattern p) {
  switch (p) {
    case Pattern::kAll: return "all";
    case Pattern::kEveryOtherRow: return "every_other_row";
    case Pattern::kEveryOtherColumn: return "every_other_column";
    case Pattern::kCheckerboard: return "checkerboard";
  }
  return "?";
}

std::vector<CellRef> select_cells(const tray::Tray& t, const CellRule& r) {
  auto in = [](const std::vector<int>& v, int k) { return v.empty() || std::find(v.begin(), v.end(), k) != v.end(); };
  std::vector<CellRef> out;
  for (int row = 0; row < t.rows; ++row)
    for (int col = 0; col < t.cols; ++col) {
      bool take = in(r.rows, row) && in(r.cols, col);
      switch (r.pattern) {
        case Pattern::kAll: break;
        case Pattern::kEveryOtherRow: take = take && row % 2 == r.phase; break;
        case Pattern::kEveryOtherColumn: take = take && col % 2 == r.phase; break;
        case Pattern::kCheckerboard: take = take && (row + col) % 2 == r.phase; break;
      }
      const CellRef c{row, col};
      if (take && std::find(r.exclude.begin(), r.exclude.end(), c) == r.exclude.end()) out.push_back(c);
    }
  return out;
}

const char* to_string(FingerAxis a) { return a == FingerAxis::kLong ? "long" : "short"; }

double axis_pitch(const tray::Tray& t, FingerAxis a) {
  return tray::pitch(t, a == FingerAxis::kLong ? tray::Side::kLong : tray::Side::kShort);
}

}  // namespace tdk::thin

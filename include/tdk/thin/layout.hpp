#pragma once
// The two trays of a thinning job on the machine's table: where each cell's centre lies, and which
// cells a rule selects (the cells picked from the source, the cells filled in the target).
//
// Coordinates: x along the trays' long sides, y along their short sides, m. A tray's `x`, `y` is
// the corner of its footprint; its cells sit centred in the footprint at the tray's pitch.
#include <array>
#include <string>
#include <vector>

#include "tdk/tray/tray.hpp"

namespace tdk::thin {

/// A cell: `row` along the short side (0 … rows−1), `col` along the long side (0 … cols−1).
struct CellRef {
  int row = 0;
  int col = 0;
  friend bool operator==(const CellRef&, const CellRef&) = default;
};

/// A point on the table, m.
using Point = std::array<double, 2>;

/// A tray on the table.
struct PlacedTray {
  tray::Tray tray;
  double x = 0.0;  ///< footprint corner, m
  double y = 0.0;  ///< m
};

/// Centre of a cell, m.
Point cell_centre(const PlacedTray& t, CellRef c);

/// Which cells a rule takes. Patterns count from the first row/column (phase 0) or the second.
enum class Pattern {
  kAll,
  kEveryOtherRow,     ///< rows 1, 3, 5 … (phase 0) or 2, 4, … (phase 1)
  kEveryOtherColumn,  ///< columns likewise
  kCheckerboard,      ///< cells with row + col even (phase 0) or odd
};
const char* to_string(Pattern p);

struct CellRule {
  Pattern pattern = Pattern::kAll;
  int phase = 0;                 ///< 0 or 1
  std::vector<int> rows;         ///< only these rows (0-based); empty: all
  std::vector<int> cols;         ///< only these columns (0-based); empty: all
  std::vector<CellRef> exclude;  ///< source: cells without a seedling; target: cells already filled
};

/// The cells a rule selects, row by row, columns ascending.
std::vector<CellRef> select_cells(const tray::Tray& t, const CellRule& r);

/// The axis the fingers stand along: the trays' long side (x) or short side (y).
enum class FingerAxis { kLong, kShort };
const char* to_string(FingerAxis a);
/// Cell pitch of a tray along the finger axis, m.
double axis_pitch(const tray::Tray& t, FingerAxis a);

}  // namespace tdk::thin

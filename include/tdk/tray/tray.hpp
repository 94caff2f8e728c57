#pragma once
// Plug trays: a catalogue of standard trays (../shared/notes/design-equations.md, part 3; seed 001,
// §2.2), the pitch along each side, the cell's ridge angle (seed 001, eq. 7), and the pitch step a
// spacing mechanism must make between two trays.
#include <optional>
#include <string>
#include <vector>

namespace tdk::tray {

/// One tray, SI. Cells lie in `rows` × `cols`, the columns along the long side (`length`).
struct Tray {
  std::string name;   ///< key, e.g. "cn72", "seed001_128"
  std::string label;  ///< in words, e.g. "72-cell, 540 × 280 mm (China)"
  int cells = 0;
  int rows = 0;                          ///< along the short side
  int cols = 0;                          ///< along the long side
  double length = 0.0;                   ///< footprint, long side, m
  double width = 0.0;                    ///< footprint, short side, m
  std::optional<double> pitch_long;      ///< measured cell pitch along the long side, m (default length/cols)
  std::optional<double> pitch_short;     ///< along the short side, m (default width/rows)
  std::optional<double> cell_top;        ///< l₁, cell top side, m
  std::optional<double> cell_bottom;     ///< l₂, cell bottom side, m
  std::optional<double> depth;           ///< h_k, cell depth, m
  std::optional<double> ridge_measured;  ///< θ as measured (seed 001 gives 11.2° / 11.9°), rad
  std::string source;                    ///< where the figures come from

  bool has_cell_geometry() const { return cell_top && cell_bottom && depth; }
};

enum class Side { kLong, kShort };
const char* to_string(Side s);

/// Cell pitch along a side: the measured value, else footprint/count (an upper bound that ignores
/// the rim, design-equations.md part 3). m.
double pitch(const Tray& t, Side s);

/// Ridge angle of the cell wall from the vertical, seed 001, eq. (7): θ = arctan((l₁ − l₂)/(2h_k)), rad.
/// Precondition: has_cell_geometry().
double ridge_angle(const Tray& t);

/// Every problem with a tray's figures, in words ("cell bottom 30 mm is larger than the top 22 mm").
std::vector<std::string> tray_problems(const Tray& t);

/// The built-in trays: China 540 × 280 (50/72/105/128/200), Japan 300 × 590 (128/200/288) and the
/// seed's measured 72- and 128-cell trays.
const std::vector<Tray>& catalogue();
/// A tray by name from `extra` (user trays, searched first) or the catalogue; null if none.
const Tray* find_tray(const std::string& name, const std::vector<Tray>& extra = {});

/// The pitch step from tray a to tray b along each side, m (b − a).
struct PitchStep {
  std::string from, to;
  double pitch_from_long = 0, pitch_to_long = 0, step_long = 0;
  double pitch_from_short = 0, pitch_to_short = 0, step_short = 0;
};
PitchStep pitch_step(const Tray& a, const Tray& b);

}  // namespace tdk::tray

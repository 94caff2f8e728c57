// Plug-tray catalogue and geometry (design-equations.md part 3; seed 001, §2.2).
#include "tdk/tray/tray.hpp"

#include <cmath>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"

namespace tdk::tray {

using units::from_mm;

const char* to_string(Side s) { return s == Side::kLong ? "long" : "short"; }

double pitch(const Tray& t, Side s) {
  if (s == Side::kLong) return t.pitch_long ? *t.pitch_long : t.length / t.cols;
  return t.pitch_short ? *t.pitch_short : t.width / t.rows;
}

double ridge_angle(const Tray& t) {
  TDK_ASSERT(t.has_cell_geometry());
  return std::atan((*t.cell_top - *t.cell_bottom) / (2.0 * *t.depth));  // seed 001, eq. (7)
}

std::vector<std::string> tray_problems(const Tray& t) {
  std::vector<std::string> p;
  if (t.rows <= 0 || t.cols <= 0)
    p.push_back(fmt::format("layout {} × {} needs positive rows and columns", t.rows, t.cols));
  if (t.cells != t.rows * t.cols)
    p.push_back(fmt::format("{} cells do not fill a {} × {} layout ({})", t.cells, t.rows, t.cols, t.rows * t.cols));
  if (!(t.length > 0.0) || !(t.width > 0.0)) p.push_back("footprint must be positive");
  if (t.cell_top && t.cell_bottom && *t.cell_bottom > *t.cell_top)
    p.push_back(fmt::format("cell bottom {:.4g} mm is larger than the top {:.4g} mm (cells taper downwards)",
                            units::to_mm(*t.cell_bottom), units::to_mm(*t.cell_top)));
  if (t.cell_top && t.rows > 0 && t.cols > 0 && *t.cell_top > pitch(t, Side::kLong) + 1e-12)
    p.push_back(fmt::format("cell top {:.4g} mm is larger than the pitch {:.4g} mm along the long side",
                            units::to_mm(*t.cell_top), units::to_mm(pitch(t, Side::kLong))));
  return p;
}

namespace {
Tray make(std::string name, std::string label, int rows, int cols, double L_mm, double W_mm, std::string source) {
  Tray t;
  t.name = std::move(name);
  t.label = std::move(label);
  t.rows = rows;
  t.cols = cols;
  t.cells = rows * cols;
  t.length = from_mm(L_mm);
  t.width = from_mm(W_mm);
  t.source = std::move(source);
  return t;
}
}  // namespace

const std::vector<Tray>& catalogue() {
  static const std::vector<Tray> c = [] {
    const std::string cn =
        "Chinese standard footprint 540 × 280 mm (design-equations.md part 3); pitch = footprint/count";
    const std::string jp =
        "Japanese MAFF/JA standard 300 × 590 mm (design-equations.md part 3); pitch = footprint/count";
    std::vector<Tray> v;
    v.push_back(make("cn50", "50-cell, 540 × 280 mm (China)", 5, 10, 540, 280, cn));
    v.push_back(make("cn72", "72-cell, 540 × 280 mm (China)", 6, 12, 540, 280, cn));
    v.push_back(make("cn105", "105-cell, 540 × 280 mm (China)", 7, 15, 540, 280, cn));
    v.push_back(make("cn128", "128-cell, 540 × 280 mm (China)", 8, 16, 540, 280, cn));
    v.push_back(make("cn200", "200-cell, 540 × 280 mm (China)", 10, 20, 540, 280, cn));
    Tray j128 = make("jp128", "128-cell, 590 × 300 mm (Japan)", 8, 16, 590, 300, jp);
    j128.cell_top = from_mm(30);
    j128.depth = from_mm(45);
    v.push_back(j128);
    Tray j200 = make("jp200", "200-cell, 590 × 300 mm (Japan)", 10, 20, 590, 300, jp);
    j200.cell_top = from_mm(25);
    j200.depth = from_mm(45);
    v.push_back(j200);
    Tray j288 = make("jp288", "288-cell, 590 × 300 mm (Japan)", 12, 24, 590, 300, jp);
    j288.cell_top = from_mm(20);
    j288.depth = from_mm(40);
    v.push_back(j288);
    // The seed's measured trays (seed 001, §2.2 (1)-(2)); footprint taken as the Chinese standard.
    Tray s72 = make("seed001_72", "72-cell of Cui et al. 2022 (40/22/40 mm)", 6, 12, 540, 280,
                    "Cui et al. 2022, §2.2: top 40, bottom 22, depth 40 mm, ridge 11.2° measured");
    s72.cell_top = from_mm(40);
    s72.cell_bottom = from_mm(22);
    s72.depth = from_mm(40);
    s72.ridge_measured = units::to_rad(11.2);
    v.push_back(s72);
    Tray s128 = make("seed001_128", "128-cell of Cui et al. 2022 (30/13/36 mm)", 8, 16, 540, 280,
                     "Cui et al. 2022, §2.2: top 30, bottom 13, depth 36 mm, ridge 11.9° measured");
    s128.cell_top = from_mm(30);
    s128.cell_bottom = from_mm(13);
    s128.depth = from_mm(36);
    s128.ridge_measured = units::to_rad(11.9);
    v.push_back(s128);
    return v;
  }();
  return c;
}

const Tray* find_tray(const std::string& name, const std::vector<Tray>& extra) {
  for (const auto& t : extra)
    if (t.name == name) return &t;
  for (const auto& t : catalogue())
    if (t.name == name) return &t;
  return nullptr;
}

PitchStep pitch_step(const Tray& a, const Tray& b) {
  PitchStep s;
  s.from = a.name;
  s.to = b.name;
  s.pitch_from_long = pitch(a, Side::kLong);
  s.pitch_to_long = pitch(b, Side::kLong);
  s.step_long = s.pitch_to_long - s.pitch_from_long;
  s.pitch_from_short = pitch(a, Side::kShort);
  s.pitch_to_short = pitch(b, Side::kShort);
  s.step_short = s.pitch_to_short - s.pitch_from_short;
  return s;
}

}  // namespace tdk::tray

// Study-file sections of the shared tray data (see docs/study-cam.md).
#include "tdk/tray/study.hpp"

#include <cmath>

#include <fmt/format.h>

#include "tdk/core/units.hpp"

namespace tdk::tray {

using io::Bounds;
namespace u = tdk::units;

std::vector<Tray> parse_user_trays(io::Section root) {
  std::vector<Tray> out;
  for (io::Section t : root.sections("tray")) {
    Tray x;
    x.name = t.string("name");
    x.label = t.string("label", x.name);
    x.rows = static_cast<int>(t.integer("rows", std::nullopt, 1, 1000));
    x.cols = static_cast<int>(t.integer("cols", std::nullopt, 1, 1000));
    x.cells = static_cast<int>(t.integer("cells", static_cast<long long>(x.rows) * x.cols, 1, 1000000));
    x.length = t.quantity("length_mm", u::mm, std::nullopt, Bounds::positive());
    x.width = t.quantity("width_mm", u::mm, std::nullopt, Bounds::positive());
    if (t.has("pitch_long_mm")) x.pitch_long = t.quantity("pitch_long_mm", u::mm, std::nullopt, Bounds::positive());
    if (t.has("pitch_short_mm")) x.pitch_short = t.quantity("pitch_short_mm", u::mm, std::nullopt, Bounds::positive());
    if (t.has("cell_top_mm")) x.cell_top = t.quantity("cell_top_mm", u::mm, std::nullopt, Bounds::positive());
    if (t.has("cell_bottom_mm")) x.cell_bottom = t.quantity("cell_bottom_mm", u::mm, std::nullopt, Bounds::positive());
    if (t.has("depth_mm")) x.depth = t.quantity("depth_mm", u::mm, std::nullopt, Bounds::positive());
    if (t.has("ridge_angle_deg"))
      x.ridge_measured = t.quantity("ridge_angle_deg", u::deg, std::nullopt, Bounds::open(0.0, 0.5 * u::kPi));
    x.source = t.string("source", "user tray in " + (t.path().empty() ? std::string("study") : t.path()));
    if (x.rows > 0 && x.cols > 0 && x.length > 0 && x.width > 0)
      for (const auto& p : tray_problems(x)) {
        const bool cell = p.find("cell bottom") != std::string::npos;
        t.problem(cell ? "cell_bottom_mm" : (p.find("cell top") != std::string::npos ? "cell_top_mm" : "cells"),
                  fmt::format("tray '{}': {}", x.name, p));
      }
    out.push_back(std::move(x));
  }
  return out;
}

const Tray* resolve_tray(io::Section s, const std::string& key, const std::string& name,
                         const std::vector<Tray>& user) {
  const Tray* t = find_tray(name, user);
  if (!t) {
    std::string names;
    for (const auto& x : user) names += x.name + " ";
    for (const auto& x : catalogue()) names += x.name + " ";
    s.problem(key, fmt::format("unknown tray '{}'", name), "one of: " + names + "(or a [[tray]] of the study)");
  }
  return t;
}

const char* to_string(PitchRule r) {
  switch (r) {
    case PitchRule::kLong: return "long";
    case PitchRule::kShort: return "short";
    case PitchRule::kLegacyCellTop: return "legacy_cell_top";
  }
  return "?";
}

PitchRule parse_pitch_rule(io::Section s, const std::string& key) {
  const std::string v = s.choice(key, {"long", "short", "legacy_cell_top"}, "long");
  if (v == "short") return PitchRule::kShort;
  if (v == "legacy_cell_top") return PitchRule::kLegacyCellTop;
  return PitchRule::kLong;
}

std::optional<double> tray_spacing(io::Section s, const std::string& key, const Tray& t, PitchRule rule) {
  if (rule == PitchRule::kLong) return pitch(t, Side::kLong);
  if (rule == PitchRule::kShort) return pitch(t, Side::kShort);
  if (!t.cell_top) {
    s.problem(key, fmt::format("tray '{}' has no cell top size for pitch = \"legacy_cell_top\"", t.name),
              "give cell_top_mm in a [[tray]] or use pitch = \"long\"");
    return std::nullopt;
  }
  return *t.cell_top;  // the paper's spacing: the cell top size (30/40/50 mm)
}

Finger parse_finger(io::Section s) {
  Finger f;
  f.root_opening = s.quantity("root_opening_mm", u::mm, f.root_opening, Bounds::positive());
  f.included_angle = s.quantity("included_angle_deg", u::deg, f.included_angle, Bounds::closed(0.0, 0.5 * u::kPi));
  f.entry_angle = s.quantity("entry_angle_deg", u::deg, f.entry_angle, Bounds::closed(0.0, 0.5 * u::kPi));
  const std::string conv = s.choice("entry_angle_from", {"horizontal", "vertical", "wall"}, "vertical");
  f.convention = conv == "horizontal" ? EntryConvention::kHorizontal
                 : conv == "wall"     ? EntryConvention::kWall
                                      : EntryConvention::kVertical;
  f.needle_spacing = s.quantity("needle_spacing_mm", u::mm, f.needle_spacing, Bounds::positive());
  f.edge_distance = s.quantity("edge_distance_mm", u::mm, f.edge_distance, Bounds::positive());
  if (s.has("needle_length_mm"))
    f.needle_length = s.quantity("needle_length_mm", u::mm, std::nullopt, Bounds::positive());
  if (s.has("insertion_depth_mm"))
    f.insertion_depth = s.quantity("insertion_depth_mm", u::mm, std::nullopt, Bounds::positive());
  return f;
}

NeedleOptions parse_needle_options(io::Section s) {
  NeedleOptions o;
  o.ridge = s.choice("ridge", {"computed", "measured"}, "computed") == "measured" ? RidgeSource::kMeasured
                                                                                  : RidgeSource::kComputed;
  o.length_form = s.choice("length_form", {"printed", "geometric"}, "printed") == "geometric"
                      ? NeedleLengthForm::kGeometric
                      : NeedleLengthForm::kPrinted;
  return o;
}

}  // namespace tdk::tray

#pragma once
// The study-file sections of the shared tray data (docs/study-cam.md), read by the cam, tray and
// needle studies of the cam end-effector paper: [[tray]] user trays, a tray's pitch rule, [finger]
// and [needle]. Every reader records its problems in the study; the caller calls Study::finish().
#include <optional>
#include <string>
#include <vector>

#include "tdk/io/study.hpp"
#include "tdk/tray/needle.hpp"
#include "tdk/tray/tray.hpp"

namespace tdk::tray {

/// [[tray]]: user trays (name, cells, rows, cols, length_mm, width_mm, pitch_long_mm, pitch_short_mm,
/// cell_top_mm, cell_bottom_mm, depth_mm, ridge_angle_deg, label). Impossible trays are problems.
std::vector<Tray> parse_user_trays(io::Section root);

/// A tray by name (user trays first); records a problem at `key` when unknown.
const Tray* resolve_tray(io::Section s, const std::string& key, const std::string& name, const std::vector<Tray>& user);

/// How a tray becomes a finger spacing.
enum class PitchRule { kLong, kShort, kLegacyCellTop };
PitchRule parse_pitch_rule(io::Section s, const std::string& key);
/// The spacing the fingers need for a tray; nullopt (and a problem at `key`) when the rule needs a
/// figure the tray lacks.
std::optional<double> tray_spacing(io::Section s, const std::string& key, const Tray& t, PitchRule rule);
const char* to_string(PitchRule r);

/// [finger]: the seed's finger as defaults.
Finger parse_finger(io::Section s);
/// [needle]: ridge = "computed" | "measured", length_form = "printed" | "geometric".
NeedleOptions parse_needle_options(io::Section s);

}  // namespace tdk::tray

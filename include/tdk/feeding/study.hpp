#pragma once
// Reading a feeding study (TOML) into a FeedSpec: sections [block], [device], [pickup], [paper],
// [simulate]. Every key names its unit; problems are recorded in the io::Study (throw at finish()).
// The defaults are FeedSpec's member initialisers (spec.hpp), written nowhere else.
#include <string>
#include <vector>

#include "tdk/core/error.hpp"
#include "tdk/feeding/spec.hpp"
#include "tdk/io/study.hpp"

namespace tdk::feeding {

struct FeedParseOptions {
  /// Dotted keys set on the command line (flags, --set). A quantity the study may give in either
  /// of two units (device.lateral_acceleration_mm_per_s2 or _m_per_s2): when the study has both
  /// and exactly one of them is overridden, the overridden one is read and the other is ignored.
  std::vector<std::string> overridden;
  /// Also record the problems of validate_for_simulation() at their keys.
  bool for_simulation = false;
};

/// Reads the feeding sections of `root`; defaults are the seed-003 device. Cross-key problems
/// (validate()) are recorded at the key concerned.
FeedSpec parse_feed_spec(io::Section root, const FeedParseOptions& opt = {});

/// Problems between keys of a spec (each key's own range is checked by the parser): each names the
/// dotted key, its value and the bound it breaks. Empty when the spec is consistent.
std::vector<Problem> validate(const FeedSpec& s);

/// What makes a simulation of the spec impossible, although the limits can still be evaluated
/// (they report the same conditions as failed limits): a tilt at which the belt cannot carry a
/// block (eq. 8), a row longer than the tray (eq. 3), a block wider than the partition spacing
/// (eq. 1). Each names the dotted key, its value and the bound.
std::vector<Problem> validate_for_simulation(const FeedSpec& s);

}  // namespace tdk::feeding

#pragma once
// Small text helpers shared by the writers (SVG, HTML).
#include <string>
#include <string_view>

namespace tdk {

/// Escapes &, <, > and " for XML text and attribute values (SVG, HTML).
std::string xml_escape(std::string_view s);

/// `v` with `decimals` decimals for a summary line, never "-0.00": a value that rounds to zero is
/// printed without a sign. "inf"/"nan" as such.
std::string fixed(double v, int decimals);
/// The same with the sign always shown ("+1.20", "-0.35"), except for a value that rounds to zero ("0.00").
std::string signed_fixed(double v, int decimals);
/// `v` to `significant` digits with its sign ("+0.191", "-0.0109"); zero is "0", never "+0" or "-0".
std::string signed_general(double v, int significant);

}  // namespace tdk

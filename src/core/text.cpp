#include "tdk/core/text.hpp"

#include <cmath>

#include <fmt/format.h>

namespace tdk {

std::string xml_escape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string fixed(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  // "-0.00" (a negative value that rounds to zero) loses its sign.
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string signed_fixed(double v, int decimals) {
  std::string s = fixed(v, decimals);
  const bool zero = s.find_first_not_of("0.") == std::string::npos;
  if (!zero && s.front() != '-' && std::isfinite(v)) s.insert(0, "+");
  return s;
}

std::string signed_general(double v, int significant) {
  if (v == 0.0) return "0";
  return fmt::format("{:+.{}g}", v, significant);
}

}  // namespace tdk

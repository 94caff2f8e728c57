#include "tdk/core/error.hpp"

#include <fmt/format.h>

namespace tdk {

std::string excerpt(std::string_view s, std::size_t max_chars) {
  if (s.size() <= max_chars) return std::string(s);
  std::size_t cut = max_chars;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // a UTF-8 continuation byte
  return fmt::format("{}… ({} more bytes)", s.substr(0, cut), s.size() - cut);
}

void throw_out_of_memory(std::string_view what) {
  throw RuntimeError(fmt::format("out of memory while building {}", what));
}

std::string Problem::str() const {
  constexpr std::size_t kField = 2000;
  std::string s;
  if (!file.empty()) {
    s += excerpt(file, kField);
    if (line > 0) s += fmt::format(":{}", line);
    if (column > 0) s += fmt::format(":{}", column);
    s += ": ";
  }
  if (!key.empty()) s += fmt::format("`{}`: ", excerpt(key, kField));
  s += excerpt(message, kField);
  if (!hint.empty()) s += fmt::format(" (hint: {})", excerpt(hint, kField));
  return s;
}

namespace {
std::string join(const std::vector<Problem>& ps) {
  std::string s;
  for (const auto& p : ps) {
    if (!s.empty()) s += '\n';
    s += p.str();
  }
  return s;
}
}  // namespace

InputError::InputError(std::vector<Problem> problems)
    : std::runtime_error(join(problems)), problems_(std::move(problems)) {}
InputError::InputError(Problem problem) : InputError(std::vector<Problem>{std::move(problem)}) {}

}  // namespace tdk

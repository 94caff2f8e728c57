#include "tdk/core/check.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace tdk {

std::string Check::bound_text() const {
  const bool lo = std::isfinite(lower), hi = std::isfinite(upper);
  if (lo && hi) return fmt::format("{:.6g} … {:.6g}", lower, upper);
  if (lo) return fmt::format("≥ {:.6g}", lower);
  if (hi) return fmt::format("≤ {:.6g}", upper);
  return "any";
}

Check make_check(std::string id, std::string name, std::string unit, double value, double lower, double upper,
                 std::string note) {
  Check c;
  c.id = std::move(id);
  c.name = std::move(name);
  c.unit = std::move(unit);
  c.value = value;
  c.lower = lower;
  c.upper = upper;
  c.note = std::move(note);
  const double m_lo = value - lower, m_hi = upper - value;
  c.margin = std::min(m_lo, m_hi);
  c.pass = std::isfinite(value) && value >= lower && value <= upper;
  if (!std::isfinite(value)) c.margin = std::numeric_limits<double>::quiet_NaN();
  return c;
}

bool CheckList::all_pass() const {
  return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.pass; });
}

std::size_t CheckList::failures() const {
  return static_cast<std::size_t>(std::count_if(checks.begin(), checks.end(), [](const Check& c) { return !c.pass; }));
}

const Check* CheckList::find(const std::string& id) const {
  for (const auto& c : checks)
    if (c.id == id) return &c;
  return nullptr;
}

namespace {
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json CheckList::to_json() const {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& c : checks) {
    arr.push_back({{"id", c.id},
                   {"requirement", c.name},
                   {"unit", c.unit},
                   {"value", num(c.value)},
                   {"lower", num(c.lower)},
                   {"upper", num(c.upper)},
                   {"pass", c.pass},
                   {"margin", num(c.margin)},
                   {"note", c.note}});
  }
  return arr;
}

Table CheckList::to_table() const {
  Table t({"id", "requirement", "unit", "value", "lower", "upper", "pass", "margin", "note"});
  for (const auto& c : checks)
    t.add_row(
        {c.id, c.name, c.unit, c.value, c.lower, c.upper, std::string(c.pass ? "pass" : "FAIL"), c.margin, c.note});
  return t;
}

std::string CheckList::to_text() const {
  std::string s;
  for (const auto& c : checks)
    s += fmt::format("  {:<4} {:<48} {:>12.6g} {:<5} {:<22} margin {:+.4g} {}\n", c.pass ? "ok" : "FAIL", c.name,
                     c.value, c.unit, c.bound_text(), c.margin, c.note);
  return s;
}

std::string CheckList::brief(const std::string& what) const {
  std::string s = fmt::format("{} of {} {} met", checks.size() - failures(), checks.size(), what);
  std::string sep = "; not met: ";
  for (const auto& c : checks) {
    if (c.pass) continue;
    const std::string value = std::isfinite(c.value) ? fmt::format("{:.4g}", c.value) : std::string("not finite");
    s += fmt::format("{}{} = {}{}{} (needs {})", sep, c.id, value, c.unit.empty() ? "" : " ", c.unit, c.bound_text());
    sep = ", ";
  }
  return s;
}

}  // namespace tdk

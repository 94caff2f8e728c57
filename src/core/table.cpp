#include "tdk/core/table.hpp"

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tdk/core/error.hpp"

namespace tdk {

Table& Table::add_row(std::vector<Cell> row) {
  TDK_ASSERT(row.size() == columns_.size());
  rows_.push_back(std::move(row));
  return *this;
}

Table Table::from_columns(std::vector<std::string> names, const std::vector<std::vector<double>>& cols) {
  TDK_ASSERT(names.size() == cols.size());
  Table t(std::move(names));
  const std::size_t n = cols.empty() ? 0 : cols.front().size();
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<Cell> row;
    row.reserve(cols.size());
    for (const auto& c : cols) row.emplace_back(c[i]);
    t.add_row(std::move(row));
  }
  return t;
}

std::size_t Table::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  return npos;
}

nlohmann::json Table::to_json() const {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& r : rows_) {
    nlohmann::json o = nlohmann::json::object();
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      std::visit(
          [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, double>) {
              if (std::isfinite(v))
                o[columns_[i]] = v;
              else
                o[columns_[i]] = nullptr;
            } else {
              o[columns_[i]] = v;
            }
          },
          r[i]);
    }
    arr.push_back(std::move(o));
  }
  return arr;
}

namespace {
std::string number_text(double v) {
  if (!std::isfinite(v)) return "";
  std::string s = fmt::format("{}", v);  // shortest text that reads back as v
  if (s.size() <= 16) return s;
  // Unit conversions leave an ulp or two of noise on values that were exact decimals in the study
  // (30° -> rad -> ° = 29.999999999999996): a value within 2 ulp of a decimal of at most 12
  // significant digits is written as that decimal. (A computed value lands that close to such a
  // decimal about once in 10^4; it then loses at most 2 ulp.)
  const std::string t = fmt::format("{:.12g}", v);
  const double back = std::strtod(t.c_str(), nullptr);
  const double ulp = std::fabs(std::nextafter(v, 2 * v + 1) - v);
  return std::fabs(back - v) <= 2 * ulp ? fmt::format("{}", back) : s;
}
}  // namespace

std::string cell_text(const Cell& c) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          return number_text(v);
        } else if constexpr (std::is_same_v<T, long long>) {
          return fmt::format("{}", v);
        } else {
          return v;
        }
      },
      c);
}

std::string cell_text(const Cell& c, int digits) {
  if (const double* d = std::get_if<double>(&c)) {
    if (!std::isfinite(*d)) return "";
    return fmt::format("{:.{}g}", *d, digits);
  }
  return cell_text(c);
}

}  // namespace tdk

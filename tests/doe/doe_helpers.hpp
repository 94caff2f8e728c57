#pragma once
// Shared by the doe tests: reading the seeds' data and certified reference files.
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "common/paths.hpp"
#include "tdk/io/csv.hpp"

namespace tdk::doe::test {

inline std::filesystem::path examples() { return std::filesystem::path(TDK_SOURCE_DIR) / "examples"; }
inline std::filesystem::path testdata() { return std::filesystem::path(TDK_TESTDATA_DIR); }

/// Columns of a CSV as a matrix.
inline Eigen::MatrixXd columns(const io::CsvData& c, const std::vector<std::string>& names) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(c.row_count()), static_cast<Eigen::Index>(names.size()));
  for (std::size_t j = 0; j < names.size(); ++j) {
    const auto v = c.numbers(names[j]);
    for (std::size_t i = 0; i < v.size(); ++i) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v[i];
  }
  return m;
}

/// quantity,value files of certified values.
inline std::map<std::string, double> certified(const std::string& file) {
  const auto c = io::read_csv(testdata() / file);
  std::map<std::string, double> m;
  for (std::size_t r = 0; r < c.row_count(); ++r) m[std::string(c.cell(r, 0))] = std::stod(std::string(c.cell(r, 1)));
  return m;
}

/// Log relative error: the number of correct significant digits of `c` against certified `t`.
inline double lre(double c, double t) {
  const double e = t != 0 ? std::fabs(c - t) / std::fabs(t) : std::fabs(c - t);
  return e == 0 ? 16.0 : -std::log10(e);
}

/// Half a unit of the last printed digit of `text` ("2.95" -> 0.005), plus a hair for binary rounding.
inline double printed_tol(const std::string& text) {
  const auto dot = text.find('.');
  const int dec = dot == std::string::npos ? 0 : static_cast<int>(text.size() - dot - 1);
  return 0.5 * std::pow(10.0, -dec) + 1e-9;
}

}  // namespace tdk::doe::test

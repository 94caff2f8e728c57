// Taguchi orthogonal arrays in the standard Taguchi layouts (the layout of Taguchi's and Minitab's
// catalogues; seed 001 Table 6 is the standard L9).
#include <array>
#include <stdexcept>

#include <fmt/format.h>

#include "tdk/doe/design.hpp"

namespace tdk::doe {

namespace {

// Arithmetic in GF(s) for s = 2, 3, 5 (integers mod s) and s = 4 (polynomials over GF(2) mod
// x² + x + 1, elements 0, 1, x, x+1 coded 0..3: addition is XOR).
int gf_add(int s, int a, int b) { return s == 4 ? (a ^ b) : (a + b) % s; }
int gf_mul(int s, int a, int b) {
  if (s != 4) return (a * b) % s;
  static constexpr std::array<std::array<int, 4>, 4> m = {{{0, 0, 0, 0}, {0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}}};
  return m[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
}

// A linear array: run u = (u_1..u_m) over GF(s)^m, u_1 varying slowest; column j takes the value
// Σ_i a_ji·u_i + 1. `coef` lists the coefficient vectors a_j in Taguchi's column order.
Design linear_array(const std::string& name, int s, int m, const std::vector<std::vector<int>>& coef) {
  int n = 1;
  for (int i = 0; i < m; ++i) n *= s;
  Design d;
  d.kind = DesignKind::kOrthogonalArray;
  d.name = name;
  d.coded.resize(n, static_cast<Eigen::Index>(coef.size()));
  std::vector<int> u(static_cast<std::size_t>(m));
  for (int r = 0; r < n; ++r) {
    int idx = r;
    for (int i = m - 1; i >= 0; --i) {
      u[static_cast<std::size_t>(i)] = idx % s;
      idx /= s;
    }
    for (std::size_t j = 0; j < coef.size(); ++j) {
      int v = 0;
      for (int i = 0; i < m; ++i)
        v = gf_add(s, v, gf_mul(s, coef[j][static_cast<std::size_t>(i)], u[static_cast<std::size_t>(i)]));
      d.coded(r, static_cast<Eigen::Index>(j)) = v + 1;
    }
  }
  d.levels.assign(coef.size(), s);
  d.notes.push_back(fmt::format("GF({}) linear construction over {} basic columns, Taguchi's column order", s, m));
  return d;
}

// Two-level arrays L(2^m): column j (1-based) is the sum of the basic columns whose bits are set
// in j, bit 0 being the slowest-varying basic column (Taguchi: 1 = a, 2 = b, 3 = ab, 4 = c, ...).
std::vector<std::vector<int>> two_level_coef(int m) {
  std::vector<std::vector<int>> c;
  for (int j = 1; j < (1 << m); ++j) {
    std::vector<int> a(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) a[static_cast<std::size_t>(i)] = (j >> i) & 1;
    c.push_back(a);
  }
  return c;
}

Design table_array(const std::string& name, const std::vector<const char*>& rows, std::vector<int> levels,
                   const std::string& note) {
  Design d;
  d.kind = DesignKind::kOrthogonalArray;
  d.name = name;
  const auto n = static_cast<Eigen::Index>(rows.size());
  const auto m = static_cast<Eigen::Index>(levels.size());
  d.coded.resize(n, m);
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index c = 0; c < m; ++c) d.coded(r, c) = rows[static_cast<std::size_t>(r)][c] - '0';
  d.levels = std::move(levels);
  d.notes.push_back(note);
  return d;
}

}  // namespace

const std::vector<std::string>& orthogonal_array_names() {
  static const std::vector<std::string> n = {"L4", "L8", "L9", "L12", "L16", "L16_4", "L18", "L25", "L27"};
  return n;
}

Design orthogonal_array(const std::string& name) {
  if (name == "L4") return linear_array("L4(2^3)", 2, 2, two_level_coef(2));
  if (name == "L8") return linear_array("L8(2^7)", 2, 3, two_level_coef(3));
  if (name == "L16") return linear_array("L16(2^15)", 2, 4, two_level_coef(4));
  // Three-level: columns a, b, a+b, 2a+b (L9); L27 adds c and its combinations in Taguchi's order.
  if (name == "L9") return linear_array("L9(3^4)", 3, 2, {{1, 0}, {0, 1}, {1, 1}, {2, 1}});
  if (name == "L27")
    return linear_array("L27(3^13)", 3, 3,
                        {{1, 0, 0},
                         {0, 1, 0},
                         {1, 1, 0},
                         {2, 1, 0},
                         {0, 0, 1},
                         {1, 0, 1},
                         {2, 0, 1},
                         {0, 1, 1},
                         {1, 1, 1},
                         {2, 1, 1},
                         {0, 2, 1},
                         {1, 2, 1},
                         {2, 2, 1}});
  if (name == "L16_4") return linear_array("L16(4^5)", 4, 2, {{1, 0}, {0, 1}, {1, 1}, {2, 1}, {3, 1}});
  if (name == "L25") return linear_array("L25(5^6)", 5, 2, {{1, 0}, {0, 1}, {1, 1}, {2, 1}, {3, 1}, {4, 1}});
  if (name == "L12")
    // Plackett–Burman 12-run design in Taguchi's standard L12 layout (Taguchi 1987, Table L12).
    return table_array("L12(2^11)",
                       {"11111111111", "11111222222", "11222111222", "12122122112", "12212212121", "12221221211",
                        "21221122121", "21212221112", "21122212211", "22211112212", "22121211122", "22112121221"},
                       std::vector<int>(11, 2), "Plackett–Burman 12-run array, Taguchi's standard L12 layout");
  if (name == "L18")
    return table_array(
        "L18(2^1 3^7)",
        {"11111111", "11222222", "11333333", "12112233", "12223311", "12331122", "13121323", "13232131", "13313212",
         "21133221", "21211332", "21322113", "22123132", "22231213", "22312321", "23132312", "23213123", "23321231"},
        {2, 3, 3, 3, 3, 3, 3, 3}, "Taguchi's standard L18 table");
  throw std::invalid_argument(
      fmt::format("unknown orthogonal array '{}' (one of L4, L8, L9, L12, L16, L16_4, "
                  "L18, L25, L27)",
                  name));
}

}  // namespace tdk::doe

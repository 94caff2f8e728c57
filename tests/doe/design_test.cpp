// Every design against its defining properties: balance, orthogonality (strength 2), the
// textbook runs, Box–Behnken run counts and block structure, CCD rotatability; and the run sheet's
// deterministic randomisation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "tdk/doe/design.hpp"
#include "tdk/doe/run_sheet.hpp"

namespace tdk::doe {
namespace {

// Strength-2 orthogonality: every pair of columns shows every pair of levels equally often (and so
// every column is balanced).
void expect_orthogonal(const Design& d) {
  for (int a = 0; a < d.cols(); ++a) {
    std::map<int, int> bal;
    for (int r = 0; r < d.rows(); ++r) ++bal[static_cast<int>(d.coded(r, a))];
    EXPECT_EQ(static_cast<int>(bal.size()), d.levels[static_cast<std::size_t>(a)]) << d.name << " column " << a + 1;
    for (const auto& [lv, n] : bal) EXPECT_EQ(n * d.levels[static_cast<std::size_t>(a)], d.rows()) << d.name;
    for (int b = a + 1; b < d.cols(); ++b) {
      std::map<std::pair<int, int>, int> pairs;
      for (int r = 0; r < d.rows(); ++r) ++pairs[{static_cast<int>(d.coded(r, a)), static_cast<int>(d.coded(r, b))}];
      const int cells = d.levels[static_cast<std::size_t>(a)] * d.levels[static_cast<std::size_t>(b)];
      EXPECT_EQ(static_cast<int>(pairs.size()), cells) << d.name << " columns " << a + 1 << "," << b + 1;
      for (const auto& [p, n] : pairs) EXPECT_EQ(n * cells, d.rows()) << d.name << " columns " << a + 1 << "," << b + 1;
    }
  }
}

void expect_rows(const Design& d, const std::vector<std::string>& rows) {
  ASSERT_EQ(d.rows(), static_cast<int>(rows.size())) << d.name;
  for (int r = 0; r < d.rows(); ++r) {
    std::string s;
    for (int c = 0; c < d.cols(); ++c) s += static_cast<char>('0' + static_cast<int>(d.coded(r, c)));
    EXPECT_EQ(s, rows[static_cast<std::size_t>(r)]) << d.name << " run " << r + 1;
  }
}

TEST(OrthogonalArray, EveryArrayIsBalancedAndOrthogonal) {
  const std::map<std::string, std::pair<int, int>> shape = {{"L4", {4, 3}},    {"L8", {8, 7}},    {"L9", {9, 4}},
                                                            {"L12", {12, 11}}, {"L16", {16, 15}}, {"L16_4", {16, 5}},
                                                            {"L18", {18, 8}},  {"L25", {25, 6}},  {"L27", {27, 13}}};
  for (const auto& n : orthogonal_array_names()) {
    const Design d = orthogonal_array(n);
    EXPECT_EQ(d.rows(), shape.at(n).first) << n;
    EXPECT_EQ(d.cols(), shape.at(n).second) << n;
    expect_orthogonal(d);
  }
  EXPECT_THROW(orthogonal_array("L7"), std::invalid_argument);
}

// The standard Taguchi layouts (Taguchi's and Minitab's catalogues). L9 is seed 001's Table 6.
TEST(OrthogonalArray, StandardTaguchiLayouts) {
  expect_rows(orthogonal_array("L4"), {"111", "122", "212", "221"});
  expect_rows(orthogonal_array("L8"),
              {"1111111", "1112222", "1221122", "1222211", "2121212", "2122121", "2211221", "2212112"});
  expect_rows(orthogonal_array("L9"), {"1111", "1222", "1333", "2123", "2231", "2312", "3132", "3213", "3321"});
  expect_rows(orthogonal_array("L16_4"), {"11111", "12222", "13333", "14444", "21234", "22143", "23412", "24321",
                                          "31342", "32431", "33124", "34213", "41423", "42314", "43241", "44132"});
  // L27 runs 10 and 22 (Taguchi's table): 2123123123123 and 3213132213321.
  const Design l27 = orthogonal_array("L27");
  std::string r10, r22;
  for (int c = 0; c < 13; ++c) {
    r10 += static_cast<char>('0' + static_cast<int>(l27.coded(9, c)));
    r22 += static_cast<char>('0' + static_cast<int>(l27.coded(21, c)));
  }
  EXPECT_EQ(r10, "2123123123123");
  EXPECT_EQ(r22, "3213132213321");
  // L25: run 7 is 2 2 3 4 5 1 (column j = a·(j−2) + b mod 5).
  const Design l25 = orthogonal_array("L25");
  std::string r7;
  for (int c = 0; c < 6; ++c) r7 += static_cast<char>('0' + static_cast<int>(l25.coded(6, c)));
  EXPECT_EQ(r7, "223451");
}

// In the two-level arrays column 3 is the interaction of columns 1 and 2 (Taguchi's linear graphs).
TEST(OrthogonalArray, TwoLevelInteractionColumns) {
  const Design l16 = orthogonal_array("L16");
  for (int r = 0; r < 16; ++r) {
    auto pm = [&](int c) { return l16.coded(r, c) == 1 ? 1 : -1; };
    EXPECT_EQ(pm(2), pm(0) * pm(1));
    EXPECT_EQ(pm(14), pm(0) * pm(1) * pm(3) * pm(7));  // column 15 = abcd
  }
}

TEST(Factorial, FullFactorialInYatesOrder) {
  const Design d = full_factorial(3);
  ASSERT_EQ(d.rows(), 8);
  const double a[8] = {-1, 1, -1, 1, -1, 1, -1, 1}, c[8] = {-1, -1, -1, -1, 1, 1, 1, 1};
  for (int r = 0; r < 8; ++r) {
    EXPECT_EQ(d.coded(r, 0), a[r]);
    EXPECT_EQ(d.coded(r, 2), c[r]);
  }
  // Orthogonal ±1 columns: X'X = n·I.
  const Eigen::MatrixXd xtx = d.coded.transpose() * d.coded;
  EXPECT_TRUE(xtx.isApprox(8 * Eigen::MatrixXd::Identity(3, 3)));
}

TEST(Factorial, FractionalWithGenerators) {
  const Design d = fractional_factorial(4, {"E=-ABD", "F=ACD"});
  ASSERT_EQ(d.rows(), 16);
  ASSERT_EQ(d.cols(), 6);
  for (int r = 0; r < 16; ++r) {
    EXPECT_EQ(d.coded(r, 4), -d.coded(r, 0) * d.coded(r, 1) * d.coded(r, 3));
    EXPECT_EQ(d.coded(r, 5), d.coded(r, 0) * d.coded(r, 2) * d.coded(r, 3));
  }
  const Eigen::MatrixXd xtx = d.coded.transpose() * d.coded;
  EXPECT_TRUE(xtx.isApprox(16 * Eigen::MatrixXd::Identity(6, 6)));
  EXPECT_THROW(fractional_factorial(3, {"D=AA"}), std::invalid_argument);
  EXPECT_THROW(fractional_factorial(3, {"E=ABC"}), std::invalid_argument);  // must name D
  EXPECT_THROW(fractional_factorial(3, {"D=A"}), std::invalid_argument);
  EXPECT_THROW(fractional_factorial(3, {"D=ABX"}), std::invalid_argument);
}

// Box & Behnken (1960): 12, 24, 40, 48, 56 edge runs for 3..7 factors; with the textbook centre
// points (3, 3, 6, 6, 6) the familiar 15, 27, 46, 54, 62 runs; with 3 centre points 15, 27, 43, 51, 59.
TEST(BoxBehnken, RunCountsAndLevels) {
  const int edge[5] = {12, 24, 40, 48, 56}, textbook[5] = {15, 27, 46, 54, 62};
  for (int k = 3; k <= 7; ++k) {
    const Design d = box_behnken(k, box_behnken_default_centre(k));
    EXPECT_EQ(d.rows(), textbook[k - 3]) << k;
    EXPECT_EQ(box_behnken(k, 3).rows(), edge[k - 3] + 3) << k;
    EXPECT_EQ(box_behnken(k, 0).rows(), edge[k - 3]) << k;
    for (int c = 0; c < k; ++c) {
      EXPECT_EQ(d.levels[static_cast<std::size_t>(c)], 3);
      EXPECT_EQ(d.coded.col(c).sum(), 0.0);  // balanced
    }
    // No run at a corner of the cube: at most 3 factors away from 0 (2 for k <= 5).
    for (int r = 0; r < d.rows(); ++r) EXPECT_LE(d.coded.row(r).cwiseAbs().sum(), k <= 5 ? 2.0 : 3.0);
    // Orthogonal main effects, equal Σx² for every factor.
    const Eigen::MatrixXd xtx = d.coded.transpose() * d.coded;
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b)
        if (a != b) {
          EXPECT_EQ(xtx(a, b), 0.0);
        }
    for (int a = 1; a < k; ++a) EXPECT_EQ(xtx(a, a), xtx(0, 0));
  }
  EXPECT_THROW(box_behnken(2, 3), std::invalid_argument);
  EXPECT_THROW(box_behnken(8, 3), std::invalid_argument);
}

// The 3-factor design is the textbook table (pairs AB, AC, BC, each a 2² factorial), and the 4- and
// 7-factor designs are rotatable: Σx_i⁴ = 3 Σx_i²x_j² (Box & Behnken 1960).
TEST(BoxBehnken, TextbookRunsAndRotatability) {
  const Design d3 = box_behnken(3, 3);
  const double t3[12][3] = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0},  {1, 1, 0},  {-1, 0, -1}, {1, 0, -1},
                            {-1, 0, 1},  {1, 0, 1},  {0, -1, -1}, {0, 1, -1}, {0, -1, 1},  {0, 1, 1}};
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(d3.coded(r, c), t3[r][c]) << r;
  for (int k : {4, 7}) {
    const Design d = box_behnken(k, 3);
    const double s4 = d.coded.col(0).array().pow(4).sum();
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b) {
        const double s22 = (d.coded.col(a).array().square() * d.coded.col(b).array().square()).sum();
        EXPECT_DOUBLE_EQ(s4, 3 * s22) << k << " factors, pair " << a << "," << b;
      }
  }
  // 7 factors: the seven blocks of three form a balanced incomplete block design (each pair once).
  const Design d7 = box_behnken(7, 0);
  std::map<std::pair<int, int>, int> together;
  for (int r = 0; r < d7.rows(); r += 8) {
    std::vector<int> f;
    for (int c = 0; c < 7; ++c)
      if (d7.coded(r, c) != 0) f.push_back(c);
    ASSERT_EQ(f.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = i + 1; j < 3; ++j) ++together[{f[i], f[j]}];
  }
  EXPECT_EQ(together.size(), 21u);
  for (const auto& [p, n] : together) EXPECT_EQ(n, 1);
}

// CCD: 2^k + 2k + n0 runs, rotatable alpha = (2^k)^(1/4), and with it Σx⁴ = 3Σx_i²x_j².
TEST(CentralComposite, RotatableAlphaAndTypes) {
  for (int k = 2; k <= 6; ++k) {
    const Design d = central_composite(k, CcdType::kCircumscribed, 0, 5);
    EXPECT_EQ(d.rows(), (1 << k) + 2 * k + 5);
    EXPECT_NEAR(d.alpha, std::pow(std::pow(2.0, k), 0.25), 1e-15);
    const double s4 = d.coded.col(0).array().pow(4).sum();
    const double s22 = (d.coded.col(0).array().square() * d.coded.col(1).array().square()).sum();
    EXPECT_NEAR(s4, 3 * s22, 1e-9) << k;
    EXPECT_EQ(d.levels[0], 5);
  }
  EXPECT_NEAR(central_composite(3, CcdType::kCircumscribed, 0, 6).alpha, 1.6817928305074290, 1e-15);
  const Design f = central_composite(3, CcdType::kFaceCentred, 0, 6);
  EXPECT_EQ(f.alpha, 1.0);
  EXPECT_EQ(f.levels[0], 3);
  EXPECT_EQ(f.coded.cwiseAbs().maxCoeff(), 1.0);
  const Design i = central_composite(3, CcdType::kInscribed, 0, 6);
  EXPECT_NEAR(i.coded.cwiseAbs().maxCoeff(), 1.0, 1e-15);                  // axial points at the limits
  EXPECT_NEAR(std::fabs(i.coded(0, 0)), 1.0 / 1.6817928305074290, 1e-15);  // factorial at ±1/alpha
  const Design g = central_composite(2, CcdType::kCircumscribed, 1.5, 3);
  EXPECT_EQ(g.alpha, 1.5);
}

// The run order: a permutation, the same for the same seed on every platform (mt19937_64 and our own
// bounded draw are fully specified), different for another seed.
TEST(RunSheet, RandomisedRunOrderIsDeterministic) {
  const auto a = run_order(27, 42), b = run_order(27, 42), c = run_order(27, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  auto s = a;
  std::sort(s.begin(), s.end());
  for (int i = 0; i < 27; ++i) EXPECT_EQ(s[static_cast<std::size_t>(i)], i);
  // The generator itself is the standard's: the 10000th output of a default-seeded mt19937_64.
  std::mt19937_64 g;
  g.discard(9999);
  EXPECT_EQ(g(), 9981545732273789042ULL);
  // Golden order for seed 1, 10 runs (recorded from this implementation, built with g++ 12): a
  // change here changes every user's run sheet, so it must be deliberate.
  EXPECT_EQ(run_order(10, 1), (std::vector<int>{1, 7, 3, 9, 4, 0, 5, 2, 6, 8}));
  EXPECT_EQ(run_order(5, 7, false), (std::vector<int>{0, 1, 2, 3, 4}));
}

// Fisher–Yates with an unbiased draw: every position equally likely for every item (chi-square
// over 24000 shuffles of 4 items; 15 df, the 0.999 quantile is 37.7).
TEST(RunSheet, ShuffleIsUniform) {
  int count[4][4] = {};
  for (std::uint64_t seed = 0; seed < 24000; ++seed) {
    const auto o = run_order(4, seed);
    for (int p = 0; p < 4; ++p) ++count[p][o[static_cast<std::size_t>(p)]];
  }
  double chi2 = 0;
  for (auto& row : count)
    for (int n : row) chi2 += (n - 6000.0) * (n - 6000.0) / 6000.0;
  EXPECT_LT(chi2, 37.7);
}

TEST(RunSheet, CodedAndActualColumns) {
  const Design d = box_behnken(3, 5);
  std::vector<FactorSpec> f = {{"h", "mm", 5, 25, {}}, {"g", "mm", 45, 55, {}}, {"v", "mm_per_s", 80, 140, {}}};
  const Table t = run_sheet(d, f, {"Y1_percent"}, 3);
  ASSERT_EQ(t.size(), 17u);
  EXPECT_EQ(t.columns(), (std::vector<std::string>{"run", "std_order", "h_coded", "g_coded", "v_coded", "h_mm", "g_mm",
                                                   "v_mm_per_s", "Y1_percent"}));
  for (const auto& row : t.rows()) {
    const double xc = std::get<double>(row[2]), xa = std::get<double>(row[5]);
    EXPECT_DOUBLE_EQ(xa, 15 + 10 * xc);
    EXPECT_TRUE(std::isnan(std::get<double>(row[8])));  // response left empty
  }
  // Orthogonal arrays: level numbers and the actual value of each level.
  const Design l9 = orthogonal_array("L9");
  std::vector<FactorSpec> g = {{"A", "deg", 10, 12, {}}, {"C", "mm", 0, 0, {4, 6, 8}}};
  const Table u = run_sheet(l9, g, {}, 1, false);
  EXPECT_EQ(std::get<long long>(u.rows()[3][2]), 2);  // run 4: A at level 2
  EXPECT_DOUBLE_EQ(std::get<double>(u.rows()[3][4]), 11.0);
  EXPECT_DOUBLE_EQ(std::get<double>(u.rows()[3][5]), 4.0);  // the second factor takes column 2: level 1 -> 4 mm
  EXPECT_DOUBLE_EQ(std::get<double>(u.rows()[4][5]), 6.0);  // run 5: level 2 -> 6 mm
}

}  // namespace
}  // namespace tdk::doe

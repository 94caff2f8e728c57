// CSV text as users open it elsewhere: shortest round-trip numbers (with unit-conversion noise on
// exact decimals dropped), no "inf" text, and a byte-order mark when a header is not ASCII.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "tdk/io/csv.hpp"

using tdk::Table;

namespace {
std::string csv(const Table& t, tdk::io::CsvOptions o = {}) { return tdk::io::to_csv(t, o); }
}  // namespace

TEST(CsvFormat, NumbersAreShortestAndExactStudyValuesStayExact) {
  Table t({"limit_deg", "x"});
  const double thirty = 30.0 * std::numbers::pi / 180.0 * 180.0 / std::numbers::pi;  // 29.999999999999996
  ASSERT_NE(thirty, 30.0);
  t.add_row({thirty, 198.78999999999999});
  t.add_row({0.1, 1.0 / 3.0});  // a genuine 17-digit value keeps its digits
  t.add_row({1e-300, -2.5e17});
  EXPECT_EQ(csv(t), "limit_deg,x\n30,198.79\n0.1,0.3333333333333333\n1e-300,-2.5e+17\n");
  // A genuine 16-digit value reads back exactly.
  EXPECT_EQ(std::stod("0.3333333333333333"), 1.0 / 3.0);
}

TEST(CsvFormat, InfinityIsAnEmptyCellWithAStatusColumn) {
  const double inf = std::numeric_limits<double>::infinity();
  Table t({"requirement", "upper"});
  t.add_row({std::string("picking angle"), 30.0});
  t.add_row({std::string("depth"), inf});
  t.add_row({std::string("width"), -inf});
  const std::string s = csv(t);
  EXPECT_EQ(s.find("inf"), std::string::npos) << s;
  EXPECT_EQ(s, "requirement,upper,upper status\npicking angle,30,\ndepth,,unbounded above\nwidth,,unbounded below\n");
  // A column without infinities gets no status column.
  Table u({"a"});
  u.add_row({1.0});
  EXPECT_EQ(csv(u), "a\n1\n");
}

TEST(CsvFormat, ByteOrderMarkWhenAHeaderIsNotAsciiUnlessTurnedOff) {
  const std::string bom = "\xEF\xBB\xBF";
  Table ascii({"mu", "value"}), utf8({"μ (1)", "≤ limit"});
  ascii.add_row({0.5, 1.0});
  utf8.add_row({0.5, 1.0});
  EXPECT_NE(csv(ascii).rfind(bom, 0), 0u);
  EXPECT_EQ(csv(utf8).rfind(bom, 0), 0u);
  EXPECT_NE(csv(utf8, {.bom = false, .bom_when_non_ascii = false}).rfind(bom, 0), 0u);  // --no-bom
  EXPECT_EQ(csv(ascii, {.bom = true}).rfind(bom, 0), 0u);                               // --bom
  // The reader skips the mark: the first column is named without it.
  const auto d = tdk::io::parse_csv(csv(utf8), "u.csv");
  EXPECT_EQ(d.header.front(), "μ (1)");
}

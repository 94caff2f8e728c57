#include "tdk/plot/figure.hpp"

#include <gtest/gtest.h>

#include <cmath>

using tdk::plot::Figure;

TEST(NiceTicks, UseOneTwoFiveSteps) {
  auto t = tdk::plot::nice_ticks(0, 10, 5);
  ASSERT_GE(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 2.0);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 10.0);
  auto u = tdk::plot::nice_ticks(-0.013, 0.021, 6);
  for (double v : u) EXPECT_TRUE(v >= -0.013 - 1e-12 && v <= 0.021 + 1e-12);
}

TEST(Figure, SvgIsWellFormedAndEscapesUtf8Labels) {
  Figure f;
  f.title = "位移 <s>";
  f.xlabel = "凸轮转角 (°)";
  f.ylabel = "s (mm)";
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) x.push_back(i * 3.6), y.push_back(6.25 * (1 - std::cos(i * 3.6 * M_PI / 180)));
  f.line(x, y, "harmonic");
  f.scatter({0, 180}, {0, 12.5}, "poses");
  const std::string s = f.svg();
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("</svg>"), std::string::npos);
  EXPECT_NE(s.find("位移 &lt;s&gt;"), std::string::npos);
  EXPECT_NE(s.find("凸轮转角"), std::string::npos);
  EXPECT_NE(s.find("<polyline"), std::string::npos);
  EXPECT_EQ(s, f.svg());  // deterministic
}

TEST(NiceTicks, StepsAreOneTwoFiveTimesAPowerOfTenAndCoverTheRange) {
  // Over many ranges: every step is 1, 2 or 5 x 10^k, ticks are exact multiples of it, all lie in
  // [lo, hi], and their count stays near the target (target / 2 .. 2 target + 1).
  for (double lo : {-1234.5, -3.0, -0.013, 0.0, 0.2, 17.0, 1e5}) {
    for (double span : {1e-3, 0.07, 1.0, 3.3, 48.0, 999.0, 2.5e6}) {
      for (int target : {3, 6, 10}) {
        const double hi = lo + span;
        const auto t = tdk::plot::nice_ticks(lo, hi, target);
        ASSERT_GE(t.size(), 2u) << lo << " " << span << " " << target;
        EXPECT_LE(t.size(), static_cast<std::size_t>(2 * target + 1));
        EXPECT_GE(t.size(), static_cast<std::size_t>(target / 2));
        // The step from the end ticks (a difference of neighbours loses digits far from zero).
        const double step = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
        const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
        EXPECT_TRUE(std::fabs(mant - 1) < 1e-6 || std::fabs(mant - 2) < 1e-6 || std::fabs(mant - 5) < 1e-6) << step;
        for (double v : t) {
          EXPECT_GE(v, lo - 1e-9 * span);
          EXPECT_LE(v, hi + 1e-9 * span);
          EXPECT_NEAR(v / step, std::round(v / step), 1e-6 * std::max(1.0, std::fabs(v / step)));
        }
      }
    }
  }
}

TEST(TickLabel, UsesTheFewestDecimalsThatWriteTheStepAndNeverMinusZero) {
  EXPECT_EQ(tdk::plot::tick_label(0.25, 0.25), "0.25");
  EXPECT_EQ(tdk::plot::tick_label(0.5, 0.5), "0.5");
  EXPECT_EQ(tdk::plot::tick_label(20, 20), "20");
  EXPECT_EQ(tdk::plot::tick_label(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(tdk::plot::tick_label(-1e-17, 0.1), "0.0");
  EXPECT_EQ(tdk::plot::tick_label(2.5e6, 5e5), "2.5e+06");
}

TEST(Figure, FilledContourIsBandPathsNotCellRectangles) {
  // The bands are one <path> each (a few rings), not thousands of per-cell rectangles.
  tdk::plot::Grid g;
  for (int i = 0; i < 41; ++i) g.x.push_back(-1 + i / 20.0);
  g.y = g.x;
  for (double y : g.y)
    for (double x : g.x) g.z.push_back(x * x + y * y);
  Figure f;
  f.contour(g, {0.25, 0.5, 1.0}, true, "z");
  const std::string s = f.svg();
  std::size_t paths = 0, rects = 0;
  for (std::size_t p = s.find("<path"); p != std::string::npos; p = s.find("<path", p + 1)) ++paths;
  for (std::size_t p = s.find("<rect"); p != std::string::npos; p = s.find("<rect", p + 1)) ++rects;
  EXPECT_EQ(paths, 4u);   // four bands: below 0.25, 0.25..0.5, 0.5..1, above 1
  EXPECT_LT(rects, 20u);  // frame, background, clip, colour-bar bands
}

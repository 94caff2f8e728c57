#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "tdk/core/audit.hpp"
#include "tdk/core/check.hpp"
#include "tdk/core/error.hpp"
#include "tdk/core/text.hpp"
#include "tdk/core/units.hpp"

TEST(Audit, DifferenceAndVerdict) {
  tdk::Audit a{"seed 001", {}};
  a.add(tdk::audit_compare("g", "pressure angle", "deg", 38.7, 32.01, 0.05, "arcsin used for a slope"));
  a.add(tdk::audit_compare("r", "mean radius", "mm", 10, 10.0, 0.005, ""));
  EXPECT_EQ(a.count(tdk::Verdict::kDiffers), 1u);
  EXPECT_NEAR(a.find("g")->difference(), -6.69, 1e-12);
  EXPECT_NEAR(a.find("g")->difference_percent(), -6.69 / 38.7 * 100, 1e-12);
  const auto j = a.to_json();
  EXPECT_EQ(j["rows"][0]["verdict"], "differs");
  EXPECT_EQ(a.to_table().size(), 2u);
}

TEST(Check, MarginIsDistanceToNearestBound) {
  auto c = tdk::make_check("x", "opening", "mm", 28, -INFINITY, 40);
  EXPECT_TRUE(c.pass);
  EXPECT_DOUBLE_EQ(c.margin, 12);
  auto d = tdk::make_check("y", "angle", "deg", 10, 11.2, INFINITY);
  EXPECT_FALSE(d.pass);
  EXPECT_NEAR(d.margin, -1.2, 1e-12);
  tdk::CheckList l;
  l.add(c).add(d);
  EXPECT_EQ(l.failures(), 1u);
  EXPECT_FALSE(l.all_pass());
}

TEST(Units, ConversionsAreExact) {
  EXPECT_DOUBLE_EQ(tdk::units::to_deg(tdk::units::kPi), 180.0);
  EXPECT_DOUBLE_EQ(15 * tdk::units::r_per_min.to_si, tdk::units::kPi / 2);
}

// std::bad_alloc becomes a message naming what was being built.
TEST(Errors, OutOfMemoryNamesWhatWasBeingBuilt) {
  try {
    tdk::building("the model matrix of Y (1000000 runs × 10 terms)", []() -> int { throw std::bad_alloc(); });
    FAIL();
  } catch (const tdk::RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("out of memory while building the model matrix"), std::string::npos);
  }
  EXPECT_EQ(tdk::building("x", [] { return 7; }), 7);
}

// A huge echoed value is cut to its start, never inside a UTF-8 character.
TEST(Errors, ExcerptShortensLongValues) {
  EXPECT_EQ(tdk::excerpt("short"), "short");
  const std::string e = tdk::excerpt(std::string(10 << 20, 'x'), 80);
  EXPECT_LT(e.size(), 120u);
  EXPECT_NE(e.find("more bytes"), std::string::npos);
  const std::string cjk = tdk::excerpt("中中中中", 4);  // 3-byte characters: cut after the first
  EXPECT_EQ(cjk.substr(0, 3), "中");
  EXPECT_EQ(cjk[3], static_cast<char>(0xE2));  // then the ellipsis
  tdk::Problem p{"f.toml", 1, 2, "k", std::string(50000, 'v'), ""};
  EXPECT_LT(p.str().size(), 2200u);
}
namespace tdk {
namespace {

TEST(Text, FixedNeverPrintsANegativeZeroAndSignedFixedShowsTheSign) {
  EXPECT_EQ(fixed(-0.001, 2), "0.00");
  EXPECT_EQ(fixed(-0.0, 2), "0.00");
  EXPECT_EQ(fixed(-0.006, 2), "-0.01");
  EXPECT_EQ(signed_fixed(1.2, 2), "+1.20");
  EXPECT_EQ(signed_fixed(-0.35, 2), "-0.35");
  EXPECT_EQ(signed_fixed(-0.004, 2), "0.00");
  EXPECT_EQ(fixed(std::numeric_limits<double>::infinity(), 1), "inf");
}

TEST(CheckListBrief, NamesEveryFailureWithValueAndBound) {
  CheckList c;
  c.add(make_check("a.ok", "fine", "mm", 1.0, 0.0, 2.0));
  c.add(make_check("b.high", "too high", "deg", 32.01, -INFINITY, 30.0));
  c.add(make_check("c.inf", "infinite", "MPa", INFINITY, -INFINITY, 60.0));
  EXPECT_EQ(c.brief(),
            "1 of 3 requirements met; not met: b.high = 32.01 deg (needs ≤ 30), c.inf = not finite MPa "
            "(needs ≤ 60)");
  CheckList ok;
  ok.add(make_check("a.ok", "fine", "", 1.0, 0.0, 2.0));
  EXPECT_EQ(ok.brief("constraints"), "1 of 1 constraints met");
}

TEST(AuditBrief, ListsTheDifferencesWithTheirSigns) {
  Audit a;
  a.add(audit_compare("x.same", "same", "mm", 1.0, 1.0, 0.01, ""));
  a.add(audit_compare("x.low", "low", "N·mm", 14.76, 12.5, 0.01, ""));
  a.add(audit_compare("x.high", "high", "", 2.0, 2.5, 0.01, ""));
  EXPECT_EQ(a.brief(), "1 agree, 2 differ: x.low (paper 14.76, tdk 12.5 N·mm, -2.26), x.high (paper 2, tdk 2.5, +0.5)");
}

}  // namespace
}  // namespace tdk

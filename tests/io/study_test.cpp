#include "tdk/io/study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

using tdk::InputError;
using tdk::io::Bounds;
using tdk::io::Study;
namespace units = tdk::units;

TEST(Study, QuantityIsConvertedToSi) {
  Study st = Study::parse("[cam]\nouter_diameter_mm = 25\nspeed_r_per_min = 15\n", "t.toml");
  auto cam = st.root().section("cam", true);
  EXPECT_DOUBLE_EQ(cam.quantity("outer_diameter_mm", units::mm), 0.025);
  EXPECT_NEAR(cam.quantity("speed_r_per_min", units::r_per_min), M_PI / 2, 1e-15);  // 15 r/min = pi/2 rad/s
  EXPECT_NO_THROW(st.finish());
}

TEST(Study, UnknownKeyNamesFileLineAndSuggestsTheUnit) {
  Study st = Study::parse("[cam]\nouter_diameter = 25\n", "t.toml");
  auto cam = st.root().section("cam");
  cam.quantity("outer_diameter_mm", units::mm, 0.025);
  try {
    st.finish();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    const auto& p = e.problems()[0];
    EXPECT_EQ(p.file, "t.toml");
    EXPECT_EQ(p.line, 2);
    EXPECT_EQ(p.key, "cam.outer_diameter");
    EXPECT_NE(p.hint.find("outer_diameter_mm"), std::string::npos);
  }
}

TEST(Study, AllProblemsAreReportedAtOnce) {
  Study st = Study::parse("a_mm = -1\nb = \"x\"\nc = 2.5\n", "t.toml");
  auto r = st.root();
  r.quantity("a_mm", units::mm, std::nullopt, Bounds::positive());
  r.number("b");
  r.integer("c");
  r.number("d");  // missing
  try {
    st.finish();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().size(), 4u);
    EXPECT_NE(std::string(e.what()).find("> 0"), std::string::npos);
  }
}

TEST(Study, OverridesReplaceFileValuesAndAreNamedInMessages) {
  Study st = Study::parse("[doe]\nmodel = \"linear\"\n", "t.toml", {{"doe.model", "quadratic"}, {"doe.centre", "5"}});
  auto d = st.root().section("doe");
  EXPECT_EQ(d.choice("model", {"linear", "quadratic"}), "quadratic");
  EXPECT_EQ(d.integer("centre"), 5);
  EXPECT_NO_THROW(st.finish());
  Study bad = Study::empty({{"x.k_mm", "-3"}});
  bad.root().section("x").quantity("k_mm", units::mm, 1.0, Bounds::positive());
  try {
    bad.finish();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.problems()[0].file.find("command line"), std::string::npos);
  }
}

TEST(Study, SyntaxErrorHasLineAndColumn) {
  try {
    Study::parse("a = 1\nb = = 2\n", "bad.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems()[0].line, 2);
    EXPECT_GT(e.problems()[0].column, 0);
  }
}

TEST(Study, ArrayOfTablesKeysAreChecked) {
  Study st = Study::parse("[[tray]]\nname = \"a\"\n[[tray]]\nname = \"b\"\ncells = 3\n", "t.toml");
  auto trays = st.root().sections("tray");
  ASSERT_EQ(trays.size(), 2u);
  for (auto& t : trays) t.string("name");
  try {
    st.finish();
    FAIL();
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].key, "tray[1].cells");
  }
}

TEST(EditDistance, CountsEdits) {
  EXPECT_EQ(tdk::io::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(tdk::io::edit_distance("", "abc"), 3u);
}

// ---- hostile input ---------------------------------------------------------------------------

namespace {
std::string dotted(int levels) {
  std::string s = "a";
  for (int i = 1; i < levels; ++i) s += ".a";
  return s;
}
// The first problem of an InputError thrown by `f`, or a failure.
template <class F>
tdk::Problem first_problem(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.problems().front();
  }
  ADD_FAILURE() << "expected InputError";
  return {};
}
}  // namespace

// A dotted key 35,000 levels deep overflowed toml++'s stack; any nesting beyond kMaxDepth is
// refused before parsing, naming the line.
TEST(StudyHostile, DeepNestingIsRefusedBeforeParsing) {
  auto p = first_problem([] { Study::parse("x = 1\n" + dotted(35000) + " = 1\n", "d.toml"); });
  EXPECT_EQ(p.line, 2);
  EXPECT_NE(p.message.find("nest"), std::string::npos);
  for (const std::string& text : {"[" + dotted(65) + "]\n", "x = " + std::string(65, '[') + std::string(65, ']') + "\n",
                                  "[" + dotted(40) + "]\n" + dotted(30) + " = 1\n",
                                  "x = " + std::string(40, '[') + "{ " + dotted(30) + " = 1 }" + std::string(40, ']')})
    EXPECT_THROW(Study::parse(text, "d.toml"), InputError) << text.substr(0, 60);
  // At the limit, and with brackets, dots and braces inside strings and comments, it parses.
  EXPECT_NO_THROW(Study::parse(dotted(Study::kMaxDepth) + " = 1\n", "ok.toml"));
  EXPECT_NO_THROW(Study::parse("a = \"" + std::string(500, '[') + "\"\nb = '''\n" + dotted(300) + "\n'''\n# " +
                                   std::string(300, '{') + "\nc = [1.5, 2.5] # [[[\n",
                               "strings.toml"));
}

TEST(StudyHostile, NonFiniteAndAbsurdNumbersAreInputErrors) {
  Study st = Study::parse("a_mm = inf\nb = nan\nc = -inf\nd_mm = 1e308\ne = [1, inf]\nf_mm = 0.5\n", "n.toml");
  auto r = st.root();
  EXPECT_TRUE(std::isfinite(r.quantity("a_mm", units::mm, 0.001, Bounds::positive())));  // the default, not inf
  EXPECT_TRUE(std::isfinite(r.number("b")));
  EXPECT_TRUE(std::isfinite(r.number("c")));
  EXPECT_TRUE(std::isfinite(r.quantity("d_mm", units::mm)));
  const auto e = r.numbers("e");
  EXPECT_EQ(e.size(), 2u);
  EXPECT_TRUE(std::isfinite(e[1]));
  EXPECT_DOUBLE_EQ(r.quantity("f_mm", units::mm), 0.0005);
  try {
    st.finish();
    FAIL();
  } catch (const InputError& ex) {
    ASSERT_EQ(ex.problems().size(), 5u);
    EXPECT_NE(ex.problems()[0].message.find("finite"), std::string::npos);
    EXPECT_NE(ex.problems()[1].message.find("not a number"), std::string::npos);
    EXPECT_NE(ex.problems()[3].message.find("physical"), std::string::npos);
    EXPECT_EQ(ex.problems()[4].key, "e[1]");
  }
}

// A value that failed its check is never handed to the caller (it could index an array before
// finish() reports it).
TEST(StudyHostile, AValueThatFailsItsCheckIsNeverReturned) {
  Study st = Study::parse("i = 1000000000\nj = 2.5\nx = -3\nn = [1, 2, 3, 4]\n", "v.toml");
  auto r = st.root();
  EXPECT_EQ(r.integer("i", 5, 0, 9), 5);
  EXPECT_EQ(r.integer("j", std::nullopt, 2, 9), 2);
  EXPECT_EQ(r.number("x", std::nullopt, Bounds::closed(2, 3)), 2);
  EXPECT_EQ(r.numbers("n", std::nullopt, {}, 2, 2).size(), 2u);
  EXPECT_EQ(r.numbers("missing", std::nullopt, {}, 3, 3).size(), 3u);
  EXPECT_THROW(st.finish(), InputError);
}

TEST(StudyHostile, FoldersDevicesAndHugeFilesAreRefused) {
  namespace fs = std::filesystem;
  EXPECT_NE(first_problem([] { Study::load(fs::temp_directory_path()); }).message.find("folder"), std::string::npos);
  EXPECT_NE(first_problem([] { Study::load("/dev/zero"); }).message.find("not a regular file"), std::string::npos);
  const fs::path big = fs::temp_directory_path() / ("tdk_big_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream f(big);
    f << "# " << std::string(Study::kMaxFileBytes, 'x') << "\n";
  }
  EXPECT_NE(first_problem([&] { Study::load(big); }).message.find("more than"), std::string::npos);
  fs::remove(big);
}

TEST(StudyHostile, HugeValuesAreNotEchoedWhole) {
  Study st = Study::parse("model = \"" + std::string(1 << 20, 'x') + "\"\n", "v.toml");
  st.root().choice("model", {"a", "b"});
  try {
    st.finish();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_LT(std::string(e.what()).size(), 1000u);
    EXPECT_NE(std::string(e.what()).find("more bytes"), std::string::npos);
  }
}

// --set addresses one entry of an array of tables; it never replaces a table or an array of
// tables by a plain value, and every refusal names the override.
TEST(StudyHostile, SetAddressesArrayOfTableEntries) {
  const std::string text = "x = [1, 2]\n[a]\nb = 1\n[[s]]\nv = 1\n[[s]]\nv = 2\n";
  Study st = Study::parse(text, "s.toml", {{"s[1].v", "7"}, {"x[0]", "5"}, {"a.c", "3"}});
  auto s = st.root().sections("s");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].integer("v"), 1);
  EXPECT_EQ(s[1].integer("v"), 7);
  EXPECT_EQ(st.root().numbers("x"), (std::vector<double>{5, 2}));
  EXPECT_EQ(st.root().section("a").integer("b"), 1);
  EXPECT_EQ(st.root().section("a").integer("c"), 3);
  EXPECT_NO_THROW(st.finish());
  for (const auto& [key, fragment] : std::vector<std::pair<std::string, std::string>>{{"s.v", "s[0]"},
                                                                                      {"s[2].v", "no entry [2]"},
                                                                                      {"a", "is a table"},
                                                                                      {"s", "array of tables"},
                                                                                      {"x[9]", "no entry [9]"},
                                                                                      {"b[0].c", "not an array"},
                                                                                      {"a..b", "not a key path"},
                                                                                      {dotted(100), "levels"}}) {
    Study bad = Study::parse(text, "s.toml", {{key, "1"}});
    const auto p = first_problem([&] { bad.finish(); });
    EXPECT_NE((p.message + " " + p.hint).find(fragment), std::string::npos) << key << ": " << p.str();
    EXPECT_NE(p.file.find("command line"), std::string::npos) << key;
  }
}

// The shared test fixtures themselves: the CLI runner's argument splitting and no-shell spawning,
// and the [dem] header's TOML.
#include <gtest/gtest.h>

#include "common/cli.hpp"
#include "common/dem_study.hpp"

namespace tdk::test {
namespace {

TEST(CliRunner, SplitsOnBlanksAndKeepsQuotedWordsWhole) {
  EXPECT_EQ(split_args("doe plan --low '[5, 45, 80]' -o \"a b\""),
            (std::vector<std::string>{"doe", "plan", "--low", "[5, 45, 80]", "-o", "a b"}));
  EXPECT_TRUE(split_args("  ").empty());
  EXPECT_EQ(split_args("''"), std::vector<std::string>{""});
}

TEST(CliRunner, RunsWithoutAShell) {
  // A shell would expand $(...) and create the file; an argument vector only echoes the text.
  const auto dir = scratch_dir("runner");
  const CliRun r = run_program("echo", {"$(touch X)"}, dir);
  EXPECT_EQ(r.rc, 0);
  EXPECT_EQ(r.out, "$(touch X)\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "X"));
  std::filesystem::remove_all(dir);
}

TEST(DemHeader, HoldsTheKeysAsked) {
  const std::string t =
      dem_header({.duration_s = 0.01, .gravity_m_per_s2 = std::array<double, 3>{0, 0, 0}, .steel = false});
  EXPECT_NE(t.find("duration_s = 0.01\n"), std::string::npos);
  EXPECT_NE(t.find("gravity_m_per_s2 = [0, 0, 0]"), std::string::npos);
  EXPECT_EQ(t.find("steel"), std::string::npos);
}

}  // namespace
}  // namespace tdk::test

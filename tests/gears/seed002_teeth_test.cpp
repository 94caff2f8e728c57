// Teeth on the four gears of the planting-mechanism paper's train (Chen et al. 2026), the design
// that meets every requirement (examples/seed002_requirements.toml, synthesised once and kept in
// testdata): every tooth check reported, the verdicts of `tdk gear` and of the planetary
// simulation following from them, at a coarse sampling (720 carrier samples) to keep CI short.
#include <filesystem>
#include <iostream>
#include <set>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/paths.hpp"
#include "tdk/app/capability.hpp"
#include "tdk/core/error.hpp"
#include "tdk/io/study.hpp"

namespace fs = std::filesystem;
using namespace tdk;

namespace {
const fs::path kDesign = fs::path(TDK_TESTDATA_DIR) / "seed002_requirements_design.toml";

app::Invocation invocation(io::Overrides o) {
  app::Invocation inv;
  inv.study = kDesign;
  o.emplace_back("buildable.final_samples", "720");
  inv.overrides = o;
  inv.write_files = false;
  return inv;
}
}  // namespace

TEST(Seed002Teeth, EveryGearGetsTeethAndEveryCheckIsReported) {
  const app::VerbResult r = app::run_verb("gear", "check", invocation({}));
  const auto& j = r.json;
  ASSERT_EQ(j["gears"].size(), 4u);
  for (const auto& g : j["gears"]) EXPECT_GT(g["teeth"].get<int>(), 10) << g.dump();
  // Five checks per gear and two per mesh.
  std::set<std::string> ids;
  for (const auto& c : j["checks"]) ids.insert(c["id"].get<std::string>());
  EXPECT_EQ(ids.size(), 4u * 5u + 2u * 2u);
  for (const char* g : {"sun1", "gear2", "gear3", "planet4"})
    for (const char* c : {"outline", "undercut", "pointed", "concave", "rim"})
      EXPECT_TRUE(ids.count(fmt::format("teeth.{}.{}", g, c))) << g << c;
  EXPECT_TRUE(ids.count("teeth.sun1/gear2.interference"));
  EXPECT_TRUE(ids.count("teeth.gear3/planet4.contact_ratio"));
  // The verdict follows from the checks: exit 3 exactly when one fails.
  bool all = true;
  for (const auto& c : j["checks"]) all = all && c["pass"].get<bool>();
  EXPECT_EQ(j["all_pass"].get<bool>(), all);
  EXPECT_EQ(r.exit_code, all ? 0 : 3);
  std::cout << r.text;
}

TEST(Seed002Teeth, ModuleSweepFromOneToThreeMillimetres) {
  // Which modules give valid teeth on this train (the issue asks to say so when none does).
  int valid = 0;
  for (double m : {1.0, 1.5, 2.0, 2.5, 3.0}) {
    const app::VerbResult r = app::run_verb("gear", "check", invocation({{"gears.module_mm", fmt::format("{}", m)}}));
    std::string failing;
    for (const auto& c : r.json["checks"])
      if (!c["pass"].get<bool>()) failing += " " + c["id"].get<std::string>();
    std::cout << fmt::format("module {:.1f} mm: {}{}\n", m, r.exit_code == 0 ? "valid" : "fails:", failing);
    valid += r.exit_code == 0;
    EXPECT_EQ(r.exit_code == 0, r.json["all_pass"].get<bool>());
  }
  RecordProperty("valid_modules", valid);
}

// The planetary verdict generates the same teeth ([teeth] defaults, the study's module) and counts
// their checks as gear-train constraints: the design whose gear-train constraints all hold is not
// buildable when its teeth fail, and says which tooth checks fail and why. Without the tooth checks
// (teeth.check = false) the same design is judged on the other gear-train constraints alone.
TEST(Seed002Teeth, ThePlanetaryVerdictFailsOnTheTeethWithTheReason) {
  const app::VerbResult gear = app::run_verb("gear", "check", invocation({}));
  std::set<std::string> gear_fails;
  for (const auto& c : gear.json["checks"])
    if (!c["pass"].get<bool>()) gear_fails.insert(c["id"].get<std::string>());
  ASSERT_FALSE(gear_fails.empty()) << "the requirements design was expected to fail its tooth checks";

  const auto few_runs = io::Overrides{{"tolerance.runs", "5"}};
  const app::VerbResult sim = app::run_verb("planetary", "simulate", invocation(few_runs));
  std::set<std::string> verdict_fails;
  for (const auto& c : sim.json["requirements"]) {
    const std::string id = c["id"].get<std::string>();
    if (id.rfind("teeth.", 0) == 0) {
      if (!c["pass"].get<bool>()) verdict_fails.insert(id);
      if (!c["pass"].get<bool>()) {
        EXPECT_FALSE(c["note"].get<std::string>().empty()) << id;
      }
    }
  }
  EXPECT_EQ(verdict_fails, gear_fails);
  EXPECT_FALSE(sim.json["buildable"].get<bool>());
  EXPECT_EQ(sim.exit_code, 3);
  EXPECT_NE(sim.text.find("cannot get valid teeth"), std::string::npos) << sim.text;
  for (const auto& id : gear_fails) EXPECT_NE(sim.text.find(id), std::string::npos) << id;

  io::Overrides off = few_runs;
  off.emplace_back("teeth.check", "false");
  const app::VerbResult plain = app::run_verb("planetary", "simulate", invocation(off));
  for (const auto& c : plain.json["requirements"])
    EXPECT_NE(c["id"].get<std::string>().rfind("teeth.", 0), 0u) << c["id"];
  EXPECT_TRUE(plain.json["buildable"].get<bool>()) << "the design's gear-train constraints without teeth";
}

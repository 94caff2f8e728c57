// `tdk cam`, `tdk tray` and `tdk needle` through the registry, on the built-in studies of seed 001:
// acceptance figures of design-equations.md from the studies, legacy options, and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/cli.hpp"
#include "tdk/app/capability.hpp"
#include "tdk/core/error.hpp"

namespace tdk::app {
namespace {

namespace fs = std::filesystem;
constexpr double kHalf2 = 0.005;  // printed to two decimals

Invocation inv_for(const std::string& study, io::Overrides o = {}) {
  Invocation inv;
  if (!study.empty()) inv.study = examples_dir() / study;
  inv.overrides = std::move(o);
  inv.write_files = false;
  return inv;
}

fs::path temp_study(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("tdk_cam_test_" + name + ".toml");
  std::ofstream(p) << text;
  return p;
}

TEST(CamCapability, SeedStudyGivesPressureAnglesSchedulesAndFailsTheLimit) {
  const VerbResult r = run_verb("cam", "run", inv_for("seed001_cam.toml"));
  EXPECT_EQ(r.exit_code, 3);  // 32.01° at r_m exceeds [φ] = 30°
  const auto& j = r.json;
  EXPECT_NEAR(j["geometry"]["mean_radius_mm"].get<double>(), 10.00, kHalf2);
  EXPECT_NEAR(j["pressure_angle_deg"]["mean"].get<double>(), 32.01, kHalf2);
  EXPECT_NEAR(j["pressure_angle_deg"]["outer"].get<double>(), 26.57, kHalf2);
  EXPECT_NEAR(j["pressure_angle_deg"]["inner"].get<double>(), 39.81, kHalf2);
  ASSERT_EQ(j["schedules"].size(), 3u);
  EXPECT_NEAR(j["schedules"][0]["phi_from_deg"].get<double>(), 53.13, kHalf2);
  EXPECT_NEAR(j["schedules"][0]["phi_to_deg"].get<double>(), 101.54, kHalf2);
  EXPECT_NEAR(j["schedules"][1]["move_time_s"].get<double>(), 0.872, 0.0005);
  EXPECT_NEAR(j["schedules"][2]["move_time_s"].get<double>(), 1.410, 0.0005);
  EXPECT_NEAR(j["schedules"][1]["peak_acceleration_m_per_s2"].get<double>(), 0.0154, 0.00005);
  EXPECT_NEAR(j["forces"]["gamma_deg"].get<double>(), 32.01, kHalf2);
}

TEST(CamCapability, StaticTorquesAndLegacyOptionsFromTheStudy) {
  // Without inertia (as the paper): 2TD = 11.80 and 2·T·r_m = 4.72 N·mm at γ = 32.01°.
  VerbResult r = run_verb("cam", "run", inv_for("seed001_cam.toml", {{"forces.inertia", "false"}}));
  EXPECT_NEAR(r.json["forces"]["torque_legacy_2TD_N_mm"].get<double>(), 11.80, kHalf2);
  EXPECT_NEAR(r.json["forces"]["torque_N_mm"].get<double>(), 4.72, kHalf2);
  // legacy_arcsin reproduces the paper's γ (38.68°, printed 38.7°).
  r = run_verb("cam", "run", inv_for("seed001_cam.toml", {{"forces.slope_angle", "\"legacy_arcsin\""}}));
  EXPECT_NEAR(r.json["forces"]["gamma_deg"].get<double>(), 38.7, 0.05);
  // Legacy line contact at Table 2's 7.59 m/s² with g = 10 gives 10.73 MPa.
  r = run_verb(
      "cam", "run",
      inv_for("seed001_cam.toml", {{"contact.model", "\"legacy_line\""}, {"forces.acceleration_m_per_s2", "7.59"}}));
  EXPECT_NEAR(r.json["contact"]["stress_MPa"].get<double>(), 10.73, kHalf2);
  EXPECT_EQ(r.json["contact"]["model"], "legacy_line");
  // legacy_eq5: eq. (5) as printed gives the paper's 5.1° at r_m (the check then passes at r_m).
  r = run_verb("cam", "run", inv_for("seed001_cam.toml", {{"cam.pressure_angle_model", "\"legacy_eq5\""}}));
  for (const auto& c : r.json["checks"])
    if (c["id"] == "cam.pressure_angle_mean") {
      EXPECT_NEAR(c["value"].get<double>(), 5.1, 0.05);
    }
}

TEST(CamCapability, SingleScheduleStudiesRun) {
  for (const char* s : {"seed001_cam_128_72.toml", "seed001_cam_72_50.toml", "seed001_cam_128_50.toml"}) {
    const VerbResult r = run_verb("cam", "schedule", inv_for(s));
    ASSERT_EQ(r.json["schedules"].size(), 1u) << s;
  }
  const VerbResult r = run_verb("cam", "schedule", inv_for("seed001_cam_128_72.toml"));
  EXPECT_NEAR(r.json["schedules"][0]["move_time_s"].get<double>(), 0.538, 0.0005);
  EXPECT_NEAR(r.json["schedules"][0]["max_velocity_jump_mm_per_s"].get<double>(), 9.62, kHalf2);
}

TEST(CamCapability, AuditRowsMatchAcceptanceFigures) {
  const VerbResult r = run_verb("cam", "audit", inv_for("seed001_cam.toml"));
  EXPECT_EQ(r.exit_code, 0);
  std::map<std::string, nlohmann::json> rows;
  for (const auto& row : r.json["audit"]["rows"]) rows[row["id"].get<std::string>()] = row;
  auto computed = [&](const std::string& id) { return rows.at(id)["computed"].get<double>(); };
  EXPECT_NEAR(computed("cam.mean_radius"), 10.00, kHalf2);
  EXPECT_NEAR(computed("cam.lift"), 12.50, kHalf2);
  EXPECT_NEAR(computed("cam.max_slope"), 0.625, 0.0005);
  EXPECT_NEAR(computed("cam.slope_angle"), 32.01, kHalf2);
  EXPECT_NEAR(computed("cam.normal_force_paper"), 0.3645, 0.00005);
  EXPECT_NEAR(computed("cam.tangential_force_paper"), 0.2990, 0.00005);
  EXPECT_NEAR(computed("cam.torque_2TD_paper"), 14.95, kHalf2);
  EXPECT_EQ(rows.at("cam.torque_2TD_paper")["verdict"], "agrees");  // 14.76 within 1.5%
  EXPECT_NEAR(computed("cam.friction_angle"), 14.04, kHalf2);
  EXPECT_NEAR(computed("cam.pressure_angle_eq5_legacy"), 5.09, kHalf2);
  EXPECT_NEAR(computed("cam.table2_stress_72_50"), 10.73, kHalf2);
  EXPECT_NEAR(computed("cam.table2_stress_128_72"), 9.04, kHalf2);
  EXPECT_NEAR(computed("cam.table2_stress_128_50"), 7.47, kHalf2);
  EXPECT_NEAR(computed("cam.hertz_static"), 26.8, 0.05);
  EXPECT_NEAR(computed("cam.harmonic_peak_acceleration"), 0.0154, 0.00005);
  EXPECT_EQ(rows.at("cam.slope_angle")["verdict"], "differs");
  EXPECT_NEAR(computed("cam.spacing_step_72_50"), 9.00, kHalf2);
  EXPECT_NEAR(computed("cam.spacing_step_128_72"), 11.25, kHalf2);
  EXPECT_NEAR(computed("cam.spacing_step_128_50"), 20.25, kHalf2);
}

TEST(CamCapability, SpacingOutsideTheCamsRangeIsAnInputErrorAndWritesNothing) {
  const fs::path p = temp_study("range", "[[schedule]]\nname = \"x\"\nfrom_spacing_mm = 30\nto_spacing_mm = 54\n");
  Invocation inv;
  inv.study = p;
  inv.out_dir = fs::temp_directory_path() / "tdk_cam_test_range_out";
  fs::remove_all(inv.out_dir);
  try {
    run_verb("cam", "run", inv);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].key, "schedule[0].to_spacing_mm");
    EXPECT_NE(e.problems()[0].message.find("outside the cam's range"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(inv.out_dir));
  // A tray whose pitch is out of range (the 50-cell's 54 mm) is caught the same way.
  const fs::path q = temp_study("range_tray", "[[schedule]]\nfrom_tray = \"cn128\"\nto_tray = \"cn50\"\n");
  EXPECT_THROW(run_verb("cam", "run", inv_for(q.string())), InputError);
}

TEST(TrayCapability, UserTrayWithBottomLargerThanTopIsAnInputError) {
  const fs::path p = temp_study("tray", R"([[tray]]
name = "bad"
rows = 6
cols = 12
length_mm = 540
width_mm = 280
cell_top_mm = 22
cell_bottom_mm = 40
depth_mm = 40
)");
  try {
    run_verb("tray", "list", inv_for(p.string()));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.problems()[0].message.find("larger than the top"), std::string::npos);
  }
}

TEST(TrayCapability, StepsMismatchAndTheSizedCam) {
  const VerbResult r = run_verb("tray", "steps", inv_for("seed001_trays.toml"));
  EXPECT_EQ(r.exit_code, 3);  // the cam's 10 / 10 / 20 mm miss the pitch steps by more than 0.5 mm
  const auto& s = r.json["steps"];
  EXPECT_NEAR(s[0]["pitch_step_mm"].get<double>(), 9.00, kHalf2);
  EXPECT_NEAR(s[1]["pitch_step_mm"].get<double>(), 11.25, kHalf2);
  EXPECT_NEAR(s[2]["pitch_step_mm"].get<double>(), 20.25, kHalf2);
  EXPECT_NEAR(s[1]["mismatch_mm"].get<double>(), -1.25, kHalf2);
  // The matching cam: follower steps 5.625 (128 → 72) and 4.5 mm (72 → 50).
  const auto& pos = r.json["sized_cam"]["positions"];
  std::map<std::string, double> sl;
  for (const auto& p : pos) sl[p["tray"].get<std::string>()] = p["follower_s_mm"].get<double>();
  EXPECT_NEAR(sl.at("cn72") - sl.at("cn128"), 5.625, 1e-9);
  EXPECT_NEAR(sl.at("cn50") - sl.at("cn72"), 4.5, 1e-9);
}

TEST(NeedleCapability, SeedFingerReportsFailuresNotMeetsAllRequirements) {
  const VerbResult r = run_verb("needle", "check", inv_for("seed001_needle.toml"));
  EXPECT_EQ(r.exit_code, 3);
  ASSERT_EQ(r.json["trays"].size(), 2u);
  EXPECT_FALSE(r.json["trays"][0]["fits"].get<bool>());
  EXPECT_NEAR(r.json["trays"][0]["ridge_angle_deg"].get<double>(), 12.68, kHalf2);
  EXPECT_NEAR(r.json["trays"][1]["tip_opening_mm"].get<double>(), 21.70, kHalf2);
  // With the paper's measured θ: the β range of acceptance B.
  const VerbResult m = run_verb("needle", "check", inv_for("seed001_needle.toml", {{"needle.ridge", "\"measured\""}}));
  EXPECT_NEAR(m.json["trays"][0]["beta_min_deg"].get<double>(), 78.80, kHalf2);
  EXPECT_NEAR(m.json["trays"][0]["beta_max_deg"].get<double>(), 82.99, kHalf2);
  EXPECT_NEAR(m.json["trays"][1]["d3_window_mm"][1].get<double>(), 9.79, kHalf2);
  const VerbResult a = run_verb("needle", "audit", inv_for(""));
  EXPECT_GT(a.json["audit"]["rows"].size(), 10u);
}

TEST(Cli, ExitCodesAndJson) {
  const fs::path p = temp_study("cli", "[[schedule]]\nfrom_spacing_mm = 20\nto_spacing_mm = 40\n");
  const fs::path out = test::scratch_dir("cam_cli");
  EXPECT_EQ(test::run_tdk({"cam", "run", p.string(), "-q", "-o", out.string()}).rc, 2);
  const auto r = test::run_tdk({"needle", "audit", "--json", "-q", "-o", out.string()});
  EXPECT_EQ(r.rc, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["capability"], "needle audit");
  fs::remove_all(out);
}

}  // namespace
}  // namespace tdk::app

namespace tdk::app {
namespace {

TEST(Demo, EveryDemoStudyOfCamTrayAndNeedleRuns) {
  // `tdk demo` runs these; an unknown key or a failed run would turn into a failed report section.
  for (const char* name : {"cam", "tray", "needle"}) {
    const Capability* c = find_capability(name);
    ASSERT_NE(c, nullptr) << name;
    for (const auto& d : c->demo) {
      Invocation inv;
      inv.study = examples_dir() / d.study;
      inv.write_files = false;
      VerbResult r;
      EXPECT_NO_THROW(r = run_verb(name, d.verb, inv)) << name << " " << d.verb << " " << d.study;
      EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3) << name << " " << d.verb;
      EXPECT_FALSE(r.section.body().empty()) << name << " " << d.verb;
    }
  }
}

}  // namespace
}  // namespace tdk::app

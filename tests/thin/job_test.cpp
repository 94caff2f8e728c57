// The paper's two jobs (128 → 72 and 72 → 50 cells) end to end: plans that move every plant, a
// time per tray that is the sum of the trips' closed-form cycles, the study files through the
// registry, and the four bad inputs of the issue (each names its key).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <tuple>

#include "closed_forms.hpp"
#include "common/cli.hpp"
#include "tdk/app/capability.hpp"
#include "tdk/cam/cylindrical_cam.hpp"
#include "tdk/core/error.hpp"
#include "tdk/thin/job.hpp"

using namespace tdk;
using namespace tdk::thin;

namespace {

using thin_test::trapezoid;

// The paper's job on the study files' assumed machine, built directly on the library.
JobSpec seed_job(const std::string& src, const std::string& tgt) {
  JobSpec s;
  s.source.tray = *tray::find_tray(src);
  s.target.tray = *tray::find_tray(tgt);
  s.target.y = 0.33;
  const cam::CamGeometry g;  // the paper's cam
  s.machine.drive.followers = g.grooves;
  std::tie(s.machine.drive.min_spacing, s.machine.drive.max_spacing) = cam::spacing_range(g);
  s.machine.drive.angle = [g](double sp) { return cam::angle_for_lift(g, cam::lift_for_spacing(g, sp)); };
  s.machine.drive.motor = {0.005 / cam::profile(g).peaks().v, std::numeric_limits<double>::infinity()};
  s.machine.gantry.x.limits = {0.25, 1.0};
  s.machine.gantry.y.limits = {0.25, 1.0};
  s.machine.gantry.z.limits = {0.15, 1.0};
  s.machine.cylinder = {0.05, 0.1, 0.1, 0.05};
  return s;
}

app::Invocation study(const std::string& file, io::Overrides o = {}) {
  app::Invocation inv;
  inv.study = app::examples_dir() / file;
  inv.overrides = std::move(o);
  inv.write_files = false;
  return inv;
}

// The keys of the InputError a verb throws (empty if it does not throw one).
std::vector<std::string> error_keys(const std::string& file, io::Overrides o) {
  try {
    app::run_verb("thin", "cycle", study(file, std::move(o)));
  } catch (const InputError& e) {
    std::vector<std::string> k;
    for (const auto& p : e.problems()) k.push_back(p.key);
    return k;
  }
  return {};
}

bool has(const std::vector<std::string>& v, const std::string& k) {
  return std::find(v.begin(), v.end(), k) != v.end();
}

}  // namespace

TEST(SeedJobs, TimePerTrayIsTheSumOfClosedFormCycles) {
  for (auto [src, tgt, plants] : {std::tuple{"seed001_128", "seed001_72", 72}, std::tuple{"cn200", "cn128", 128}}) {
    const JobSpec s = seed_job(src, tgt);
    ASSERT_TRUE(validate(s).empty());
    const JobResult r = run(s);
    EXPECT_EQ(r.plan.plants, plants);
    EXPECT_EQ(r.plan.trips.size(), static_cast<std::size_t>(plants / 2));  // 12 and 16 columns: pairs only
    // Every trip again, from the closed forms: trapezoidal XY (the slower axis) and Z moves, the
    // cylinder's stroke, and the cam's rotation Δφ at constant ω (the drive starts at full speed).
    const cam::CamGeometry g;
    const double omega = s.machine.drive.motor.speed;
    auto cam_t = [&](double a, double b) {
      return std::abs(cam::angle_for_lift(g, cam::lift_for_spacing(g, b)) -
                      cam::angle_for_lift(g, cam::lift_for_spacing(g, a))) /
             omega;
    };
    auto xy = [&](Point a, Point b) {
      return std::max(trapezoid(b[0] - a[0], 0.25, 1.0), trapezoid(b[1] - a[1], 0.25, 1.0));
    };
    const double z = trapezoid(0.06, 0.15, 1.0), cyl = 0.05 + 0.05 / 0.1;
    double total = 0.0;
    Point at{0.0, 0.0};
    double sp = r.plan.trips[static_cast<std::size_t>(r.route.order.front() - 1)].pick.spacing;
    for (int node : r.route.order) {
      const Trip& t = r.plan.trips[static_cast<std::size_t>(node - 1)];
      total += std::max(xy(at, t.pick.tool), cam_t(sp, t.pick.spacing)) + 2 * z + cyl +
               std::max(xy(t.pick.tool, t.place.tool), cam_t(t.pick.spacing, t.place.spacing)) + 2 * z + cyl;
      at = t.place.tool;
      sp = t.place.spacing;
    }
    total += xy(at, {0.0, 0.0});
    EXPECT_NEAR(r.timing.total, total, 1e-9 * total);
    EXPECT_NEAR(r.timing.plants_per_min, 60.0 * plants / total, 1e-9);
    // The route's cost is the order-dependent part of the job: the rest is fixed per trip.
    double fixed = 0.0;
    for (const auto& tt : r.timing.trips) fixed += tt.duration - std::max(tt.move_to_source, tt.spacing_to_source);
    EXPECT_NEAR(r.route.cost + fixed, r.timing.total, 1e-9 * total);
    EXPECT_LE(r.route.lower_bound, r.route.cost + 1e-12);
  }
}

TEST(SeedJobs, GantrySpeedUpForAThroughputHitsIt) {
  const JobSpec s = seed_job("seed001_128", "seed001_72");
  const JobResult r = run(s);
  // The ceiling with a near-instant XY gantry: Z, cylinders and the two spacing changes per trip.
  const double ceiling = plants_per_min_at_xy_scale(s, r, 1e3);
  EXPECT_GT(ceiling, r.timing.plants_per_min);
  const double want = 0.5 * (ceiling + r.timing.plants_per_min);
  const double k = xy_scale_for(s, r, want);
  ASSERT_TRUE(std::isfinite(k));
  EXPECT_GT(k, 1.0);
  EXPECT_NEAR(plants_per_min_at_xy_scale(s, r, k), want, 1e-6 * want);  // bisection to 1e-12 in k
  EXPECT_TRUE(std::isnan(xy_scale_for(s, r, 1.01 * ceiling * 1.01)));
}

TEST(SeedJobs, StudyFilesProducePlansThroughTheRegistry) {
  for (auto [file, plants] : {std::pair{"seed001_thin_128_72.toml", 72}, std::pair{"seed001_thin_72_50.toml", 50}}) {
    const app::VerbResult v = app::run_verb("thin", "cycle", study(file));
    EXPECT_EQ(v.exit_code, 0);
    EXPECT_EQ(v.json["plants"].get<int>(), plants) << file;
    EXPECT_EQ(v.json["target_cells_left_empty"].get<int>(), 0);
    const double t = v.json["time_per_tray_s"].get<double>();
    EXPECT_NEAR(v.json["plants_per_min"].get<double>(), 60.0 * plants / t, 1e-9);
    EXPECT_LE(v.json["route"]["gap_percent"].get<double>(), 100.0);
  }
  // The app's composition of the cam gives the library-level job's figure (same inputs).
  const app::VerbResult v = app::run_verb("thin", "cycle", study("seed001_thin_128_72.toml"));
  EXPECT_NEAR(v.json["time_per_tray_s"].get<double>(), run(seed_job("seed001_128", "seed001_72")).timing.total, 1e-9);
}

TEST(BadInput, EachNamesItsKey) {
  // The 540 × 280 mm 50-cell tray's 54 mm pitch is beyond the cam's 50 mm.
  EXPECT_TRUE(has(error_keys("seed001_thin_72_50.toml", {{"target.tray", "cn50"}}), "target.tray"));
  // Three fingers on a two-groove cam.
  EXPECT_TRUE(has(error_keys("seed001_thin_128_72.toml", {{"end_effector.fingers", "3"}}), "end_effector.fingers"));
  // A gantry that cannot accelerate.
  EXPECT_TRUE(has(error_keys("seed001_thin_128_72.toml", {{"gantry.x.acceleration_mm_per_s2", "0"}}),
                  "gantry.x.acceleration_mm_per_s2"));
  // Row 1 only, with every other row from the second: nothing.
  EXPECT_TRUE(has(error_keys("seed001_thin_128_72.toml",
                             {{"source.rows", "[1]"}, {"source.pick", "every_other_row"}, {"source.phase", "1"}}),
                  "source.pick"));
}

TEST(BadInput, CliExitsTwoAndWritesNothing) {
  const auto out = std::filesystem::temp_directory_path() / ("tdk_thin_bad_" + std::to_string(::getpid()));
  const auto r = tdk::test::run_tdk("thin cycle '" + (app::examples_dir() / "seed001_thin_128_72.toml").string() +
                                    "' --fingers 3 -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("end_effector.fingers"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// dem::run (run.hpp) from a program that links libtdk alone: a study parsed, run with checkpoints
// kept in memory, interrupted and continued; the continued run ends in the state of the straight run,
// bit for bit. A non-finite value, a blow-up and a cancel end the run cleanly with a typed status.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "common/dem_study.hpp"
#include "tdk/core/error.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/run.hpp"
#include "tdk/dem/spec.hpp"
#include "tdk/io/study.hpp"

namespace tdk::dem {
namespace {

// 36 spheres dropped on a floor; 400 steps of 10 us, a record every 50 steps, a checkpoint every 100.
const std::string kStudy =
    tdk::test::dem_header({.time_step_s = 1e-5,
                           .duration_s = 0.004,
                           .record_interval_s = 0.0005,
                           .domain_min_mm = {-8, -8, 0},
                           .domain_max_mm = {8, 8, 30},
                           .steel = false,
                           .restitution = 0.3,
                           .soil_pair_keys = "rolling = \"cdt\"\nrolling_friction = 0.1\n",
                           .dem_keys = "output_interval_s = 0.002\ncheckpoint_every_steps = 100\n"}) +
    R"([[dem.particles]]
kind = "lattice"
material = "soil"
min_mm = [-4, -4, 0.5]
max_mm = [4, 4, 6]
radius_mm = 1
jitter_mm = 0.05
velocity_m_per_s = [0, 0, -0.5]

[[dem.wall]]
name = "floor"
point_mm = [0, 0, 0]
normal = [0, 0, 1]
material = "soil"
)";

DemSpec study() {
  io::Study st = io::Study::parse(kStudy, "run.toml", {});
  DemSpec d = parse_dem_spec(st.root(), ".", 1);
  (void)validate_dem_spec(d, st.root());
  st.finish();  // throws on any problem: the study above is valid
  return d;
}

// Keeps everything in memory: the steps of records and frames, each checkpoint's bytes.
struct Memory final : Observer {
  std::uint64_t tag = 0;
  std::vector<long> records, frames;
  std::map<long, std::string> checkpoints;
  void record(const Model&, const State& s) override { records.push_back(s.step); }
  void frame(const Model&, const State& s) override { frames.push_back(s.step); }
  std::string checkpoint(const Model&, const State& s) override {
    checkpoints[s.step] = encode_checkpoint(s, tag);
    return "memory:" + std::to_string(s.step);
  }
};

TEST(DemRun, RunsAStudyWithCheckpointsAndARestartReproducesTheStraightRun) {
  const DemSpec d = study();
  const RunOptions o = run_options(d, {});
  EXPECT_EQ(o.end_step, 400);
  EXPECT_EQ(o.record_every, 50);
  EXPECT_EQ(o.frame_every, 200);
  Memory straight;
  straight.tag = checkpoint_tag(d);
  State s = make_state(d.model, d.particles, 1, d.bonds);
  ASSERT_EQ(s.size(), 18u);  // 3 x 3 x 2 at 2.1 mm
  const Summary sum = run(d.model, s, o, straight);
  EXPECT_TRUE(sum.ok()) << sum.message;
  EXPECT_STREQ(to_string(sum.status), "completed");
  EXPECT_EQ(sum.steps(), 400);
  EXPECT_DOUBLE_EQ(sum.simulated_s, 400 * 1e-5);
  EXPECT_EQ(straight.records, (std::vector<long>{0, 50, 100, 150, 200, 250, 300, 350, 400}));
  EXPECT_EQ(straight.frames, (std::vector<long>{0, 200, 400}));
  ASSERT_EQ(straight.checkpoints.size(), 4u);  // 100, 200, 300 and the end (not the start)
  EXPECT_EQ(sum.last_checkpoint_step, 400);
  EXPECT_EQ(sum.last_checkpoint, "memory:400");
  EXPECT_EQ(sum.message.find("converged"), std::string::npos);
  EXPECT_TRUE(sum.warnings.empty());
  const std::uint64_t h = state_hash(s);
  // Pinned (Box2D's EXPECTED_HASH): a change that moves this study's result at every thread count
  // alike fails here. Refresh it only for a change meant to move the numbers, and say so.
  EXPECT_EQ(fmt::format("{:016x}", h), "7769b9007ce6e21d");

  // Continued from the checkpoint of step 200: the records and frames of the second half, the same end.
  Memory rest;
  rest.tag = straight.tag;
  State r = decode_checkpoint(straight.checkpoints.at(200), straight.tag, d.model, "memory:200");
  EXPECT_EQ(r.step, 200);
  const Summary s2 = run(d.model, r, o, rest);
  EXPECT_TRUE(s2.ok());
  EXPECT_EQ(s2.first_step, 200);
  EXPECT_EQ(rest.records, (std::vector<long>{200, 250, 300, 350, 400}));
  EXPECT_EQ(rest.frames, (std::vector<long>{200, 400}));
  EXPECT_EQ(state_hash(r), h);
  EXPECT_EQ(straight.checkpoints.at(400), rest.checkpoints.at(400));  // the end state's bytes
}

TEST(DemRun, ACancelStopsWithACheckpointAndTheRestartEndsInTheSameState) {
  const DemSpec d = study();
  State ref = make_state(d.model, d.particles, 1, d.bonds);
  Memory m0;
  run(d.model, ref, run_options(d, {}), m0);

  // The flag is raised from the progress callback, at the first poll past step 130 (polls every 7
  // steps after the record at 100: step 135, off the record schedule).
  std::atomic<bool> cancel{false};
  tdk::RunOptions base;
  base.cancel = &cancel;
  base.threads = 2;  // and at another thread count
  base.progress = [&](double fraction, std::string_view) {
    if (fraction * 400.0 >= 130.0) cancel = true;
  };
  RunOptions o = run_options(d, base);
  o.poll_every = 7;
  Memory m;
  m.tag = checkpoint_tag(d);
  State s = make_state(d.model, d.particles, 2, d.bonds);
  const Summary sum = run(d.model, s, o, m);
  EXPECT_EQ(sum.status, RunStatus::kCancelled);
  EXPECT_EQ(s.step, 135);  // at the step boundary where the flag was seen
  EXPECT_EQ(sum.last_checkpoint_step, 135);
  EXPECT_NE(sum.message.find("memory:135"), std::string::npos) << sum.message;
  EXPECT_EQ(m.records.back(), 100);

  State r = decode_checkpoint(m.checkpoints.at(135), m.tag, d.model, "memory:135");
  Memory m2;
  const Summary s2 = run(d.model, r, run_options(d, {}), m2);
  EXPECT_TRUE(s2.ok());
  EXPECT_EQ(state_hash(r), state_hash(ref));
  EXPECT_EQ(m2.records.front(), 150);  // 135 is off the record schedule: no extra row
}

// Puts a NaN into the state at the record of one step (the state is the test's own, not const).
struct Poison final : Observer {
  long at = -1;
  std::string checkpoint(const Model&, const State& s) override { return "memory:" + std::to_string(s.step); }
  void record(const Model&, const State& s) override {
    if (s.step == at) const_cast<State&>(s).v[3].z = std::numeric_limits<double>::quiet_NaN();
  }
};

TEST(DemRun, ANonFiniteValueEndsTheRunNamingTheLastCheckpoint) {
  const DemSpec d = study();
  Poison p;
  p.at = 150;
  State s = make_state(d.model, d.particles, 1, d.bonds);
  const Summary sum = run(d.model, s, run_options(d, {}), p);
  EXPECT_EQ(sum.status, RunStatus::kNonFinite);
  EXPECT_STREQ(to_string(sum.status), "failed-nonfinite");
  EXPECT_EQ(sum.last_step, 151);  // the first bad step
  EXPECT_EQ(sum.last_checkpoint_step, 100);
  EXPECT_NE(sum.message.find("memory:100"), std::string::npos) << sum.message;
  EXPECT_NE(sum.message.find("step 151"), std::string::npos) << sum.message;

  // Bad from the start: no checkpoint was kept, and the message says so.
  p.at = 0;
  State t = make_state(d.model, d.particles, 1, d.bonds);
  const Summary s0 = run(d.model, t, run_options(d, {}), p);
  EXPECT_EQ(s0.status, RunStatus::kNonFinite);
  EXPECT_NE(s0.message.find("no checkpoint"), std::string::npos) << s0.message;
}

TEST(DemRun, ABlowUpEndsTheRunCleanly) {
  const DemSpec d = study();
  State s = make_state(d.model, d.particles, 1, d.bonds);
  s.v[0] = {0.0, 0.0, -80.0};  // 80 m/s x 10 us = 0.8 mm per step: 0.8 of the radius
  RunOptions o = run_options(d, {});
  o.poll_every = 1;  // checked after the first step, before any contact slows it
  Memory m;
  const Summary sum = run(d.model, s, o, m);
  EXPECT_EQ(sum.status, RunStatus::kBlowUp);
  EXPECT_STREQ(to_string(sum.status), "failed-blowup");
  EXPECT_EQ(sum.last_step, 1);
  EXPECT_NE(sum.message.find("of its radius per step"), std::string::npos) << sum.message;
}

TEST(DemRun, CountsParticlesThatEndOutsideTheDomainAsAWarning) {
  const DemSpec d = study();
  State s = make_state(d.model, d.particles, 1, d.bonds);
  s.x[0] = {0.0, 0.0, 0.05};  // 50 mm: above the 30 mm box, and still there 4 ms later
  s.v[0] = {};
  Memory m;
  const Summary sum = run(d.model, s, run_options(d, {}), m);
  EXPECT_TRUE(sum.ok());
  ASSERT_EQ(sum.warnings.size(), 1u);
  EXPECT_NE(sum.warnings[0].find("1 of"), std::string::npos) << sum.warnings[0];
}

// ---- The study's times and sizes are checked before anything is allocated or run ----

// The problems a study gives with `overrides`, as "key: message" lines.
std::string problems(const io::Overrides& overrides, const std::string& text = kStudy) {
  io::Study st = io::Study::parse(text, "run.toml", overrides);
  const DemSpec d = parse_dem_spec(st.root(), ".", 1);
  (void)validate_dem_spec(d, st.root());
  try {
    st.finish();
  } catch (const InputError& e) {
    std::string all;
    for (const auto& p : e.problems()) all += p.key + ": " + p.message + "\n";
    return all;
  }
  return {};
}
bool says(const io::Overrides& o, const std::string& key, const std::string& what, const std::string& text = kStudy) {
  const std::string p = problems(o, text);
  const bool ok = p.find(key) != std::string::npos && p.find(what) != std::string::npos;
  if (!ok) ADD_FAILURE() << "expected '" << key << "' and '" << what << "' in:\n" << p;
  return ok;
}

TEST(DemRunLimits, RefusesTimesThatAreNotFiniteOrGiveAnAbsurdNumberOfSteps) {
  EXPECT_TRUE(problems({}).empty()) << problems({});
  says({{"dem.duration_s", "inf"}}, "duration_s", "");
  // 1e300 s is refused by the study reader's magnitude check (no SI quantity beyond 1e15); 1e14 s
  // passes it and is refused by the run's own step count.
  says({{"dem.duration_s", "1e300"}}, "duration_s", "beyond any physical value");
  says({{"dem.duration_s", "1e14"}}, "duration_s", "more than 2^62");
  says({{"dem.time_step_s", "1e-300"}}, "duration_s", "more than 2^62");
  says({{"dem.duration_s", "1e-6"}}, "duration_s", "no step");
  says({{"dem.record_interval_s", "1e20"}}, "record_interval_s", "beyond any physical value");
  says({{"dem.record_interval_s", "1e14"}}, "record_interval_s", "longer than the run");
  says({{"dem.record_interval_s", "1e-7"}}, "record_interval_s", "half the time step");
  says({{"dem.output_interval_s", "inf"}}, "output_interval_s", "");
  says({{"dem.output_interval_s", "1e20"}}, "output_interval_s", "beyond any physical value");
  says({{"dem.output_interval_s", "1e14"}}, "output_interval_s", "longer than the run");
  says({{"dem.checkpoint_every_steps", "1000000"}}, "checkpoint_every_steps", "longer than the run");
}

TEST(DemRunLimits, RefusesParticlesThatWouldNotFitInMemoryBeforeMakingThem) {
  // The study with its lattice box replaced.
  const auto with = [](const std::string& box) {
    std::string t = kStudy;
    const std::string old = "min_mm = [-4, -4, 0.5]\nmax_mm = [4, 4, 6]";
    return t.replace(t.find(old), old.size(), box);
  };
  says({}, "max_mm", "GB", with("min_mm = [-1e6, -1e6, 0]\nmax_mm = [1e6, 1e6, 1e6]"));
  // At 1e17 mm (1e14 m, inside the reader's magnitude bound) a 2 mm spacing is below the resolution
  // of a double: the lattice would never advance. 1e22 mm is refused by the reader itself.
  says({}, "spacing_mm", "does not advance", with("min_mm = [0, 0, 1e17]\nmax_mm = [8, 8, 1e17]"));
  says({}, "min_mm", "beyond any physical value", with("min_mm = [0, 0, 1e22]\nmax_mm = [8, 8, 1e22]"));
  says({{"dem.max_memory_GB", "1e-6"}}, "max_mm", "max_memory_GB");
  // A random fill of 10^12 spheres is refused before any is drawn.
  std::string fill = kStudy;
  const std::string lattice = "kind = \"lattice\"";
  fill.replace(fill.find(lattice), lattice.size(), "kind = \"random\"\ncount = 1000000000000");
  fill.replace(fill.find("jitter_mm = 0.05\n"), 17, "");
  says({}, "count", "GB", fill);
}

}  // namespace
}  // namespace tdk::dem

// The feeding-line simulation against cases with known answers, and its determinism.
#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "tdk/doe/design.hpp"
#include "tdk/feeding/limits.hpp"
#include "tdk/feeding/simulate.hpp"
#include "tdk/feeding/sweep.hpp"

namespace tdk::feeding {
namespace {

// Identical rigid blocks: no spread in size, mass, friction, yield or lean.
FeedSpec identical_blocks() {
  FeedSpec s;
  s.block.edge_min = s.block.edge_max = s.block.edge;
  s.block.mass_mean = s.block.mass;
  s.block.mass_cv = s.block.friction_cv = s.block.yield_cv = s.block.lean_sd = 0.0;
  s.device.conveyor_speed = 0.090;  // feed in T/2 = 51.3 mm: inside [L, 1.5 L]
  s.sim.replicates = 3;
  return s;
}

// Push cycle with a given interval: close (0.2 s), push (2.25 s), open (0.2 s), interval.
CycleTiming timing(double interval) {
  CycleTiming t;
  t.push_time = 2.25;
  t.peak_accel = 0.04;
  t.release_offset = 0.2 + 2.25 + 0.2;
  t.period = t.release_offset + interval;
  return t;
}

TEST(FeedSimulation, IdenticalBlocksAndIdealTimingFeedEveryBlock) {
  const FeedSpec s = identical_blocks();
  // Interval 8 s: period 10.65 s ≥ 8 picks × 1.2 s, so the belt never overfills.
  const SimResult r = simulate(s, timing(8.0), RunOptions{});
  const long N = 3L * 4 * 6 * 8;
  EXPECT_EQ(r.total.blocks, N);
  EXPECT_EQ(r.total.fate[static_cast<int>(Fate::kPicked)], N);
  EXPECT_DOUBLE_EQ(r.success_rate.mean, 1.0);
  EXPECT_DOUBLE_EQ(r.sync_rate.mean, 1.0);
  EXPECT_DOUBLE_EQ(r.sync_rate.sd, 0.0);
}

TEST(FeedSimulation, SlowConveyorGivesTheEmptyPickRateTheTimingPredicts) {
  FeedSpec s = identical_blocks();
  s.device.frame_rows = 1;
  s.device.conveyor_speed = 0.050;  // feed in T/2 below L
  const double a1 = 9.8 * (0.754 * std::cos(0.5235987755982988) - 0.5), v = 0.05, L = 0.04, T = 1.2;
  // A queued block starts from rest when the one ahead is gripped and covers L in
  // τ = v/a1 + (L − v²/(2a1))/v; it is gripped at the first cycle at least T/2 after it is in
  // place, so each queued block costs ceil((τ + T/2)/T) − 1 empty cycles.
  const double tau = v / a1 + (L - v * v / (2 * a1)) / v;
  const long empty_per_block = static_cast<long>(std::ceil((tau + T / 2) / T)) - 1;
  ASSERT_EQ(empty_per_block, 1);
  const LoadOutcome o = simulate_load(s, timing(8.0), 1, 0, true);
  for (const Counts& c : o.lines) {
    EXPECT_EQ(c.fate[static_cast<int>(Fate::kPicked)], 8);
    EXPECT_EQ(c.empty_picks, 7 * empty_per_block);  // 7 queued blocks behind the first
    EXPECT_EQ(c.pick_cycles, 8 + 7 * empty_per_block);
  }
}

TEST(FeedSimulation, RodLowerThanEveryBlockJamsEveryBlock) {
  FeedSpec s;  // the study's spread: edges 39.0 ... 42.5 mm
  s.device.rod_height = 0.0385;
  s.sim.replicates = 4;
  const SimResult r = simulate(s, timing(8.0), RunOptions{});
  EXPECT_EQ(r.total.fate[static_cast<int>(Fate::kJam)], r.total.blocks);
  EXPECT_DOUBLE_EQ(r.success_rate.max, 0.0);
}

TEST(FeedSimulation, PickerFasterThanTheBlockClearsGivesDoubleFeeds) {
  FeedSpec s = identical_blocks();
  s.device.frame_rows = 1;
  s.device.conveyor_speed = 0.140;  // a queued block closes the gap in 0.33 s
  s.pickup.clear_time = 0.5;        // picker needs 0.5 s to lift clear
  const LoadOutcome o = simulate_load(s, timing(8.0), 1, 0, true);
  // Every second block arrives while the picker is still lifting the one ahead.
  for (const Counts& c : o.lines) {
    EXPECT_EQ(c.fate[static_cast<int>(Fate::kDoubleFeed)], 4);
    EXPECT_EQ(c.fate[static_cast<int>(Fate::kPicked)], 4);
  }
}

TEST(FeedSimulation, WeakBlocksAreCrushedByTheQueueBehindThem) {
  FeedSpec s = identical_blocks();
  s.device.frame_rows = 1;
  // Queue force per block behind, eq. (7): G(sin α + μ2 cos α) = 0.9606 N. With a yield force
  // of 5 N, a block is crushed when more than 5 blocks wait behind it: blocks 0, 1 (7 and 6 behind).
  const double per = queue_force(1, s.block.mass, s.block.mu_belt, s.device.tilt, s.device.gravity);
  s.block.yield_force = 5.0;
  const long expect = 8 - (static_cast<long>(std::floor(5.0 / per)) + 1);
  const LoadOutcome o = simulate_load(s, timing(8.0), 1, 0, true);
  for (const Counts& c : o.lines) EXPECT_EQ(c.fate[static_cast<int>(Fate::kCrushed)], expect);
  EXPECT_EQ(expect, 2);
}

TEST(FeedSimulation, ShortIntervalOverfillsTheBelt) {
  FeedSpec s = identical_blocks();
  // Period 2.65 + 2 = 4.65 s delivers 8 blocks against 3.9 picks: the queue reaches the stop bar.
  const LoadOutcome o = simulate_load(s, timing(2.0), 1, 0, true);
  EXPECT_GT(o.total.fate[static_cast<int>(Fate::kOverfill)], 0);
  EXPECT_LT(o.success_rate, 1.0);
}

TEST(FeedSimulation, SameSeedSameCountsAtAnyThreadCount) {
  FeedSpec s;
  s.sim.replicates = 37;
  s.device.rod_height = 0.046;  // some jams, so the counts are not trivial
  RunOptions one, two;
  one.seed = two.seed = 12345;
  one.threads = 1;
  two.threads = 2;
  const SimResult a = simulate(s, timing(8.0), one), b = simulate(s, timing(8.0), two);
  ASSERT_EQ(a.replicates.size(), b.replicates.size());
  for (std::size_t i = 0; i < a.replicates.size(); ++i) {
    EXPECT_EQ(a.replicates[i].sync_rate, b.replicates[i].sync_rate);
    EXPECT_EQ(a.replicates[i].success_rate, b.replicates[i].success_rate);
    for (int f = 0; f < kFateCount; ++f) EXPECT_EQ(a.replicates[i].total.fate[f], b.replicates[i].total.fate[f]);
  }
  EXPECT_EQ(a.sync_rate.mean, b.sync_rate.mean);
  EXPECT_EQ(a.success_rate.sd, b.success_rate.sd);
  EXPECT_GT(a.total.fate[static_cast<int>(Fate::kJam)], 0);
  // A different seed gives different blocks.
  RunOptions other = one;
  other.seed = 54321;
  EXPECT_NE(simulate(s, timing(8.0), other).total.fate[static_cast<int>(Fate::kJam)],
            a.total.fate[static_cast<int>(Fate::kJam)]);
}

TEST(FeedSimulation, BlocksFollowTheStudyDistributions) {
  const BlockSpec b;
  Rng rng = make_stream(7, 0, 0);
  const int n = 20000;
  double se = 0, sm = 0, sm2 = 0, emin = 1, emax = 0;
  for (int i = 0; i < n; ++i) {
    const Block k = draw_block(b, rng);
    se += k.edge;
    sm += k.mass;
    sm2 += k.mass * k.mass;
    emin = std::min(emin, k.edge);
    emax = std::max(emax, k.edge);
  }
  const double mean = sm / n, sd = std::sqrt(sm2 / n - mean * mean);
  EXPECT_GE(emin, b.edge_min);
  EXPECT_LE(emax, b.edge_max);
  // Sampling error of the mean edge: sd 1.01 mm/√n = 0.007 mm; 5 sd = 0.04 mm.
  EXPECT_NEAR(se / n, 0.5 * (b.edge_min + b.edge_max), 4e-5);
  // Mean mass: sd 6.98 g/√n = 0.05 g; 5 sd = 0.25 g. CV: standard error ≈ 0.04 % abs; allow 0.3 %.
  EXPECT_NEAR(mean, b.mass_mean, 2.5e-4);
  EXPECT_NEAR(sd / mean, b.mass_cv, 0.003);
}

// ---- The frame bottom height d (the paper's factor X1): the partition's push on each block ----

long fate(const SimResult& r, Fate f) { return r.total.fate[static_cast<int>(f)]; }

TEST(FeedFrameHeight, APartitionAboveEveryBlockMissesItAndNothingIsPicked) {
  FeedSpec s;                             // the study's spread: edges 39.0 ... 42.5 mm
  s.device.frame_bottom_height = 0.0430;  // the partition's band starts above the largest block
  s.sim.replicates = 3;
  const SimResult r = simulate(s, timing(8.0), RunOptions{});
  EXPECT_EQ(fate(r, Fate::kUnpushed), r.total.blocks);
  EXPECT_DOUBLE_EQ(r.success_rate.max, 0.0);
}

TEST(FeedFrameHeight, AboveTheTippingHeightOfIdenticalBlocksEveryBlockTips) {
  FeedSpec s = identical_blocks();
  const CycleTiming ct = timing(8.0);
  const double d_tip =
      push_tip_height(s.block.mass, s.block.edge, s.block.mu_tray, ct.peak_accel, s.device.tilt, s.device.gravity);
  s.device.frame_bottom_height = d_tip + 1e-4;  // 0.1 mm above: the push tips every block
  const SimResult r = simulate(s, ct, RunOptions{});
  EXPECT_EQ(fate(r, Fate::kTipLateral), r.total.blocks);
  EXPECT_DOUBLE_EQ(r.success_rate.max, 0.0);
}

TEST(FeedFrameHeight, AtTheCentreOfTheWindowIdenticalBlocksAreAllPicked) {
  FeedSpec s = identical_blocks();
  const CycleTiming ct = timing(8.0);
  // The window of d for a nominal block: [0, d_tip) (the partition engages it and slides it).
  s.device.frame_bottom_height = 0.5 * push_tip_height(s.block.mass, s.block.edge, s.block.mu_tray, ct.peak_accel,
                                                       s.device.tilt, s.device.gravity);
  const SimResult r = simulate(s, ct, RunOptions{});
  EXPECT_EQ(fate(r, Fate::kPicked), r.total.blocks);
  EXPECT_DOUBLE_EQ(r.success_rate.min, 1.0);
}

TEST(FeedFrameHeight, TheTippedFractionIsTheFrictionTailThePushBalancePredicts) {
  FeedSpec s = identical_blocks();
  s.block.friction_cv = 0.05;
  s.device.frame_bottom_height = 0.025;
  s.sim.replicates = 20;
  const CycleTiming ct = timing(8.0);
  // A block tips when μ1·N + m·a > N·L/(L + d) (side plate idle for μ1 > tan 30°): a threshold on
  // μ1, whose draws are normal with the study's CV, so the tipped fraction is a normal tail.
  const double N = s.block.mass * s.device.gravity * std::cos(s.device.tilt);
  const double L = s.block.edge, d = s.device.frame_bottom_height;
  const double mu_crit = L / (L + d) - s.block.mass * ct.peak_accel / N;
  const double z = (mu_crit / s.block.mu_tray - 1.0) / s.block.friction_cv;
  const double p = 0.5 * std::erfc(z / std::sqrt(2.0));
  const SimResult r = simulate(s, ct, RunOptions{});
  const double n = static_cast<double>(r.total.blocks), tipped = static_cast<double>(fate(r, Fate::kTipLateral));
  ASSERT_GT(p, 0.05);  // a tail that 3840 blocks resolve
  // Binomial sampling error of the fraction: sqrt(p(1 − p)/n) ≈ 0.006 at p ≈ 0.17; allow 4 of them.
  EXPECT_NEAR(tipped / n, p, 4.0 * std::sqrt(p * (1.0 - p) / n));
}

// The paper's Box-Behnken experiment (Table 2: d 5-25 mm, rod 45-55 mm, speed 80-140 mm/s; 17 runs)
// on the simulated device, fitted by the doe engine's quadratic model (partial SS, as Table 4).
// Four loads per run (768 blocks): the X1 effect is ~8 points against a run-to-run sd below 1.
TEST(FeedFrameHeight, VirtualBoxBehnkenGivesX1AndItsSquareThePapersSignsAndSignificance) {
  SweepSpec w;
  w.design = "box_behnken";
  w.keys = {"device.frame_bottom_height_mm", "device.rod_height_mm", "device.conveyor_speed_mm_per_s"};
  w.labels = w.keys;
  w.low = {5.0, 45.0, 80.0};
  w.high = {25.0, 55.0, 140.0};
  const doe::Design bbd = doe::box_behnken(3, 5);
  ASSERT_EQ(bbd.rows(), 17);
  for (int r = 0; r < bbd.rows(); ++r) w.coded.push_back({bbd.coded(r, 0), bbd.coded(r, 1), bbd.coded(r, 2)});
  const auto make = [&](std::size_t r) {
    FeedSpec s;  // the paper's device (examples/seed003_feed.toml is the defaults)
    s.sim.replicates = 4;
    s.device.frame_bottom_height = 1e-3 * w.actual(r, 0);
    s.device.rod_height = 1e-3 * w.actual(r, 1);
    s.device.conveyor_speed = 1e-3 * w.actual(r, 2);
    return s;
  };
  RunOptions opt;
  opt.seed = 2022;
  const SweepResult res = run_sweep(w, make, opt);
  ASSERT_EQ(res.runs.size(), 17u);
  const std::vector<ResponseModel> models = analyze_sweep(w, res);
  ASSERT_TRUE(models[1].sim.has_value()) << models[1].error;
  int seen = 0;
  for (const TermComparison& t : models[1].terms)
    if (t.term == "X1" || t.term == "X1^2") {
      ++seen;
      EXPECT_LT(t.sim_estimate, 0.0) << t.term;  // the paper: −1.07 and −1.77
      EXPECT_LT(t.sim_p, 0.05) << t.term;        // the paper: p < 0.0001 for both
    }
  EXPECT_EQ(seen, 2);
}

TEST(FeedSimulation, ACancelRequestStopsTheRunAndMarksIt) {
  FeedSpec s;
  s.sim.replicates = 1000;
  std::atomic<bool> cancel{true};
  RunOptions opt;
  opt.cancel = &cancel;
  const SimResult r = simulate(s, timing(8.0), opt);
  EXPECT_EQ(r.summary.status, Status::kCancelled);
  EXPECT_TRUE(r.replicates.empty());
  SweepSpec w;
  w.keys = {"device.rod_height_mm"};
  w.low = {45.0};
  w.high = {55.0};
  w.coded = {{-1.0}, {1.0}};
  const SweepResult sw = run_sweep(
      w, [&](std::size_t) { return s; }, opt);
  EXPECT_EQ(sw.summary.status, Status::kCancelled);
  EXPECT_TRUE(sw.runs.empty());
}

}  // namespace
}  // namespace tdk::feeding

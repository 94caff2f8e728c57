#pragma once
// A stochastic discrete-event simulation of the feeding device: `lines` conveyor lines, each fed
// from its own frame of rows × blocks, every block drawn from the study's distributions. Events
// are computed in closed form per block (push, release, travel, queueing, pick), so a frame of 4
// lines costs microseconds. Failure modes come from the same mechanics as the limits
// (limits.hpp), checked block by block with each block's own size, mass and friction:
//   unpushed     the partition's band [d, d + H] misses the block (d ≥ its edge): left in the frame
//   tip_lateral  the partition's push, at the middle of the band it covers on the block, tips the
//                block instead of sliding it (eq. 1 per block, the study's push model): it rides the
//                belt on its side like any block and is counted as a failure (its first one)
//   jam          the block's height with its lean above the guide rod: removed, the line stalls
//   tip_belt     rod above the catch height and the arrival impact tips the block past balance
//   crushed      eq. (7) queue force of the blocks behind above the block's yield force
//   overfill     the belt queue reaches the stop bar when it closes: the bar lands on the block
//   double_feed  the next block reaches the pick point before the picker has lifted the last clear
//   empty_pick   a pick-up cycle with no block in place (counted per cycle, not per block)
// Randomness: one SplitMix64 stream per (seed, replicate, line), so results are identical at any
// thread count.
#include <cstdint>
#include <vector>

#include "tdk/core/run.hpp"
#include "tdk/feeding/spec.hpp"

namespace tdk::feeding {

/// One block's properties (SI).
struct Block {
  double edge = 0.04, mass = 0.085, mu_tray = 0.587, mu_belt = 0.754, mu_rod = 0.494, yield = 92.24;
  double lean = 0.0;  ///< forward lean on the belt, rad
};

/// Draws a block from the study's distributions: edge uniform in [edge_min, edge_max]; mass,
/// friction and yield normal with their CVs (truncated to 20 %…180 % of the mean); lean
/// half-normal with sd lean_sd.
struct Rng {
  std::uint64_t state;
  std::uint64_t next();
  double uniform();  ///< [0, 1)
  double normal();   ///< standard normal (Box–Muller, both values used)
  bool has_spare = false;
  double spare = 0.0;
};
Rng make_stream(std::uint64_t seed, std::uint64_t replicate, std::uint64_t line);
Block draw_block(const BlockSpec& b, Rng& rng);
/// The study's nominal block (edge, mass and friction of the limits, no lean).
Block nominal_block(const BlockSpec& b);

/// The timing of one push cycle, shared by every line (one linkage, one controller).
struct CycleTiming {
  double push_time = 0.0;       ///< duration of one lateral push, s
  double peak_accel = 0.0;      ///< peak acceleration of the push, m/s²
  double period = 0.0;          ///< push cycle P = close + push + open + interval, s
  double release_offset = 0.0;  ///< release time of a row after its cycle starts, s
};

enum class Fate : std::uint8_t { kPicked, kTipLateral, kJam, kTipBelt, kCrushed, kOverfill, kDoubleFeed, kUnpushed };
const char* to_string(Fate f);
constexpr int kFateCount = 8;

/// What happened to one block (for the timing diagram and the per-block CSV).
struct BlockEvent {
  int line = 0, row = 0, index = 0;
  Fate fate = Fate::kPicked;
  double edge = 0.0;    ///< m
  double start = 0.0;   ///< time it starts moving on the belt, s
  double y0 = 0.0;      ///< its front's distance to the pick point at start, m
  double ready = 0.0;   ///< time its front reaches the pick point (NaN if it never does), s
  double leave = 0.0;   ///< time it leaves the line (picked, removed), s
  bool queued = false;  ///< it reached the pick point from rest behind the previous block
};

/// Counts of one line, or summed.
struct Counts {
  long blocks = 0;             ///< blocks loaded
  long fate[kFateCount] = {};  ///< by Fate; fate[kPicked] = successes
  long empty_picks = 0;        ///< pick-up cycles with no block in place
  long pick_cycles = 0;        ///< pick-up cycles in the working window
  Counts& operator+=(const Counts& o);
};

/// One frame load of the whole device.
struct LoadOutcome {
  std::vector<Counts> lines;
  Counts total;
  double sync_rate = 1.0;         ///< Y1, section 3.1.1
  std::vector<double> line_sync;  ///< per line: (N_l − remaining_l)/N_l when the first line finishes
  double success_rate = 1.0;      ///< Y2 = picked intact / blocks loaded
  double first_finish = 0.0;      ///< s
  double last_finish = 0.0;       ///< s
};

/// Simulates one load (frames × rows × blocks on every line). `nominal`: every block is the
/// nominal block (no randomness). `trace` (may be null) receives every block's events.
LoadOutcome simulate_load(const FeedSpec& spec, const CycleTiming& timing, std::uint64_t seed, std::uint64_t replicate,
                          bool nominal, std::vector<BlockEvent>* trace = nullptr);

/// Mean and sample standard deviation over replicates.
struct Spread {
  double mean = 0.0, sd = 0.0, min = 0.0, max = 0.0;
};

struct SimResult {
  std::vector<LoadOutcome> replicates;
  Counts total;                    ///< summed over replicates
  Spread sync_rate, success_rate;  ///< Y1, Y2 as fractions
  std::vector<Spread> fate_rate;   ///< per Fate, fraction of blocks
  Spread empty_pick_rate;          ///< per pick-up cycle
  Summary summary;
};

/// Runs `spec.sim.replicates` loads, replicates spread over `opt.threads` (results identical at
/// any thread count), reduced in replicate order.
SimResult simulate(const FeedSpec& spec, const CycleTiming& timing, const RunOptions& opt);

}  // namespace tdk::feeding

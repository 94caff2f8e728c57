#include "tdk/feeding/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "tdk/core/units.hpp"
#include "tdk/feeding/limits.hpp"

namespace tdk::feeding {

namespace {
using tdk::units::kNaN;
constexpr double kEps = 1e-9;  // s: instants closer than this are the same instant

std::uint64_t splitmix(std::uint64_t& s) {
  // SplitMix64 (Steele, Lea and Flood 2014): a counter-based stream, one per (seed, replicate, line).
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double clamp_normal(Rng& rng, double mean, double cv) {
  if (cv <= 0.0) return mean;
  const double v = mean * (1.0 + cv * rng.normal());
  return std::clamp(v, 0.2 * mean, 1.8 * mean);
}
}  // namespace

std::uint64_t Rng::next() { return splitmix(state); }

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::normal() {
  if (has_spare) {
    has_spare = false;
    return spare;
  }
  // Box–Muller; u1 in (0, 1] so the logarithm is finite.
  const double u1 = 1.0 - uniform(), u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1)), t = 2.0 * 3.14159265358979323846 * u2;
  spare = r * std::sin(t);
  has_spare = true;
  return r * std::cos(t);
}

Rng make_stream(std::uint64_t seed, std::uint64_t replicate, std::uint64_t line) {
  std::uint64_t s = seed;
  std::uint64_t a = splitmix(s);
  std::uint64_t t = a ^ (replicate * 0xD1B54A32D192ED03ULL);
  std::uint64_t b = splitmix(t);
  std::uint64_t u = b ^ (line * 0x8CB92BA72F3D8DD7ULL);
  return Rng{splitmix(u)};
}

Block draw_block(const BlockSpec& b, Rng& rng) {
  Block k;
  k.edge = b.edge_min + (b.edge_max - b.edge_min) * rng.uniform();
  k.mass = clamp_normal(rng, b.mass_mean, b.mass_cv);
  k.mu_tray = clamp_normal(rng, b.mu_tray, b.friction_cv);
  k.mu_belt = clamp_normal(rng, b.mu_belt, b.friction_cv);
  k.mu_rod = clamp_normal(rng, b.mu_rod, b.friction_cv);
  k.yield = clamp_normal(rng, b.yield_force, b.yield_cv);
  k.lean = std::fabs(b.lean_sd * rng.normal());
  return k;
}

Block nominal_block(const BlockSpec& b) {
  return Block{b.edge, b.mass, b.mu_tray, b.mu_belt, b.mu_rod, b.yield_force, 0.0};
}

const char* to_string(Fate f) {
  switch (f) {
    case Fate::kPicked: return "picked";
    case Fate::kTipLateral: return "tip_lateral";
    case Fate::kJam: return "jam";
    case Fate::kTipBelt: return "tip_belt";
    case Fate::kCrushed: return "crushed";
    case Fate::kOverfill: return "overfill";
    case Fate::kDoubleFeed: return "double_feed";
    case Fate::kUnpushed: return "unpushed";
  }
  return "unknown";
}

Counts& Counts::operator+=(const Counts& o) {
  blocks += o.blocks;
  for (int i = 0; i < kFateCount; ++i) fate[i] += o.fate[i];
  empty_picks += o.empty_picks;
  pick_cycles += o.pick_cycles;
  return *this;
}

namespace {

// The state of one block through the line, filled in two passes.
struct Slot {
  Block b;
  int row = 0, index = 0;
  bool on_belt = true;  // false: left in the frame, jammed under the rod or removed at the stop bar
  bool double_fed = false;
  Fate fate = Fate::kPicked;
  double start = 0, y0 = 0, ready = kNaN, leave = 0;
  double a1 = 0;
  bool queued = false;
  // A block keeps its first failure: one that toppled in the push still rides the belt on its
  // side (a cube is a cube) and takes part in the queue, but stays counted as toppled.
  void fail(Fate f) {
    if (fate == Fate::kPicked) fate = f;
  }
};

// The lateral push of one block (seed 003, section 2.2): whether the partition engages it, and
// whether its push, at the middle of the band it covers, tips the block rather than sliding it.
Fate lateral_fate(const FeedSpec& spec, const Block& b, double accel) {
  const DeviceSpec& D = spec.device;
  const double d = D.frame_bottom_height;
  const double h = push_height(b.edge, d, D.partition_height);
  if (std::isnan(h)) return Fate::kUnpushed;
  const bool tips = spec.sim.push == PushModel::kAsPrinted
                        ? d > tip_height_max(b.mass, b.edge, b.mu_tray, accel, D.tilt, D.gravity)  // seed 003, eq. (1)
                        : push_tips(push_balance(b.mass, b.mu_tray, accel, D.tilt, D.gravity), b.edge, h);
  return tips ? Fate::kTipLateral : Fate::kPicked;
}

// Simulates one line; `slots` holds its blocks in feeding order (rows, front block first).
Counts run_line(const FeedSpec& spec, const CycleTiming& ct, std::vector<Slot>& slots) {
  const DeviceSpec& D = spec.device;
  const double g = D.gravity, T = spec.pick_period(), v2 = D.conveyor_speed;
  const int n = D.blocks_per_row;
  const int rows = D.frame_rows * spec.sim.frames;
  Counts c;
  c.blocks = static_cast<long>(slots.size());

  // Pass 1, per row: the lateral push (engagement and tipping, eq. 1) and the entry under the guide rod
  // (jamming); both depend on the block alone. A jam holds the rest of its row until cleared.
  for (int r = 0; r < rows; ++r) {
    const double release = r * ct.period + ct.release_offset;
    double hold = release, y = D.conveyor_length;
    for (int k = 0; k < n; ++k) {
      Slot& s = slots[static_cast<std::size_t>(r * n + k)];
      s.row = r;
      s.index = k;
      s.y0 = y;
      y += s.b.edge;
      s.a1 = belt_acceleration(s.b.mu_belt, D.tilt, g);  // seed 003, eq. (8), this block's μ2
      s.fate = lateral_fate(spec, s.b, ct.peak_accel);
      if (s.fate == Fate::kUnpushed) {
        s.on_belt = false;  // the partition passed over it: left in the frame
        s.leave = release;
        continue;
      }
      s.start = hold;
      if (lean_height(s.b.edge, s.b.lean) > D.rod_height) {
        s.on_belt = false;  // taller than the rod with its lean: stuck at the rod entrance
        s.fail(Fate::kJam);
        s.leave = hold + spec.pickup.jam_clear_time;
        hold = s.leave;
      }
    }
  }

  // Pass 2, in feeding order: overfill at the stop bar, travel and queueing, double feed,
  // tipping on the belt, crushing in the queue, and the pick on the picker's fixed time grid.
  const double lead = spec.pickup.lead_fraction * T;
  const double catch_tilt = D.tilt;
  bool have_prev = false;
  double prev_pick = 0.0, prev_edge = 0.0;  // the last block that left the pick point (gap and timing)
  double last_grip = 0.0;                   // the picker's last grip
  double first_pick = kNaN, last_pick = kNaN;
  long picks = 0;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    Slot& s = slots[i];
    if (!s.on_belt) continue;

    // Overfill: where is the block when the stop bar closes for the next row?
    if (s.row + 1 < rows) {
      const double t_close = (s.row + 1) * ct.period;
      double ahead = 0.0;  // queue of blocks still on the belt ahead of it at t_close
      for (std::size_t j = i; j-- > 0;) {
        const Slot& o = slots[j];
        if (!o.on_belt || o.fate == Fate::kOverfill) continue;
        if (o.leave <= t_close + kEps) break;
        ahead += o.b.edge;
      }
      const double free_y = s.y0 - feed_distance(t_close - s.start, s.a1, v2);
      if (std::max(free_y, ahead) > D.conveyor_length - s.b.edge + kEps) {
        s.fail(Fate::kOverfill);  // the closing stop bar lands on it
        s.on_belt = false;
        s.leave = t_close;
        continue;
      }
    }

    // Travel: free run to the pick point, or from rest behind the block ahead once it is picked.
    double v_imp = std::min(v2, std::sqrt(2.0 * s.a1 * s.y0));
    s.ready = s.start + feed_time(s.y0, s.a1, v2);
    if (have_prev && s.y0 > prev_edge && s.start + feed_time(s.y0 - prev_edge, s.a1, v2) < prev_pick - kEps) {
      s.queued = true;
      s.ready = prev_pick + feed_time(prev_edge, s.a1, v2);
      v_imp = std::max(std::min(v2, std::sqrt(2.0 * s.a1 * (s.y0 - prev_edge))),
                       std::min(v2, std::sqrt(2.0 * s.a1 * prev_edge)));
    } else if (have_prev) {
      s.ready = std::max(s.ready, prev_pick);
    }

    // Double feed: it reaches the pick point before the picker has lifted the last block clear.
    if (have_prev && s.ready < last_grip + spec.pickup.clear_time - kEps) {
      s.fail(Fate::kDoubleFeed);
      s.double_fed = true;
      s.leave = s.ready;
      prev_pick = s.ready;  // the next block closes up behind this one from here
      prev_edge = s.b.edge;
      continue;
    }

    // The pick: the first instant of the picker's grid at least `lead` after the block is in place.
    double p = T * std::ceil((s.ready + lead) / T - kEps);
    if (have_prev) p = std::max(p, last_grip + T);
    s.leave = p;

    // Tipping on the belt: the rod is above the catch height and the arrival impact (angular
    // momentum about the front edge: ω = 3v/(4L), kinetic energy 3/16·m·v²) lifts the centre of
    // mass over the edge from the block's lean: ΔU = m·g·L/√2·(1 − sin(3π/4 − α − lean)).
    const bool rod_misses = D.rod_height > rod_catch_height(s.b.edge, catch_tilt);
    const double barrier =
        s.b.lean >= units::kPi / 4.0 - D.tilt
            ? 0.0
            : g * s.b.edge / std::sqrt(2.0) * (1.0 - std::sin(0.75 * units::kPi - D.tilt - s.b.lean));
    if (rod_misses && 3.0 / 16.0 * v_imp * v_imp >= barrier) s.fail(Fate::kTipBelt);

    // Crushing: eq. (7) force of the blocks queued behind it when it is picked, against its yield force.
    if (s.fate == Fate::kPicked) {
      double force = 0.0, gap = s.b.edge;
      for (std::size_t j = i + 1; j < slots.size(); ++j) {
        const Slot& o = slots[j];
        if (!o.on_belt) continue;
        if (o.y0 <= gap || o.start + feed_time(o.y0 - gap, o.a1, v2) > p) break;
        force += queue_force(1, o.b.mass, o.b.mu_belt, D.tilt, g);  // seed 003, eq. (7)
        gap += o.b.edge;
      }
      if (force > s.b.yield) s.fate = Fate::kCrushed;
    }

    if (std::isnan(first_pick)) first_pick = p;
    last_pick = p;
    ++picks;
    have_prev = true;
    prev_pick = p;
    prev_edge = s.b.edge;
    last_grip = p;
  }

  for (const Slot& s : slots) ++c.fate[static_cast<int>(s.fate)];
  if (picks > 0) {
    c.pick_cycles = std::lround((last_pick - first_pick) / T) + 1;
    c.empty_picks = c.pick_cycles - picks;
  }
  return c;
}

}  // namespace

LoadOutcome simulate_load(const FeedSpec& spec, const CycleTiming& timing, std::uint64_t seed, std::uint64_t replicate,
                          bool nominal, std::vector<BlockEvent>* trace) {
  const DeviceSpec& D = spec.device;
  const std::size_t per_line =
      static_cast<std::size_t>(D.frame_rows) * static_cast<std::size_t>(spec.sim.frames) * D.blocks_per_row;
  LoadOutcome out;
  out.lines.resize(static_cast<std::size_t>(D.lines));
  std::vector<double> finish(static_cast<std::size_t>(D.lines), 0.0);
  std::vector<std::vector<double>> leaves(static_cast<std::size_t>(D.lines));
  std::vector<Slot> slots(per_line);
  for (int l = 0; l < D.lines; ++l) {
    // Draw the line's blocks in feeding order from its own stream.
    Rng rng = make_stream(seed, replicate, static_cast<std::uint64_t>(l));
    const Block nb = nominal_block(spec.block);
    for (auto& s : slots) {
      s = Slot();
      s.b = nominal ? nb : draw_block(spec.block, rng);
    }
    Counts c = run_line(spec, timing, slots);
    out.lines[static_cast<std::size_t>(l)] = c;
    out.total += c;
    auto& lv = leaves[static_cast<std::size_t>(l)];
    lv.reserve(per_line);
    for (const Slot& s : slots) {
      lv.push_back(s.leave);
      finish[static_cast<std::size_t>(l)] = std::max(finish[static_cast<std::size_t>(l)], s.leave);
      if (trace)
        trace->push_back(BlockEvent{l, s.row, s.index, s.fate, s.b.edge, s.start, s.y0,
                                    s.on_belt || s.double_fed ? s.ready : kNaN, s.leave, s.queued});
    }
  }

  // Synchronisation, section 3.1.1: when the first line has fed its last block, the blocks still
  // in the other lines; Y1 = (N − remaining)/N with N every block loaded into the device.
  const auto first = static_cast<std::size_t>(std::min_element(finish.begin(), finish.end()) - finish.begin());
  const double tf = finish[first];
  long remaining = 0;
  out.line_sync.resize(finish.size());
  for (std::size_t l = 0; l < finish.size(); ++l) {
    long rem = 0;
    for (double t : leaves[l]) rem += t > tf + kEps ? 1 : 0;
    out.line_sync[l] = per_line ? 1.0 - static_cast<double>(rem) / static_cast<double>(per_line) : 1.0;
    if (l != first) remaining += rem;
  }
  const double N = static_cast<double>(out.total.blocks);
  out.sync_rate = N > 0 ? (N - static_cast<double>(remaining)) / N : 1.0;
  out.success_rate = N > 0 ? static_cast<double>(out.total.fate[0]) / N : 1.0;  // Y2
  out.first_finish = tf;
  out.last_finish = *std::max_element(finish.begin(), finish.end());
  return out;
}

namespace {
Spread spread_of(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  double sum = 0.0;
  s.min = s.max = v.front();
  for (double x : v) {
    sum += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}
}  // namespace

SimResult simulate(const FeedSpec& spec, const CycleTiming& timing, const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  SimResult r;
  const int reps = spec.sim.replicates;
  r.replicates.resize(static_cast<std::size_t>(reps));
  // Replicates are independent streams; the static schedule only decides who computes which.
  // A cancel request skips the replicates not yet started; the result is then marked cancelled.
#pragma omp parallel for schedule(static) num_threads(std::max(1, opt.threads))
  for (int i = 0; i < reps; ++i)
    if (!opt.cancelled())
      r.replicates[static_cast<std::size_t>(i)] =
          simulate_load(spec, timing, opt.seed, static_cast<std::uint64_t>(i), false);
  if (opt.cancelled()) {
    r.summary.status = Status::kCancelled;
    r.summary.message = "cancelled";
    r.replicates.clear();
    return r;
  }

  // Reduction in replicate order.
  std::vector<double> y1, y2, ep;
  std::vector<std::vector<double>> fr(kFateCount);
  for (const auto& o : r.replicates) {
    r.total += o.total;
    y1.push_back(o.sync_rate);
    y2.push_back(o.success_rate);
    ep.push_back(o.total.pick_cycles
                     ? static_cast<double>(o.total.empty_picks) / static_cast<double>(o.total.pick_cycles)
                     : 0.0);
    for (int f = 0; f < kFateCount; ++f)
      fr[static_cast<std::size_t>(f)].push_back(static_cast<double>(o.total.fate[f]) /
                                                static_cast<double>(std::max(1L, o.total.blocks)));
  }
  r.sync_rate = spread_of(y1);
  r.success_rate = spread_of(y2);
  r.empty_pick_rate = spread_of(ep);
  for (const auto& f : fr) r.fate_rate.push_back(spread_of(f));
  r.summary.iterations = reps;
  r.summary.message = "simulated " + std::to_string(reps) + " loads";
  r.summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace tdk::feeding

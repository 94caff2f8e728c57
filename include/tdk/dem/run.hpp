#pragma once
// A whole DEM run: the time loop with its schedule of records, frames, checkpoints and cancellation
// checks, and the handling of a run that goes wrong (a non-finite value, a blow-up). What becomes of
// a record, a frame or a checkpoint is the caller's business, through an Observer: the `tdk dem run`
// command writes VTP/PVD frames, a CSV time series and checkpoint files; a test keeps them in memory.
//
//   dem::DemSpec spec = dem::parse_dem_spec(...);               // or a Model built in code
//   dem::State s = dem::make_state(spec.model, spec.particles, threads, spec.bonds);
//   dem::RunOptions o = dem::run_options(spec, {});             // the study's schedule, in steps
//   MyObserver obs;
//   const dem::Summary sum = dem::run(spec.model, s, o, obs);   // sum.status, sum.message, ...
//
// The library never prints, exits or throws for numerical trouble: a NaN, a blow-up or a cancel ends
// the run cleanly and is reported in the Summary, with the last checkpoint the observer kept.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tdk/core/run.hpp"
#include "tdk/dem/model.hpp"
#include "tdk/dem/state.hpp"

namespace tdk::dem {

struct DemSpec;

/// The schedule of a run, in steps (exact integers; State::step counts from the start of the study,
/// so a state continued from a checkpoint keeps the same schedule), plus the options every run takes
/// (seed, threads, progress, cancel: tdk::RunOptions).
struct RunOptions : tdk::RunOptions {
  long end_step = 0;              ///< run until State::step == end_step (a state already there takes no step)
  long record_every = 1000;       ///< a record at every multiple of it (step 0 included) and at end_step; >= 1
  long frame_every = 0;           ///< a frame at every multiple of it and at end_step; 0: at step 0 and end_step only
  long checkpoint_every = 0;      ///< a checkpoint at every multiple of it; 0: none on the way
  bool checkpoint_at_end = true;  ///< a checkpoint at end_step and when cancelled
  long poll_every = 2000;         ///< steps between cancellation checks and progress reports (at most); >= 1
  /// Blow-up: the run stops when a particle moves more than this fraction of its radius in one step
  /// (|v| dt > f r). Hertz overlaps are about 1 % of the radius; at half the radius per step no contact
  /// is resolved any more. Infinity: off.
  double blowup_step_fraction = 0.5;
};

/// The schedule of a DEM study: end_step = duration / dt, intervals converted to steps (at least 1),
/// output_interval 0 -> frames at the start and the end only. `base` supplies threads, progress, cancel.
/// Precondition: the spec passed validate_dem_spec (finite, positive times; step counts <= 2^62).
RunOptions run_options(const DemSpec& spec, const tdk::RunOptions& base);

/// How a run ended.
enum class RunStatus : std::uint8_t {
  kCompleted,  ///< reached end_step
  kCancelled,  ///< the cancel flag was set; stopped at a step boundary (checkpointed if checkpoint_at_end)
  kNonFinite,  ///< a position or velocity became NaN or infinite; the state is the bad one
  kBlowUp,     ///< a particle moved more than blowup_step_fraction of its radius in one step
};
/// "completed", "cancelled", "failed-nonfinite", "failed-blowup".
const char* to_string(RunStatus s);

/// What a run returns (Ceres' Summary, for a simulation).
struct Summary {
  RunStatus status = RunStatus::kCompleted;
  std::string message;                            ///< one sentence: what happened, where, and the last checkpoint
  long first_step = 0;                            ///< State::step when the run began
  long last_step = 0;                             ///< State::step when it ended
  double simulated_s = 0.0;                       ///< last_step * dt (s), the time of the final state
  double wall_s = 0.0;                            ///< wall time of the run (s)
  long records = 0, frames = 0, checkpoints = 0;  ///< events handed to the observer
  long last_checkpoint_step = -1;                 ///< State::step of the last checkpoint the observer kept (-1: none)
  std::string last_checkpoint;                    ///< the name the observer gave it (a path), empty if none
  std::vector<std::string> warnings;              ///< numerical trouble that did not stop the run

  long steps() const { return last_step - first_step; }  ///< steps taken by this run
  bool ok() const { return status == RunStatus::kCompleted; }
  /// One line: "completed: 1000 steps to t = 0.01 s (0.35 s wall), 1 checkpoint".
  std::string brief() const;
};

/// Receives what the run schedules. Each call sees the state at a step boundary (forces, wall
/// loads and contact history consistent with the positions); none may change it.
class Observer {
 public:
  virtual ~Observer() = default;
  /// A time-series row is due (step 0, every record_every, the end).
  virtual void record(const Model& /*model*/, const State& /*s*/) {}
  /// A frame (particle positions for visualisation) is due.
  virtual void frame(const Model& /*model*/, const State& /*s*/) {}
  /// A checkpoint is due: keep the state (save_checkpoint, encode_checkpoint) and return its name
  /// for the Summary (a path), or an empty string when it was not kept. Called after the record and
  /// frame of the same step, so everything up to this step has been handed over.
  virtual std::string checkpoint(const Model& /*model*/, const State& /*s*/) { return {}; }
};

/// Runs `s` from its step to o.end_step with velocity Verlet (engine.hpp), handing records, frames
/// and checkpoints to `obs` on o's schedule. The same model, state and options give the same bits at
/// any thread count and however the run is split by checkpoints (advance() is step-exact).
/// Preconditions: `s` made by make_state or load_checkpoint for `model`; o.record_every >= 1.
Summary run(const Model& model, State& s, const RunOptions& o, Observer& obs);

}  // namespace tdk::dem

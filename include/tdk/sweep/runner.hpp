#pragma once
// Running a plan's runs: each in its own child process of the `tdk` command, several at a time on
// this machine, or across MPI ranks. Each run writes into `<out>/runs/<id>.partial/`, which is
// renamed to `<out>/runs/<id>/` with its `sweep_run.json` once the run has ended, so a folder
// without the suffix is always a complete run. The sweep never stops for a failed run: the failure
// is recorded (exit code, message) and the next run starts.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tdk/core/run.hpp"
#include "tdk/core/table.hpp"
#include "tdk/sweep/plan.hpp"

namespace tdk::sweep {

/// How each run's process is started.
struct LaunchOptions {
  std::filesystem::path executable;  ///< the `tdk` command
  int workers = 1;                   ///< runs at once on this machine (`-j`)
  /// A flag of the verb that continues from a checkpoint (e.g. "restart"), and the checkpoint file
  /// the verb leaves in its output folder (e.g. "checkpoint.bin"): an interrupted run whose partial
  /// folder holds one continues from it. Empty: every run starts afresh.
  std::string resume_flag, resume_file;
  bool retry_failed = false;  ///< rerun runs that ended failed (they are skipped otherwise)
};

/// How one run ended.
enum class RunState { kDone, kFailed, kPending };
const char* to_string(RunState s);

struct RunRecord {
  std::string id;
  int index = 0;
  RunState state = RunState::kPending;
  int exit_code = 0;    ///< the child's exit code (−signal when it was killed)
  std::string message;  ///< failure reason: the child's last stderr line, "timed out after …", …
  double wall_s = 0;
  int attempts = 0;
  std::filesystem::path dir;  ///< the run's folder (final or partial)
};

/// The sweep's own summary.
struct SweepSummary {
  Summary summary;  ///< converged: every run done; not converged: some failed; cancelled
  int total = 0, done = 0, failed = 0, pending = 0;
  int started = 0;         ///< runs started by this invocation (finished ones are skipped)
  double runs_wall_s = 0;  ///< sum of the runs' wall times, s
  std::vector<RunRecord> runs;
};

/// The folder of a run inside the sweep's output folder.
std::filesystem::path run_dir(const std::filesystem::path& out, const std::string& id);

/// Claims `out` for this plan: writes `out/sweep.json` (plan file, runs and their identities), or
/// throws InputError naming the plan key when another plan already writes there.
void claim_output(const std::filesystem::path& out, const Plan& plan, const std::vector<RunSpec>& runs);

/// The state of every run as the folders say (done, failed, pending), without running anything.
SweepSummary status(const std::filesystem::path& out, const std::vector<RunSpec>& runs);

/// The child command of one run.
std::vector<std::string> command_line(const Plan& plan, const RunSpec& run, const LaunchOptions& launch,
                                      const std::filesystem::path& dir);

/// Runs every pending run on this machine, `launch.workers` at a time, longest expected first.
/// Cancellation (opt.cancel) interrupts the running children (SIGINT: a DEM run keeps its
/// checkpoint), waits for them and returns status kCancelled; their runs stay pending.
SweepSummary run_local(const Plan& plan, const std::vector<RunSpec>& runs, const std::filesystem::path& out,
                       const LaunchOptions& launch, const RunOptions& opt);

/// True when tdk was built with MPI (TDK_WITH_MPI).
bool mpi_available();
/// Runs every pending run across the MPI ranks of MPI_COMM_WORLD: rank 0 hands out runs one at a
/// time (longest expected first) and runs its own share; every rank runs one child at a time. Every
/// rank calls it; rank 0 returns the summary (the others return theirs, with their runs only).
/// Throws RuntimeError when tdk was built without MPI.
SweepSummary run_mpi(const Plan& plan, const std::vector<RunSpec>& runs, const std::filesystem::path& out,
                     const LaunchOptions& launch, const RunOptions& opt);
/// This process's MPI rank (0 without MPI).
int mpi_rank();

/// The results table of a sweep: run, std order, replicate, identity, state, exit code, each factor
/// (coded and actual, the unit in the header), each response (the unit in the header) and the
/// failure message. A response path missing from a done run's summary is an InputError naming the
/// plan key `response[i].path`, when it is missing from every done run; otherwise that run's cell is
/// empty and its message says so.
struct Collected {
  Table table;
  std::vector<int> done_rows;  ///< rows of `table` whose run is done and has every response
  int missing = 0;             ///< done runs missing some response
};
Collected collect(const Plan& plan, const std::vector<RunSpec>& runs, const std::filesystem::path& out);

}  // namespace tdk::sweep

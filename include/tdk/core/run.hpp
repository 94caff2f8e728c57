#pragma once
// What every run takes (RunOptions) and returns besides its result (Summary).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace tdk {

/// Progress callback: `fraction` in [0, 1], `message` a short status ("t = 0.12 s"). Called from
/// the thread that runs the study; cheap, may be empty.
using ProgressFn = std::function<void(double fraction, std::string_view message)>;

/// Options shared by every run: seed, threads, progress and cancellation.
struct RunOptions {
  std::uint64_t seed = 1;                     ///< seed of every random stream in the run
  int threads = 1;                            ///< worker threads (results are identical at any count)
  ProgressFn progress;                        ///< may be empty
  const std::atomic<bool>* cancel = nullptr;  ///< set to true to ask a long run to stop cleanly

  bool cancelled() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
  void report(double fraction, std::string_view message) const {
    if (progress) progress(fraction, message);
  }
};

/// How a solver or simulation ended.
enum class Status { kConverged, kNotConverged, kFailed, kCancelled };

const char* to_string(Status s);

/// Returned by every solver or simulation, beside its result (Ceres' Summary, in small).
struct Summary {
  Status status = Status::kConverged;
  std::string message;
  long iterations = 0;
  double wall_s = 0.0;                ///< wall time of the run, s
  std::vector<std::string> warnings;  ///< numerical trouble, counted and described

  bool ok() const { return status == Status::kConverged; }
  void warn(std::string w) { warnings.push_back(std::move(w)); }
  /// One line: "converged in 12 iterations (0.003 s), 1 warning".
  std::string brief() const;
};

}  // namespace tdk

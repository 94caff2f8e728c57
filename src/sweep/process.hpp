#pragma once
// Private: child processes of the sweep, started with posix_spawn (an argument vector, never a
// shell), their stdout and stderr sent to files, each with an optional time limit.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

namespace tdk::sweep::detail {

struct Child {
  int tag = 0;  ///< the caller's name for it (a run index)
  pid_t pid = -1;
  std::chrono::steady_clock::time_point start;
  double timeout_s = 0;
  bool interrupted = false;  ///< the sweep sent SIGINT (cancel) or SIGTERM (time limit)
  bool timed_out = false;
};

struct Ended {
  int tag = 0;
  int exit_code = 0;  ///< the exit status, or −signal when a signal ended it
  bool timed_out = false;
  bool interrupted = false;
  double wall_s = 0;
};

/// The children of one process.
class Pool {
 public:
  /// Starts `argv` with stdout and stderr to the two files (created or truncated). Throws
  /// RuntimeError naming the program and the OS reason when it cannot start.
  void start(int tag, const std::vector<std::string>& argv, const std::filesystem::path& out,
             const std::filesystem::path& err, double timeout_s);
  /// Waits up to `wait_ms` for a child to end (enforcing time limits meanwhile).
  std::optional<Ended> wait_any(int wait_ms);
  /// Sends `sig` to every child still running.
  void signal_all(int sig);
  std::size_t running() const { return children_.size(); }

 private:
  std::vector<Child> children_;
};

/// The last non-empty line of a text file (at most 400 characters), for failure messages.
std::string last_line(const std::filesystem::path& file);

}  // namespace tdk::sweep::detail

#include "process.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include "tdk/core/error.hpp"

extern char** environ;

namespace tdk::sweep::detail {

void Pool::start(int tag, const std::vector<std::string>& argv, const std::filesystem::path& out,
                 const std::filesystem::path& err, double timeout_s) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // The child starts with default signal handling: the sweep's own SIGINT handler is not inherited,
  // and a Ctrl-C at the terminal reaches the children through the sweep, which decides.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGINT);
  sigaddset(&def, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &def);
  // Its own process group, so a terminal's Ctrl-C reaches only the sweep, which forwards it.
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv.front().c_str(), &fa, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw RuntimeError(fmt::format("cannot start {}: {}", argv.front(), std::strerror(rc)));
  children_.push_back(Child{tag, pid, std::chrono::steady_clock::now(), timeout_s});
}

std::optional<Ended> Pool::wait_any(int wait_ms) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(wait_ms);
  for (;;) {
    const auto now = std::chrono::steady_clock::now();
    for (auto it = children_.begin(); it != children_.end(); ++it) {
      int status = 0;
      const pid_t r = waitpid(it->pid, &status, WNOHANG);
      if (r == it->pid) {
        Ended e;
        e.tag = it->tag;
        e.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : (WIFSIGNALED(status) ? -WTERMSIG(status) : -1);
        e.timed_out = it->timed_out;
        e.interrupted = it->interrupted;
        e.wall_s = std::chrono::duration<double>(now - it->start).count();
        children_.erase(it);
        return e;
      }
      // A child past its limit gets SIGTERM (a DEM run checkpoints and stops), then SIGKILL 10 s later.
      const double age = std::chrono::duration<double>(now - it->start).count();
      if (it->timeout_s > 0 && age > it->timeout_s && !it->timed_out) {
        it->timed_out = true;
        kill(-it->pid, SIGTERM);
      } else if (it->timeout_s > 0 && age > it->timeout_s + 10.0) {
        kill(-it->pid, SIGKILL);
      }
    }
    if (children_.empty() || std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

void Pool::signal_all(int sig) {
  for (auto& c : children_) {
    c.interrupted = true;
    kill(-c.pid, sig);  // the child's whole process group (a wrapper script and what it started)
  }
}

std::string last_line(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    const auto a = line.find_first_not_of(" \t\r");
    if (a != std::string::npos) last = line.substr(a);
  }
  if (last.size() > 400) last = last.substr(0, 400) + "…";
  return last;
}

}  // namespace tdk::sweep::detail

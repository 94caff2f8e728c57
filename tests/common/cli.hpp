#pragma once
// The one way tests run the built `tdk` (TDK_CLI_PATH): posix_spawn with an argument vector, never
// a shell, stdout and stderr captured apart, stdin from /dev/null. A command line may be given as
// one string, split on blanks with '...' and "..." quoting (no expansion of any kind), so that
// `run_tdk("doe plan --low '[5,45,80]' -q")` reads as it would be typed.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/paths.hpp"

extern "C" char** environ;  // NOLINT: POSIX, for posix_spawn

namespace tdk::test {

struct CliRun {
  int rc = -1;  ///< exit status; -1 when it could not start or was killed by a signal
  std::string out, err;
};

/// Splits a command line on blanks; '...' and "..." group words (the quotes are removed).
inline std::vector<std::string> split_args(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool in_word = false;
  char quote = 0;
  for (char c : line) {
    if (quote) {
      if (c == quote)
        quote = 0;
      else
        cur += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_word = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) out.push_back(cur), cur.clear(), in_word = false;
    } else {
      cur += c;
      in_word = true;
    }
  }
  if (in_word) out.push_back(cur);
  return out;
}

inline std::string read_all(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A fresh, empty folder under the temporary directory, unique to this process and `name`.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("tdk_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// Runs `program args...` in `cwd` (when given) and waits for it.
inline CliRun run_program(const std::string& program, const std::vector<std::string>& args,
                          const std::filesystem::path& cwd = {}) {
  static int counter = 0;
  const auto base = std::filesystem::temp_directory_path() /
                    ("tdk_cli_" + std::to_string(::getpid()) + "_" + std::to_string(++counter));
  const std::string out_file = base.string() + ".out", err_file = base.string() + ".err";
  std::vector<std::string> argv = {program};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> av;
  for (auto& a : argv) av.push_back(a.data());
  av.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
  CliRun r;
  pid_t pid = 0;
  const int e = ::posix_spawnp(&pid, av[0], &fa, nullptr, av.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (e == 0) {
    int st = 0;
    while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
    }
    r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  r.out = read_all(out_file);
  r.err = read_all(err_file);
  std::filesystem::remove(out_file);
  std::filesystem::remove(err_file);
  return r;
}

/// Runs the built `tdk` with `args`.
inline CliRun run_tdk(const std::vector<std::string>& args, const std::filesystem::path& cwd = {}) {
  return run_program(TDK_CLI_PATH, args, cwd);
}
/// The same, the arguments as one command line (see split_args).
inline CliRun run_tdk(const std::string& line, const std::filesystem::path& cwd = {}) {
  return run_tdk(split_args(line), cwd);
}

}  // namespace tdk::test

#pragma once
// Errors: user-input problems (InputError, exit 2), runtime failures (RuntimeError, exit 1),
// and TDK_ASSERT for programming bugs (active in debug builds only).
#include <cassert>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tdk {

/// One problem found in user input. `file`, `line`, `column` locate it (line/column 0 = unknown);
/// `key` is the dotted study-file key or a CSV "row N, column X"; `hint` says what would fix it.
struct Problem {
  std::string file;
  int line = 0;
  int column = 0;
  std::string key;
  std::string message;
  std::string hint;
  /// "file:line:column: key: message (hint: ...)"; a field longer than 2000 characters (a huge
  /// value echoed back) is shortened to its start and end.
  std::string str() const;
};

/// Bad user input: every problem found, reported at once. The CLI maps it to exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Problem> problems);
  explicit InputError(Problem problem);
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  std::vector<Problem> problems_;
};

/// A failure at run time that is not the user's input (I/O, numerical breakdown). Exit code 1.
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The run was cancelled (SIGINT). Exit code 130.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("interrupted") {}
};

/// Throws RuntimeError "out of memory while building <what>".
[[noreturn]] void throw_out_of_memory(std::string_view what);

/// Runs `f()`; a std::bad_alloc inside becomes a RuntimeError naming `what` was being built
/// ("the model matrix of Y (1000000 × 10)"), so that the user learns which input was too large.
template <class F>
decltype(auto) building(std::string_view what, F&& f) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    throw_out_of_memory(what);
  }
}

/// `s` for a message: at most `max_chars` bytes, longer text shortened to its start, "…" and the
/// count of characters left out (a 10 MB value is not echoed whole). Never splits a UTF-8 character.
std::string excerpt(std::string_view s, std::size_t max_chars = 80);

}  // namespace tdk

#ifdef NDEBUG
#define TDK_ASSERT(cond) ((void)0)
#else
#define TDK_ASSERT(cond) assert(cond)
#endif

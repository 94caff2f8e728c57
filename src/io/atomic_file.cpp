#include "tdk/io/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tdk/core/error.hpp"

namespace tdk::io {

namespace {
// The operating system's reason for the last failure, taken before anything else can change errno.
std::string os_reason(int err) { return err ? std::strerror(err) : "unknown reason"; }

InputError unreadable(const std::filesystem::path& path, std::string message, std::string hint) {
  return InputError(Problem{path.string(), 0, 0, "", std::move(message), std::move(hint)});
}
}  // namespace

std::string byte_text(double bytes) {
  if (bytes < 1024.0) return fmt::format("{:.0f} bytes", bytes);
  if (bytes < 1024.0 * 1024.0) return fmt::format("{:.1f} KiB", bytes / 1024.0);
  if (bytes < 1024.0 * 1024.0 * 1024.0) return fmt::format("{:.1f} MiB", bytes / (1024.0 * 1024.0));
  return fmt::format("{:.1f} GiB", bytes / (1024.0 * 1024.0 * 1024.0));
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec)
      throw RuntimeError(fmt::format("cannot write {}: cannot create the folder {}: {}", path.string(),
                                     path.parent_path().string(), ec.message()));
  }
  const fs::path tmp = path.string() + fmt::format(".tmp{}.{}", static_cast<long>(::getpid()), counter++);
  // POSIX calls, so that each failure's errno is read before anything else can overwrite it.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw RuntimeError(fmt::format("cannot write {}: {}", path.string(), os_reason(errno)));
  const char* p = content.data();
  std::size_t left = content.size();
  int err = 0;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    throw RuntimeError(fmt::format("cannot write {}: {}", path.string(), os_reason(err)));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    ::unlink(tmp.c_str());
    throw RuntimeError(fmt::format("cannot write {}: renaming the finished file into place failed: {}", path.string(),
                                   os_reason(err)));
  }
}

void check_readable_file(const std::filesystem::path& path, std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    throw unreadable(path, fmt::format("cannot open file: {}", os_reason(err)), "check the path");
  }
  if (S_ISDIR(st.st_mode)) throw unreadable(path, "is a folder, not a file", "give the path of a file in it");
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode))
    throw unreadable(path, "is not a regular file (a device or socket)", "give the path of a file");
  if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw unreadable(path,
                     fmt::format("is {}, more than the {} this kind of file may have",
                                 byte_text(static_cast<double>(st.st_size)), byte_text(static_cast<double>(max_bytes))),
                     "check that this is the right file");
}

std::string read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  check_readable_file(path, max_bytes);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw unreadable(path, fmt::format("cannot open file: {}", os_reason(err)), "check the path");
  }
  // Read in chunks up to the limit (a pipe has no size to check in advance; a file may grow).
  std::string out;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) out.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw unreadable(path, fmt::format("cannot read file: {}", os_reason(err)), "");
    }
    if (n == 0) break;
    if (out.size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      throw unreadable(
          path,
          fmt::format("is more than the {} this kind of file may have", byte_text(static_cast<double>(max_bytes))),
          "check that this is the right file");
    }
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

}  // namespace tdk::io

#pragma once
// Atomic writes: content goes to a temporary file beside the target and is renamed over it when
// complete, so an interrupted run never leaves a half-written result.
#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>

namespace tdk::io {

/// Writes `content` to `path` atomically (temporary name, fsync-free rename). Creates parent
/// folders. Throws tdk::RuntimeError naming `path` (never the temporary name) and the operating
/// system's reason on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file of at most `max_bytes`; throws tdk::InputError naming the file when it cannot
/// be read, is a folder or a device, or is larger than `max_bytes`. A pipe (`<(cmd)`) is read up to
/// the limit.
std::string read_file(const std::filesystem::path& path,
                      std::size_t max_bytes = std::numeric_limits<std::size_t>::max());

/// Checks that `path` names something `read_file` may read (a regular file or a pipe, at most
/// `max_bytes` when its size is known); throws the same InputError read_file would.
void check_readable_file(const std::filesystem::path& path,
                         std::size_t max_bytes = std::numeric_limits<std::size_t>::max());

/// "12.0 MiB": a byte count for messages.
std::string byte_text(double bytes);

}  // namespace tdk::io

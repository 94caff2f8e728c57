// parallel_chunks() on oneTBB task arenas, one per thread count, created on first use.
#include "tdk/core/parallel.hpp"

#include <array>
#include <memory>
#include <mutex>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

namespace tdk::core {
namespace {

constexpr int kMaxArena = 64;

tbb::task_arena& arena(int threads) {
  static std::array<std::unique_ptr<tbb::task_arena>, kMaxArena + 1> arenas;
  static std::mutex m;
  const std::lock_guard<std::mutex> lock(m);
  auto& a = arenas[static_cast<std::size_t>(threads)];
  if (!a) a = std::make_unique<tbb::task_arena>(threads);
  return *a;
}

}  // namespace

void parallel_chunks(std::size_t n, int threads, const std::function<void(std::size_t)>& body) {
  if (threads <= 1 || n <= 1) {
    for (std::size_t k = 0; k < n; ++k) body(k);
    return;
  }
  const int t = threads < kMaxArena ? threads : kMaxArena;
  arena(t).execute([&] {
    // One task per chunk (grain 1, simple partitioner): a chunk is the unit a helper can take over.
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t k = r.begin(); k < r.end(); ++k) body(k);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace tdk::core

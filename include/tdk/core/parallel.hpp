#pragma once
// A parallel loop over chunks that does not wait for threads to arrive: the calling thread and up to
// `threads` - 1 helpers take chunks one at a time (oneTBB's work stealing), and the call returns when
// every chunk is done. On a machine with more runnable threads than cores this degrades to the
// caller doing the work alone, where a fork-join barrier waits a scheduler time slice for each
// descheduled thread (docs/dem.md, "Two threads"). Chunks must write disjoint data; which thread runs
// a chunk never changes a result.
#include <cstddef>
#include <functional>

namespace tdk::core {

/// Runs body(k) for every k in [0, n) on up to `threads` threads (the caller is one). threads <= 1
/// or n <= 1: in order on the caller. `body` must not throw.
void parallel_chunks(std::size_t n, int threads, const std::function<void(std::size_t)>& body);

}  // namespace tdk::core

// Internal: a fixed-partition parallel loop for the solver and the exact
// error. Work is split into blocks whose boundaries depend only on the
// problem size (never on the thread count), and every reduction is summed
// block by block in block order, so results are bit-identical for any number
// of threads.
#ifndef CSRBF_FORMAT_PARALLEL_BLOCKS_H_
#define CSRBF_FORMAT_PARALLEL_BLOCKS_H_

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

#include "format/parallel.h"

namespace csrbf {

// Rows per block of a reduction. Fixed: it defines the summation order.
inline constexpr size_t kSolveBlockRows = 2048;

inline size_t SolveBlockCount(size_t n) { return (n + kSolveBlockRows - 1) / kSolveBlockRows; }

// Threads worth starting for n rows: 0 = hardware concurrency; never more
// than one per 8,192 rows (starting a thread costs tens of microseconds).
inline int EffectiveThreads(int requested, size_t n) {
  int t = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  t = std::clamp(t, 1, 16);
  const size_t useful = n / 8192 + 1;
  return static_cast<int>(std::min<size_t>(static_cast<size_t>(t), useful));
}

// Calls fn(part, block_begin, block_end) for part = 0 .. threads-1 over
// [0, blocks) split into `threads` contiguous ranges (some may be empty); the
// calling thread takes part 0.
// (format/parallel.h: a thread that cannot start leaves its range to the
// calling thread, and exceptions come back to the caller.)
template <typename Fn>
void ParallelBlocks(size_t blocks, int threads, Fn&& fn) {
  const size_t t = static_cast<size_t>(std::max(threads, 1));
  RunParts(static_cast<int>(t), [&](int part) {
    const size_t k = static_cast<size_t>(part);
    fn(k, blocks * k / t, blocks * (k + 1) / t);
  });
}

}  // namespace csrbf

#endif  // CSRBF_FORMAT_PARALLEL_BLOCKS_H_

// Deterministic parallel loops over fixed blocks: the block boundaries do not depend on the number
// of threads, and per-block partial results are combined in block order by the caller, so results
// are bit-identical whatever the thread count.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace cslens::analysis {

// Threads used by analysis loops: hardware concurrency, at most 8, at least 1.
inline int analysis_threads() {
  unsigned h = std::thread::hardware_concurrency();
  return static_cast<int>(std::clamp(h, 1u, 8u));
}

// Calls fn(block_index, begin, end) for blocks [b*block, min(n, (b+1)*block)) on worker threads.
template <class Fn>
void parallel_blocks(size_t n, size_t block, Fn&& fn) {
  const size_t nb = (n + block - 1) / block;
  const int nt = static_cast<int>(std::min<size_t>(nb, static_cast<size_t>(analysis_threads())));
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t b; (b = next.fetch_add(1)) < nb;) fn(b, b * block, std::min(n, (b + 1) * block));
  };
  if (nt <= 1) {
    work();
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
}

inline size_t n_blocks(size_t n, size_t block) { return (n + block - 1) / block; }

}  // namespace cslens::analysis

// Internal to the panel methods (lib/src/hydro): a loop over [0, n) split into contiguous
// chunks, one per thread. Each index is computed by one thread alone, so the result does not
// depend on the number of threads.
#pragma once

#include <algorithm>
#include <cstdint>
#include <thread>
#include <vector>

namespace dissel::detail {

// Runs body(begin, end) over [0, n) split into contiguous chunks, one per thread.
template <typename Body>
inline void parallel_for(int n, int threads, const Body& body) {
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, std::max(1, n / 64));
  if (threads <= 1) {
    body(0, n);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    const int begin = int(std::int64_t(n) * t / threads), end = int(std::int64_t(n) * (t + 1) / threads);
    pool.emplace_back([&body, begin, end] { body(begin, end); });
  }
  for (auto& th : pool) th.join();
}

}  // namespace dissel::detail

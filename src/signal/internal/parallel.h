// A minimal parallel-for over [0, n) in contiguous blocks, one per thread (no pool: the callers
// run a handful of passes over long records, where thread start-up is negligible).
#pragma once
#include <cstddef>
#include <thread>
#include <vector>

namespace roughvib::signal::internal {

// Calls body(begin, end, block) for `threads` contiguous blocks; block 0 runs on the caller.
template <typename Body>
void ParallelBlocks(std::size_t n, int threads, Body&& body) {
  if (threads <= 1 || n < 2) {
    body(std::size_t{0}, n, 0);
    return;
  }
  std::vector<std::thread> pool;
  const std::size_t T = static_cast<std::size_t>(threads);
  for (std::size_t t = 1; t < T; ++t) {
    pool.emplace_back([&, t] { body(n * t / T, n * (t + 1) / T, static_cast<int>(t)); });
  }
  body(std::size_t{0}, n / T, 0);
  for (auto& th : pool) th.join();
}

}  // namespace roughvib::signal::internal

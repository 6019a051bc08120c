// Work on several threads, one rule everywhere: how many threads, how indices are dealt, how
// errors come back. Results never depend on the thread count: each index writes its own slot.
#pragma once
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace roughvib {

// `requested` threads, or the hardware's when absent (at least 1). Throws roughvib::Error for a
// requested count below 1.
int ThreadCount(std::optional<int> requested);

// Calls fn(i) once for every i in [0, n) on up to `threads` threads (the caller is one of them),
// each thread taking the next unclaimed index. If calls throw, the exception of the lowest
// failing index is rethrown once all threads have stopped; after a failure at index e no index
// above e is started (those below still run, so the error reported is the same whatever the
// scheduling). `done(k)`, if given, is called after each successful call with the count so far
// (from any thread; it must be thread-safe).
template <typename Fn, typename Done>
void ParallelFor(std::size_t n, int threads, Fn&& fn, Done&& done) {
  const std::size_t t =
      std::min<std::size_t>(n, static_cast<std::size_t>(threads < 1 ? 1 : threads));
  std::atomic<std::size_t> next{0}, finished{0};
  std::atomic<std::size_t> first_error{n};
  std::mutex mu;
  std::vector<std::exception_ptr> errors(n);
  auto work = [&] {
    for (std::size_t i; (i = next++) < n;) {
      if (i > first_error.load()) continue;
      try {
        fn(i);
      } catch (...) {
        errors[i] = std::current_exception();
        std::size_t e = first_error.load();
        while (i < e && !first_error.compare_exchange_weak(e, i)) {
        }
        continue;
      }
      done(++finished);
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < t; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (first_error.load() < n) std::rethrow_exception(errors[first_error.load()]);
}

template <typename Fn>
void ParallelFor(std::size_t n, int threads, Fn&& fn) {
  ParallelFor(n, threads, std::forward<Fn>(fn), [](std::size_t) {});
}

// Calls body(begin, end, block) for `threads` contiguous blocks of [0, n), block 0 on the caller
// (for a few long passes over a record, where starting threads costs nothing beside the work).
template <typename Body>
void ParallelBlocks(std::size_t n, int threads, Body&& body) {
  if (threads <= 1 || n < 2) {
    body(std::size_t{0}, n, 0);
    return;
  }
  std::vector<std::thread> pool;
  const std::size_t T = static_cast<std::size_t>(threads);
  for (std::size_t k = 1; k < T; ++k)
    pool.emplace_back([&, k] { body(n * k / T, n * (k + 1) / T, static_cast<int>(k)); });
  body(std::size_t{0}, n / T, 0);
  for (auto& th : pool) th.join();
}

}  // namespace roughvib

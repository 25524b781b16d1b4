/// \file Parallel.cpp
/// parallelFor (Parallel.h).

#include "Parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace viren::coverage {

unsigned threadCount(int requested) {
  if (requested > 0) return static_cast<unsigned>(requested);
  return std::max(1U, std::min(2U, std::thread::hardware_concurrency()));
}

void parallelFor(std::size_t count, unsigned threads, const Progress::Range& progress,
                 const std::function<void(std::size_t index, unsigned thread)>& body) {
  threads = std::max(
      1U, std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(count, 1))));
  std::atomic<std::size_t> next{0}, done{0};
  std::vector<std::exception_ptr> errors(threads);
  auto work = [&](unsigned tid) {
    try {
      for (std::size_t i = next++; i < count; i = next++) {
        if (progress.isCanceled()) return;
        body(i, tid);
        const std::size_t n = ++done;
        if (tid == 0) progress.setFraction(static_cast<double>(n) / static_cast<double>(count));
      }
    } catch (...) {
      errors[tid] = std::current_exception();
      next = count;  // the others stop too
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  progress.throwIfCanceled();
  progress.setFraction(1);
}

}  // namespace viren::coverage

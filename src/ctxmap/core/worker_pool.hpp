#pragma once
// A bounded pool for work that waits on something other than the CPU (network requests): `threads`
// threads take the indices 0..count-1 in order, one job per index, each index exactly once. A job
// that throws hands its exception to `on_error` with its index; nothing escapes a thread, so one
// bad job can neither terminate the process nor stop the others.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace ctxmap::core {

using PoolJob = std::function<void(std::size_t index)>;
using PoolErrorHandler = std::function<void(std::size_t index, std::exception_ptr error)>;

// Returns when every job has run. At most min(threads, count) jobs run at the same time (at least
// one thread when count > 0). `on_error` may run on several threads at once; if it throws too, that
// exception is dropped.
inline void run_bounded(std::size_t count, int threads, const PoolJob& job,
                        const PoolErrorHandler& on_error = {}) {
  if (count == 0) return;
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t k; (k = next++) < count;) {
      try {
        job(k);
      } catch (...) {
        try {
          if (on_error) on_error(k, std::current_exception());
        } catch (...) {
        }
      }
    }
  };
  const std::size_t n =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), count);
  std::vector<std::thread> pool;
  pool.reserve(n);
  for (std::size_t t = 0; t < n; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

}  // namespace ctxmap::core

#include "hopslope/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace hopslope {

int hardware_jobs() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

namespace detail {

void parallel_for_impl(std::size_t count, int jobs, void (*call)(void*, std::size_t), void* task) {
  if (count == 0) return;
  const std::size_t n_threads = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, jobs)), count);
  if (n_threads <= 1) {  // on the caller's thread, in order: no thread, no allocation
    for (std::size_t i = 0; i < count; ++i) call(task, i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::exception_ptr error;
  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        call(task, i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next.store(count);  // hand out nothing more
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(n_threads - 1);
  for (std::size_t t = 1; t < n_threads; ++t) {
    try {
      threads.emplace_back(worker);
    } catch (const std::system_error&) {
      break;  // no more threads: those running (and this one) share the rest
    }
  }
  worker();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace detail
}  // namespace hopslope

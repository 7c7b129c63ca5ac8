#include "hopslope/batch.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

namespace hopslope {

int default_jobs() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

std::vector<RunResult> run_many(const std::vector<RunRequest>& requests, int jobs, bool progress,
                                const std::atomic<int>* stop, const EngineSet* engines) {
  std::vector<RunResult> results(requests.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex mu;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= requests.size()) return;
      try {
        RunOptions opts;
        opts.record_trajectory = requests[i].record_trajectory;
        opts.stop = stop;
        opts.engines = engines;
        results[i] = run_scenario(requests[i].scenario, requests[i].engine, opts);
        const std::size_t k = done.fetch_add(1) + 1;
        if (progress) {
          const std::lock_guard<std::mutex> lock(mu);
          std::fprintf(stderr, "[%zu/%zu] %-8s %-24s %6.2f s wall%s%s\n", k, requests.size(),
                       requests[i].engine.c_str(), requests[i].label.c_str(), results[i].wall_s,
                       results[i].status == RunStatus::ok ? "" : ", ",
                       results[i].status == RunStatus::ok ? "" : to_string(results[i].status));
        }
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next.store(requests.size());
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(requests.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace hopslope

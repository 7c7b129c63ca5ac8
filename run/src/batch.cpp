#include "hopslope/batch.hpp"

#include <cstdio>
#include <mutex>

#include "hopslope/thread_pool.hpp"

namespace hopslope {

int default_jobs() { return hardware_jobs(); }

std::vector<RunResult> run_many(const std::vector<RunRequest>& requests, int jobs, bool progress,
                                const std::atomic<int>* stop, const EngineSet* engines, const ControllerSet* controllers,
                                const RunHooks* hooks) {
  std::vector<RunResult> results(requests.size());
  std::size_t done = 0;
  std::mutex mu;  // the progress lines
  // Each run writes its own slot: the results do not depend on `jobs`. The first error
  // (bad input, out of memory) stops the pool and is rethrown (thread_pool.hpp).
  parallel_for(requests.size(), jobs, [&](std::size_t i) {
    RunOptions opts;
    opts.record_trajectory = requests[i].record_trajectory;
    opts.stop = stop;
    opts.engines = engines;
    opts.controllers = controllers;
    if (hooks != nullptr && hooks->skip(i, requests[i], results[i])) {
      // given by the hooks (an isolated run that crashed its worker before)
    } else {
      if (hooks != nullptr) hooks->begin(i, requests[i]);
      results[i] = run_scenario(requests[i].scenario, requests[i].engine, opts);
      if (hooks != nullptr) hooks->end(i);
    }
    if (progress) {
      const std::lock_guard<std::mutex> lock(mu);
      std::fprintf(stderr, "[%zu/%zu] %-8s %-24s %6.2f s wall%s%s\n", ++done, requests.size(),
                   requests[i].engine.c_str(), requests[i].label.c_str(), results[i].wall_s,
                   results[i].status == RunStatus::ok ? "" : ", ",
                   results[i].status == RunStatus::ok ? "" : to_string(results[i].status));
    }
  });
  return results;
}

}  // namespace hopslope

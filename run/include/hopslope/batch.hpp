#pragma once
// Runs many independent scenarios on a few threads. Each run is independent and
// deterministic, so the results do not depend on the number of threads.
#include <atomic>
#include <string>
#include <vector>

#include "hopslope/runner.hpp"

namespace hopslope {

struct RunRequest {
  std::string label;
  std::string engine;
  Scenario scenario;
  bool record_trajectory = false;
};

// Per-run hooks of run_many, for a caller that supervises the runs from outside (an
// isolated compare, tools/include/hopslope/isolation.hpp): `skip` may give run i's result
// without running it; `begin` and `end` bracket each run made, on the thread making it.
struct RunRequest;
struct RunHooks {
  virtual ~RunHooks() = default;
  virtual bool skip(std::size_t i, const RunRequest& r, RunResult& out) const = 0;
  virtual void begin(std::size_t i, const RunRequest& r) const = 0;
  virtual void end(std::size_t i) const = 0;
};

// Prints one progress line per finished run to stderr when `progress` is true.
// A run that fails a health check is recorded with its status and the others go on;
// `stop` (SIGINT/SIGTERM) ends every run early with status interrupted. Rethrows the
// first error (bad input, out of memory) after all threads stop.
std::vector<RunResult> run_many(const std::vector<RunRequest>& requests, int jobs, bool progress,
                                const std::atomic<int>* stop = nullptr, const EngineSet* engines = nullptr,
                                const ControllerSet* controllers = nullptr, const RunHooks* hooks = nullptr);

int default_jobs();

}  // namespace hopslope

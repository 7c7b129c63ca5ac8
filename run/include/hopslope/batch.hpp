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

// Prints one progress line per finished run to stderr when `progress` is true.
// A run that fails a health check is recorded with its status and the others go on;
// `stop` (SIGINT/SIGTERM) ends every run early with status interrupted. Rethrows the
// first error (bad input, out of memory) after all threads stop.
std::vector<RunResult> run_many(const std::vector<RunRequest>& requests, int jobs, bool progress,
                                const std::atomic<int>* stop = nullptr, const EngineSet* engines = nullptr,
                                const ControllerSet* controllers = nullptr);

int default_jobs();

}  // namespace hopslope

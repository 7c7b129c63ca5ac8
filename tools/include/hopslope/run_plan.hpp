#pragma once
// The runs of one command, keyed by what they are instead of where they sit in a list:
// (engine, control mode, alpha0, variant). A command adds the runs it needs, runs the
// plan once (in parallel, through run_many) and reads each result back by its key, so
// adding a run never shifts another one's index. A key names one scenario: a key added
// twice must describe the same scenario, and is run once.
#include <atomic>
#include <compare>
#include <map>
#include <string>
#include <vector>

#include "hopslope/batch.hpp"
#include "hopslope/runner.hpp"

namespace hopslope {

struct RunKey {
  std::string engine;
  ControlMode mode = ControlMode::none;
  double tilt_deg = 0.0;
  std::string variant;  // "" = the command's scenario as given; else what differs ("mu_k", "(a)", ...)
  std::string controller = "paper";  // Scenario::controller
  friend auto operator<=>(const RunKey&, const RunKey&) = default;
  friend bool operator==(const RunKey&, const RunKey&) = default;
};

// "core both a0=0.006 mu_k": for messages.
std::string describe(const RunKey& key);

// Every parameter and engine setting of `sc` as text (key=value lines): two scenarios
// with the same fingerprint run the same way.
std::string scenario_fingerprint(const Scenario& sc);

class RunPlan {
 public:
  // Plans `sc` (validated) on key.engine under `key`. The key's mode and alpha0 must be
  // the scenario's. Adding a key that is planned already keeps one run (recording a
  // trajectory if either asked for one); throws std::logic_error if the two scenarios
  // differ, or if the key does not match the scenario.
  void add(const RunKey& key, const Scenario& sc, bool record_trajectory = false);
  bool has(const RunKey& key) const { return index_.contains(key); }
  std::size_t size() const { return requests_.size(); }

  // Every planned (engine, scenario), in the order first added.
  const std::vector<RunRequest>& requests() const { return requests_; }
  const std::vector<RunKey>& keys() const { return keys_; }

  // Runs every planned run once (run_many: `jobs` threads, a progress line per run).
  // Engines from `engines` (nullptr: the built-in ones).
  void run(int jobs, bool progress, const std::atomic<int>* stop, const EngineSet* engines = nullptr,
           const ControllerSet* controllers = nullptr, const RunHooks* hooks = nullptr);
  bool done() const { return results_.size() == requests_.size() && !requests_.empty(); }

  // The result of a planned run, after run(). Throws std::logic_error naming the key if
  // it was never planned (a command asking for a run it did not add).
  const RunResult& result(const RunKey& key) const;
  const std::vector<RunResult>& results() const { return results_; }

 private:
  std::vector<RunKey> keys_;
  std::vector<RunRequest> requests_;
  std::vector<std::string> fingerprints_;
  std::map<RunKey, std::size_t> index_;
  std::vector<RunResult> results_;
};

}  // namespace hopslope

#pragma once
// The benchmark cases, in one place: the Google Benchmark suite (bench/) and
// `hopslope bench` (tools/) both run these, so a case and its setup are written once.
// Nothing here times anything except time_best_of(); nothing depends on Google Benchmark.
//  - engine cases: every engine through the Engine interface and the runner's loop
//    (compensator, step, observe, contact, metrics, health), first flight or whole run,
//    compensator off or on;
//  - the core's fast paths: core_run() and CoreBatch;
//  - the dt accuracy study: speed against accuracy over the sample time.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hopslope/core_batch.hpp"
#include "hopslope/runner.hpp"

namespace hopslope::bench {

// Samples of the first flight only: slope30's 0.60 m drop touches down at about 0.348 s.
inline constexpr long long kFlightSteps = 60000;  // 0.3 s at 5 us

struct EngineCase {
  std::string engine;
  ControlMode control = ControlMode::none;
  bool flight_only = false;
  std::string name() const;  // "flight/none", "whole/both"
};
// For each engine: flight and whole run, each with control none and both.
std::vector<EngineCase> engine_cases(const std::vector<std::string>& engines);

// One engine case ready to run: engine, compensator, metrics and health monitor are
// built by the constructor, so that a timing covers run() only.
class EngineCaseRun {
 public:
  // base with c.control; the engine from `engines` (nullptr: the built-in ones).
  EngineCaseRun(const Scenario& base, const EngineCase& c, const EngineSet* engines = nullptr);
  // The runner's loop for the case's samples; returns the samples taken (fewer if the
  // robot fell, a health check failed or `stop` was raised).
  long long run(const std::atomic<int>* stop = nullptr);
  RunStatus status() const { return health_.status(); }
  const Scenario& scenario() const { return model_->scenario(); }

 private:
  ModelPtr model_;  // compiled once, for the engine, compensator, metrics and health monitor
  long long steps_;
  std::unique_ptr<Engine> engine_;
  Compensator comp_;
  MetricsAccumulator metrics_;
  HealthMonitor health_;
};

// The core's fast paths on slope30 (control none; bitwise core_step()'s results).
// From `start` (make_core_state of the model `m` was made from).
CoreState core_run_case(const CoreModel& m, const CoreState& start, long long steps);
// `lanes` hoppers of an alpha0 sweep (0.001 deg apart), ready for CoreBatch::run().
std::vector<CoreState> alpha0_sweep_states(Scenario sc, std::size_t lanes);
void load_states(CoreBatch& batch, const std::vector<CoreState>& states);

// A timing: samples taken and the wall time they took.
struct Timing {
  long long steps = 0;
  double wall_s = 0.0;
  double steps_per_s() const { return wall_s > 0.0 ? static_cast<double>(steps) / wall_s : 0.0; }
};
double seconds_since(std::chrono::steady_clock::time_point t0);

// ---- Speed against accuracy over dt. ----
struct AccuracyRow {
  std::string engine;
  double dt_s = 0.0;
  double steps_per_s = 0.0, rtf = 0.0;
  // Body position error every 1 ms: against the engine's own run at the finest dt, and
  // against core at the finest dt. NaN where nothing was compared.
  double err_self_rms_m = 0.0, err_self_max_m = 0.0, err_core_rms_m = 0.0, err_core_max_m = 0.0;
  double drift_m = 0.0;  // NaN for a run that did not end healthy
  bool fell = false;
  RunStatus status = RunStatus::ok;
  int compared = 0;      // 1 ms samples compared with the engine's own finest run
};
// Runs `base` on every engine at every dt (and core at the finest dt, the common
// reference, when core is built), recording the body every 1 ms. `on_run(engine, dt)` is
// called before each run (a progress line); may be empty. Rows per engine, dt ascending.
// Throws ParamError for a dt that `base` cannot take. Once `stop` is raised it returns
// the rows finished so far (the caller checks `stop`). Engines come from `engine_set`
// (nullptr: the built-in ones).
std::vector<AccuracyRow> accuracy_study(const std::vector<std::string>& engines, const Scenario& base,
                                        const std::vector<double>& dts_s,
                                        const std::function<void(const std::string&, double)>& on_run,
                                        const std::atomic<int>* stop, const EngineSet* engine_set = nullptr);

// This machine, as key/value pairs (cpu, logical_cpus, kernel, machine, compiler, SIMD).
std::vector<std::pair<std::string, std::string>> machine_info();

}  // namespace hopslope::bench

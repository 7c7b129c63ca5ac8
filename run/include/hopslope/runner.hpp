#pragma once
// One run: an engine, a controller (controller.hpp; the paper's compensator by default)
// and the metrics, stepped for the scenario's duration. The same loop for every engine and
// every controller; it allocates only before the loop (a built-in controller allocates
// nothing in it either).
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "hopslope/compensator.hpp"
#include "hopslope/controller.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/health.hpp"
#include "hopslope/metrics.hpp"
#include "hopslope/sensing.hpp"

namespace hopslope {

struct TrajectorySample {
  double t_s;
  Vec3 body_pos_m = Vec3::Zero();
  Vec3 foot_pos_m = Vec3::Zero();
  Vec3 body_vel_m_s = Vec3::Zero();
  double leg_angle_rad;
  int stance;          // 1 in stance
  Vec3 force_on_body_N = Vec3::Zero();
  double normal_force_N;
};

struct RunOptions {
  bool record_trajectory = false;  // every sim.trajectory_decimation-th sample
  // Called about every 2^17 samples with the fraction done; may be empty.
  std::function<void(double)> progress;
  // When set, read every kStopCheckSamples samples: non-zero (the signal number) stops
  // the run with status `interrupted`.
  const std::atomic<int>* stop = nullptr;
  // The engines to create the run's engine from (built-in and plugins); nullptr = the
  // built-in ones (EngineSet::builtin()).
  const EngineSet* engines = nullptr;
  // The controllers to create the scenario's controller (Scenario::controller) from;
  // nullptr = the built-in ones (ControllerSet::builtin()).
  const ControllerSet* controllers = nullptr;
  // When set, the run uses this object (not owned; it must outlive the run and is used by
  // one run at a time) instead of creating the scenario's controller: a Python controller,
  // a test's. Its results carry `controller_name`, and its settings are its own: a
  // "<controller_name>.<key>" setting is not checked against any table.
  Controller* controller = nullptr;
  std::string controller_name = "external";
};

inline constexpr long long kStopCheckSamples = 4096;

struct RunResult {
  std::string engine;
  Scenario scenario;
  RunMetrics metrics;
  std::vector<EngineSetting> settings;
  CompensatorTelemetry control;  // the paper controller's (all zero for another controller)
  // The controller that ran ("paper", another of the registry, or RunOptions::controller_name),
  // its settings (Controller::settings(); none for paper, whose settings are the control
  // parameters) and its telemetry (Controller::telemetry(); for paper, `control` above).
  std::string controller = "paper";
  std::vector<EngineSetting> controller_settings;
  std::vector<ControllerValue> controller_telemetry;
  // ok, or why the run ended early without a trustworthy result (health.hpp): the
  // sample and time of the first failed check and what failed. For a status other than
  // ok the metrics stop at the last healthy sample and no drift is reported.
  RunStatus status = RunStatus::ok;
  long long status_sample = -1;
  double status_time_s = 0.0;
  std::string status_reason;
  double energy_allowance_J = 0.0;    // the health bound on E − E0 − W
  double max_energy_excess_J = 0.0;   // the largest E − E0 − W of the run
  double max_penetration_m = 0.0;     // as checked against penetration_limit_m
  double penetration_limit_m = 0.0;
  double wall_s = 0.0;
  double steps_per_s = 0.0;
  std::vector<TrajectorySample> trajectory;
};

// Throws ParamError for a bad scenario, engine or controller option. Compiles the scenario
// once (make_model) and runs it: run_model().
RunResult run_scenario(const Scenario& sc, const std::string& engine, const RunOptions& opts = {});
// One run of a compiled model: the engine, the controller, the metrics and the health
// monitor all take `model`; nothing re-reads or re-validates the scenario. Throws
// ParamError("controller", ...) for an unknown controller, ParamError(key, ...) for a bad
// "<controller>.<key>" setting or one of a controller not in the run (controller.hpp).
// A controller that throws from command() ends the run with status controller_error and
// its message (the metrics stop at the last healthy sample).
RunResult run_model(const ModelPtr& model, const std::string& engine, const RunOptions& opts = {});

// The loop itself, for callers that hold an engine already (tests, benchmarks):
// steps `steps` samples with the compensator; returns the number of steps taken
// (fewer if the robot fell, a health check failed or opts.stop was raised). With a
// health monitor, the sample that fails a check reaches neither the metrics nor the
// trajectory. With a sensing layer (sensing.hpp) the compensator sees its observation
// and the engine, the health monitor and the metrics get its actuation; the metrics, the
// health checks and the trajectory always see the engine's true state.
//
// With the paper's Compensator the loop calls Compensator::update() directly (no virtual
// call); with any other Controller it calls command() at the first sample and then at the
// controller's ticks (rate_hz(); every sample when 0), holding the last actuation in
// between: a tick is due when time + 1e-12 >= the next tick, which advances by 1/rate_hz
// from the first one (as the compensator's own control_rate_hz). Anything command()
// throws leaves this loop as a ControllerError with its message (std::bad_alloc as itself).
long long run_loop(Engine& engine, Compensator& comp, MetricsAccumulator& metrics, long long steps,
                   const RunOptions& opts, std::vector<TrajectorySample>* trajectory, int decimation,
                   HealthMonitor* health = nullptr, SensingLayer* sensing = nullptr);
long long run_loop(Engine& engine, Controller& controller, MetricsAccumulator& metrics, long long steps,
                   const RunOptions& opts, std::vector<TrajectorySample>* trajectory, int decimation,
                   HealthMonitor* health = nullptr, SensingLayer* sensing = nullptr);

long long sample_count(const Scenario& sc);  // duration / dt, rounded

}  // namespace hopslope

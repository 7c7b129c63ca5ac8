#pragma once
// One run: an engine, the compensator and the metrics, stepped for the scenario's
// duration. The same loop for every engine; it allocates only before the loop.
#include <functional>
#include <string>
#include <vector>

#include "hopslope/compensator.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/metrics.hpp"

namespace hopslope {

struct TrajectorySample {
  double t_s;
  Vec2 body_pos_m;
  Vec2 foot_pos_m;
  Vec2 body_vel_m_s;
  double leg_angle_rad;
  int stance;          // 1 in stance
  Vec2 force_on_body_N;
  double normal_force_N;
};

struct RunOptions {
  bool record_trajectory = false;  // every sim.trajectory_decimation-th sample
  // Called about every 2^17 samples with the fraction done; may be empty.
  std::function<void(double)> progress;
};

struct RunResult {
  std::string engine;
  Scenario scenario;
  RunMetrics metrics;
  std::vector<EngineSetting> settings;
  CompensatorTelemetry control;
  double wall_s = 0.0;
  double steps_per_s = 0.0;
  std::vector<TrajectorySample> trajectory;
};

// Throws ParamError for a bad scenario or engine option.
RunResult run_scenario(const Scenario& sc, const std::string& engine, const RunOptions& opts = {});

// The loop itself, for callers that hold an engine already (tests, benchmarks):
// steps `steps` samples with the compensator; returns the number of steps taken
// (fewer if the robot fell).
long long run_loop(Engine& engine, Compensator& comp, MetricsAccumulator& metrics, long long steps,
                   const RunOptions& opts, std::vector<TrajectorySample>* trajectory, int decimation);

long long sample_count(const Scenario& sc);  // duration / dt, rounded

}  // namespace hopslope

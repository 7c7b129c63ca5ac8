#pragma once
// Many core-model runs at once through the batch kernel (CoreBatch), each lane with its own
// compensator, metrics and health monitor: the same per-sample sequence as run_scenario()
// (update, check the command, step, observe, check, add), so every lane's RunResult equals
// run_scenario(sc, "core") bit for bit, except wall_s and steps_per_s, which a batch does
// not measure per lane (tests/sweep_core_lanes_test.cpp checks the equality). The samples
// at which nothing happens (no hop-cycle event, no stance window opening, no failed
// check; nearly all of them) are computed for all lanes at once on SIMD lanes, by two
// passes that call the objects' own per-sample templates (hopslope/detail/*_lane.hpp) on
// vectors; the others go to the objects themselves (sweep_core_lanes.cpp).
#include <atomic>
#include <string>
#include <vector>

#include "hopslope/core_batch.hpp"
#include "hopslope/runner.hpp"

namespace hopslope {

// The batch key: the bytes of every field of the CoreModel a model compiles to. Lanes
// share one batch exactly when their keys are equal: the batch kernel and the quiet
// passes read nothing else of a lane that all lanes share (its start, compensator,
// sensing, duration, fall test and metrics are its own). Throws ParamError for a model
// the core cannot run (make_core_model).
std::string core_model_key(const CoreModel& m);
std::string core_model_key(const Model& m);

// Whether a scenario can be a lane at all: not with friction that varies per touchdown
// (mu_sigma > 0), which changes a lane's own CoreModel during the run, and not a run in
// space (runs_in_3d(): the batch kernel is the planar one), and not with a controller other
// than the paper's compensator (the quiet passes are its arithmetic); such cases run one at
// a time through the core engine (run_model).
inline bool core_lane_capable(const Scenario& sc) {
  return sc.ground.mu_sigma == 0.0 && !runs_in_3d(sc) && sc.controller == "paper";
}

// Runs every model on the core, one lane each, on the calling thread. All models must
// have the same core_model_key() (ParamError otherwise); each lane's engine, compensator,
// metrics and health monitor are built from its model (nothing is validated again). `stop`: as in
// RunOptions (the remaining lanes end with status interrupted).
// `stats`, when given, counts the lane-samples and those of them whose command, and whose
// checks and metrics, the quiet passes computed (sweep_core_lanes.cpp): the rest went
// through Compensator::update(), HealthMonitor::check() and MetricsAccumulator::add()
// themselves.
struct CoreLaneStats {
  long long lane_samples = 0;
  long long quiet_commands = 0;
  long long quiet_samples = 0;
};
std::vector<RunResult> run_core_lanes(const std::vector<ModelPtr>& lanes, const std::atomic<int>* stop = nullptr,
                                      SimdIsa isa = SimdIsa::best, CoreLaneStats* stats = nullptr);

}  // namespace hopslope

#pragma once
// Test conveniences for the sweep's core lanes: run_core_lanes() and core_model_key() take
// compiled models; these compile the scenarios first (scenario_helpers.hpp).
#include <atomic>
#include <string>
#include <vector>

#include "hopslope/sweep_core_lanes.hpp"
#include "scenario_helpers.hpp"

namespace hopslope {

inline std::vector<RunResult> run_core_lanes(const std::vector<const Scenario*>& lanes,
                                             const std::atomic<int>* stop = nullptr, SimdIsa isa = SimdIsa::best,
                                             CoreLaneStats* stats = nullptr) {
  std::vector<ModelPtr> models;
  models.reserve(lanes.size());
  for (const Scenario* sc : lanes) models.push_back(make_model(*sc));
  return run_core_lanes(models, stop, isa, stats);
}

inline std::string core_model_key(const Scenario& sc) { return core_model_key(*make_model(sc)); }

}  // namespace hopslope

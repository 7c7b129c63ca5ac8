#include "hopslope/run_plan.hpp"

#include <stdexcept>

#include "hopslope/batch.hpp"

namespace hopslope {

std::string describe(const RunKey& key) {
  std::string s = key.engine + " " + to_string(key.mode) + " a0=" + format_double(key.tilt_deg);
  if (!key.variant.empty()) s += " " + key.variant;
  if (key.controller != "paper") s += " controller=" + key.controller;
  return s;
}

std::string scenario_fingerprint(const Scenario& sc) {
  std::string f;
  for (const ParamInfo& p : param_table()) f += std::string(p.key) + "=" + get_param(sc, p.key) + "\n";
  for (const auto& [k, v] : sc.engine_options) f += k + "=" + format_double(v) + "\n";
  return f;
}

void RunPlan::add(const RunKey& key, const Scenario& sc, bool record_trajectory) {
  if (key.mode != sc.control.mode || key.tilt_deg != sc.initial.tilt_deg || key.controller != sc.controller)
    throw std::logic_error("run plan: key " + describe(key) + " does not match its scenario (control " +
                           to_string(sc.control.mode) + ", alpha0 " + format_double(sc.initial.tilt_deg) + ", controller " +
                           sc.controller + ")");
  if (!results_.empty()) throw std::logic_error("run plan: " + describe(key) + " added after the plan ran");
  std::string fp = scenario_fingerprint(sc);
  const auto it = index_.find(key);
  if (it != index_.end()) {
    if (fingerprints_[it->second] != fp)
      throw std::logic_error("run plan: key " + describe(key) + " names two different scenarios");
    requests_[it->second].record_trajectory = requests_[it->second].record_trajectory || record_trajectory;
    return;
  }
  index_.emplace(key, requests_.size());
  keys_.push_back(key);
  requests_.push_back({describe(key), key.engine, sc, record_trajectory});
  fingerprints_.push_back(std::move(fp));
}

void RunPlan::run(int jobs, bool progress, const std::atomic<int>* stop, const EngineSet* engines,
                  const ControllerSet* controllers, const RunHooks* hooks) {
  results_ = run_many(requests_, jobs, progress, stop, engines, controllers, hooks);
}

const RunResult& RunPlan::result(const RunKey& key) const {
  const auto it = index_.find(key);
  if (it == index_.end()) throw std::logic_error("run plan: no run " + describe(key) + " was planned");
  if (results_.size() != requests_.size()) throw std::logic_error("run plan: asked for " + describe(key) + " before run()");
  return results_[it->second];
}

}  // namespace hopslope

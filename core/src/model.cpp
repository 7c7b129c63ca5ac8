#include "hopslope/model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hopslope {

namespace {
// The installed counter (ModelCompileCounter): null but in the tests that install one.
std::atomic<ModelCompileCounter*> installed_counter{nullptr};
}  // namespace

ModelCompileCounter::ModelCompileCounter() {
  ModelCompileCounter* none = nullptr;
  if (!installed_counter.compare_exchange_strong(none, this))
    throw std::logic_error("ModelCompileCounter: another one is counting");
}

ModelCompileCounter::~ModelCompileCounter() { installed_counter.store(nullptr); }

ModelPtr make_model(const Scenario& sc) {
  if (ModelCompileCounter* c = installed_counter.load(std::memory_order_relaxed)) c->count_.fetch_add(1);
  validate(sc);
  return std::make_shared<const Model>(Model::Key{}, sc);
}

ModelPtr make_model_unvalidated_for_tests(const Scenario& sc) { return std::make_shared<const Model>(Model::Key{}, sc); }

Model::Model(Key, const Scenario& sc)
    : sc_(sc),
      slope_(Slope::from_degrees(sc.ground.slope_deg, sc.ground.slope_heading_deg)),
      start_(initial_state(sc)),
      samples_(std::llround(sc.sim.duration_s / sc.sim.dt_s)),
      three_d_(runs_in_3d(sc)),
      believed_hopper_(sc.hopper),
      // slope_deg + 0.0 is slope_deg exactly: by default the belief is the world, bit for bit.
      believed_slope_(Slope::from_degrees(sc.ground.slope_deg + sc.control.assumed_slope_error_deg, sc.ground.slope_heading_deg)) {
  const ControlDef& c = sc.control;
  if (c.assumed_body_mass_kg > 0.0) believed_hopper_.body_mass_kg = c.assumed_body_mass_kg;
  if (c.assumed_foot_mass_kg > 0.0) believed_hopper_.foot_mass_kg = c.assumed_foot_mass_kg;
  if (c.assumed_spring_k_N_per_m > 0.0) believed_hopper_.spring_k_N_per_m = c.assumed_spring_k_N_per_m;
}

const double* Model::engine_option(std::string_view engine, std::string_view key) const {
  std::string full;
  full.reserve(engine.size() + 1 + key.size());
  full.append(engine).append(".").append(key);
  const auto it = sc_.engine_options.find(full);
  return it == sc_.engine_options.end() ? nullptr : &it->second;
}

}  // namespace hopslope

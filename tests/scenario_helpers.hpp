#pragma once
// Test conveniences: what the library takes as a compiled model (ModelPtr), made here from a
// Scenario. Every consumer in the library is built from a ModelPtr only (one validation per
// run, by make_model); tests that start from a Scenario compile it through these.
#include <memory>
#include <string_view>

#include "hopslope/core_model.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/model.hpp"

namespace hopslope {

// make_model(sc) then make_core_model / make_core_state of it (validates `sc`).
inline CoreModel make_core_model(const Scenario& sc) { return make_core_model(*make_model(sc)); }
inline CoreState make_core_state(const CoreModel& /*core*/, const Scenario& sc) { return make_core_state(*make_model(sc)); }

// A built-in engine for `sc`: an unknown engine is named before the scenario is checked.
inline std::unique_ptr<Engine> create_engine(std::string_view name, const Scenario& sc) {
  if (find_engine(name) == nullptr) return create_engine(name, ModelPtr());  // throws, listing the engines
  return create_engine(name, make_model(sc));
}

}  // namespace hopslope

#pragma once
// Test conveniences: what the library takes as a compiled model (ModelPtr), made here from a
// Scenario. Every consumer in the library is built from a ModelPtr only (one validation per
// run, by make_model); tests that start from a Scenario compile it through these.
#include <memory>
#include <string_view>

#include "core_helpers.hpp"
#include "hopslope/engine.hpp"

namespace hopslope {

// A built-in engine for `sc`: an unknown engine is named before the scenario is checked.
inline std::unique_ptr<Engine> create_engine(std::string_view name, const Scenario& sc) {
  if (find_engine(name) == nullptr) return create_engine(name, ModelPtr());  // throws, listing the engines
  return create_engine(name, make_model(sc));
}

}  // namespace hopslope

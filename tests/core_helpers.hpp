#pragma once
// Test conveniences of the core alone: make_core_model / make_core_state from a Scenario
// (the library takes the compiled model: make_model validates `sc` here).
#include "hopslope/core_model.hpp"
#include "hopslope/model.hpp"

namespace hopslope {

inline CoreModel make_core_model(const Scenario& sc) { return make_core_model(*make_model(sc)); }
inline CoreState make_core_state(const CoreModel& /*core*/, const Scenario& sc) { return make_core_state(*make_model(sc)); }

}  // namespace hopslope

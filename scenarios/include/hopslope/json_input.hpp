#pragma once
// The one JSON reader of hopslope's input files, scenario files and sweep specs alike
// (scenarios/src/scenario_io.cpp): a syntax error is ParamError(what, "line L, column C:
// reason") in the project's words (a number out of range of a double, 1e400, included); a
// key given twice in one object, a NUL byte anywhere and anything after the one value are
// errors too, never silently ignored. `comments`: // and /* */ comments allowed (specs).
// Needs nlohmann_json (the tools link it; hopslope_scenarios keeps it private).
#include <nlohmann/json.hpp>
#include <string>

namespace hopslope {

nlohmann::json parse_input_json(const std::string& what, const std::string& text, bool comments);

}  // namespace hopslope

// params_json(): every scenario parameter (a number where it reads as one) and engine
// setting of a scenario, as JSON. In a file of its own: the sweep spec's case ids need it,
// and the spec fuzzer (tests/fuzz/) builds the spec's path without the rest of the report.
#include <cstdlib>
#include <string>

#include "hopslope/report.hpp"

namespace hopslope {

nlohmann::json params_json(const Scenario& sc) {
  nlohmann::json p = nlohmann::json::object();
  for (const ParamInfo& info : param_table()) {
    const std::string text = get_param(sc, info.key);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != nullptr && *end == '\0' && !text.empty()) p[info.key] = v;
    else p[info.key] = text;
  }
  for (const auto& [key, value] : sc.engine_options) p[key] = value;
  return p;
}

}  // namespace hopslope

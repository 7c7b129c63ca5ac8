#include <algorithm>
#include <charconv>
#include <string>

#include "hopslope/engine.hpp"

namespace hopslope {

double engine_option(const Model& model, std::string_view prefix, std::string_view key, double fallback) {
  const double* v = model.engine_option(prefix, key);
  return v == nullptr ? fallback : *v;
}

void check_engine_options(const Model& model, std::string_view prefix,
                          const std::vector<std::string_view>& known) {
  const std::string pre = std::string(prefix) + ".";
  for (const auto& [key, value] : model.scenario().engine_options) {
    if (key.rfind(pre, 0) != 0) continue;
    const std::string_view rest = std::string_view(key).substr(pre.size());
    if (std::find(known.begin(), known.end(), rest) == known.end()) {
      std::string list;
      for (auto k : known) list += (list.empty() ? "" : ", ") + pre + std::string(k);
      throw ParamError(key, "unknown " + std::string(prefix) + " setting (known: " + list + ")");
    }
  }
}

}  // namespace hopslope

#include <algorithm>
#include <charconv>
#include <string>

#include "hopslope/engine.hpp"

namespace hopslope {

double engine_option(const Scenario& sc, std::string_view prefix, std::string_view key, double fallback) {
  const std::string full = std::string(prefix) + "." + std::string(key);
  const auto it = sc.engine_options.find(full);
  return it == sc.engine_options.end() ? fallback : it->second;
}

void check_engine_options(const Scenario& sc, std::string_view prefix,
                          const std::vector<std::string_view>& known) {
  const std::string pre = std::string(prefix) + ".";
  for (const auto& [key, value] : sc.engine_options) {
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

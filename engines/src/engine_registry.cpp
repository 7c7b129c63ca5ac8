#include <string>

#include "hopslope/engine.hpp"

namespace hopslope {

const EngineInfo* find_engine(std::string_view name) {
  for (const EngineInfo& e : engine_registry())
    if (name == e.name) return &e;
  return nullptr;
}

std::unique_ptr<Engine> create_engine(std::string_view name, const Scenario& sc) {
  const EngineInfo* info = find_engine(name);
  if (info == nullptr) {
    std::string list;
    for (const EngineInfo& e : engine_registry()) list += (list.empty() ? "" : ", ") + std::string(e.name);
    throw ParamError("engine", "unknown or not built: '" + std::string(name) + "' (built: " + list + ")");
  }
  validate(sc);
  return info->create(sc);
}

}  // namespace hopslope

#include <string>
#include <utility>

#include "hopslope/engine.hpp"

namespace hopslope {

const EngineInfo* find_engine(std::string_view name) {
  for (const EngineInfo& e : engine_registry())
    if (name == e.name) return &e;
  return nullptr;
}

std::unique_ptr<Engine> create_engine(std::string_view name, const Scenario& sc) {
  const EngineInfo* info = find_engine(name);
  // An unknown engine is named before the scenario is checked, as it always was.
  if (info == nullptr) return create_engine(name, ModelPtr());
  return create_engine(name, make_model(sc));
}

std::unique_ptr<Engine> create_engine(std::string_view name, ModelPtr model) {
  const EngineInfo* info = find_engine(name);
  if (info == nullptr) {
    std::string list;
    for (const EngineInfo& e : engine_registry()) list += (list.empty() ? "" : ", ") + std::string(e.name);
    throw ParamError("engine", "unknown or not built: '" + std::string(name) + "' (built: " + list + ")");
  }
  // Every engine option must belong to a built engine (a typo in the prefix is an error);
  // the engine named here checks its own keys when it is created.
  for (const auto& [key, value] : model->scenario().engine_options) {
    const std::string prefix = key.substr(0, key.find('.'));
    if (find_engine(prefix) == nullptr)
      throw ParamError(key, "no engine '" + prefix + "' is built into this binary");
  }
  const EngineCapabilities& caps = info->capabilities;
  if (!caps.restitution && model->ground().restitution != 0.0) throw ParamError("restitution", caps.no_restitution_why);
  return info->create(std::move(model));
}

void check_engine_settings_in_run(const Scenario& sc, const std::vector<std::string>& engines) {
  for (const auto& [key, value] : sc.engine_options) {
    const std::string prefix = key.substr(0, key.find('.'));
    if (find_engine(prefix) == nullptr) throw ParamError(key, "no engine '" + prefix + "' is built into this binary");
    bool in_run = false;
    for (const std::string& e : engines) in_run = in_run || e == prefix;
    if (!in_run) {
      std::string list;
      for (const std::string& e : engines) list += (list.empty() ? "" : ", ") + e;
      throw ParamError(key, "is a setting of engine '" + prefix + "', which is not in this run (engines: " + list +
                                "); it would be ignored");
    }
  }
}

}  // namespace hopslope

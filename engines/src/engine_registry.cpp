#include <exception>
#include <new>
#include <string>
#include <utility>

#include "hopslope/engine.hpp"

namespace hopslope {

namespace {
std::string name_list(const std::vector<EngineInfo>& engines) {
  std::string list;
  for (const EngineInfo& e : engines) list += (list.empty() ? "" : ", ") + std::string(e.name);
  return list;
}
bool valid_engine_name(std::string_view n) {
  if (n.empty() || n.size() > 32) return false;
  for (char c : n)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return n[0] >= 'a' && n[0] <= 'z';
}
}  // namespace

const EngineSet& EngineSet::builtin() {
  static const EngineSet set(engine_registry());
  return set;
}

EngineSet::EngineSet(const std::vector<EngineInfo>& engines) {
  for (const EngineInfo& e : engines) add(e, "", "engine");
}

void EngineSet::add(const EngineInfo& info, const std::string& from, const std::string& origin_key) {
  const std::string where = from.empty() ? "" : " (from " + from + ")";
  if (info.name == nullptr || !valid_engine_name(info.name))
    throw ParamError(origin_key, "engine name '" + std::string(info.name == nullptr ? "" : info.name) + "'" + where +
                                     " is not a valid engine name (1 to 32 of a-z, 0-9, _, starting with a letter)");
  if (info.create == nullptr) throw ParamError(origin_key, "engine '" + std::string(info.name) + "'" + where + " has no factory");
  if (const EngineInfo* e = find(info.name); e != nullptr) {
    const std::string& first = origin(info.name);
    throw ParamError(origin_key, "engine '" + std::string(info.name) + "'" + where + " clashes with the " +
                                     (first.empty() ? std::string("built-in engine of that name")
                                                    : "engine of that name from " + first));
  }
  engines_.push_back(info);
  if (engines_.back().description == nullptr) engines_.back().description = "";
  origins_.push_back(from);
}

const EngineInfo* EngineSet::find(std::string_view name) const {
  for (const EngineInfo& e : engines_)
    if (name == e.name) return &e;
  return nullptr;
}

const std::string& EngineSet::origin(std::string_view name) const {
  static const std::string none;
  for (std::size_t i = 0; i < engines_.size(); ++i)
    if (name == engines_[i].name) return origins_[i];
  return none;
}

std::unique_ptr<Engine> EngineSet::create(std::string_view name, ModelPtr model) const {
  const EngineInfo* info = find(name);
  if (info == nullptr) throw ParamError("engine", "unknown or not built: '" + std::string(name) + "' (built: " + name_list(engines_) + ")");
  // Every engine option must belong to an engine of this set (a typo in the prefix is an
  // error); the engine named here checks its own keys when it is created.
  // A setting of the run's controller ("<controller>.<key>") is the controller's to check.
  for (const auto& [key, value] : model->scenario().engine_options) {
    const std::string prefix = key.substr(0, key.find('.'));
    if (prefix == model->scenario().controller) continue;
    if (find(prefix) == nullptr) throw ParamError(key, "no engine '" + prefix + "' is built into this binary or loaded");
  }
  const EngineCapabilities& caps = info->capabilities;
  if (!caps.restitution && model->ground().restitution != 0.0)
    throw ParamError("restitution", caps.no_restitution_why == nullptr ? "not modelled by this engine" : caps.no_restitution_why);
  if (const char* key = three_d_parameter(model->scenario()); key != nullptr && !caps.three_d) {
    const Scenario& sc = model->scenario();
    const double v = std::string_view(key) == "slope_heading_deg" ? sc.ground.slope_heading_deg : sc.initial.tilt_azimuth_deg;
    throw ParamError(key, "engine '" + std::string(name) + "' has no 3-D scene (capability three_d), and " + key + " = " +
                              format_double(v) + " takes the hopper out of the x-z plane; only planar scenarios " +
                              "(slope_heading_deg 0, tilt_azimuth_deg 0) run on it");
  }
  if (model->three_d() && !caps.three_d)
    throw ParamError("scene_3d", "engine '" + std::string(name) + "' has no 3-D scene (capability three_d): run it with scene_3d = 0");
  const std::string& from = origin(name);
  if (from.empty()) return info->create(std::move(model));
  // A plugin's factory: whatever it throws is bad input (exit 2), named with its file.
  std::unique_ptr<Engine> e;
  try {
    e = info->create(std::move(model));
  } catch (const ParamError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& ex) {
    throw ParamError("--plugin", "engine '" + std::string(name) + "' from " + from + ": its factory failed: " + ex.what());
  } catch (...) {
    throw ParamError("--plugin", "engine '" + std::string(name) + "' from " + from + ": its factory threw a non-exception");
  }
  if (e == nullptr) throw ParamError("--plugin", "engine '" + std::string(name) + "' from " + from + ": its factory returned no engine");
  return e;
}

void EngineSet::check_settings_in_run(const Scenario& sc, const std::vector<std::string>& engines) const {
  for (const auto& [key, value] : sc.engine_options) {
    const std::string prefix = key.substr(0, key.find('.'));
    if (prefix == sc.controller) continue;  // the run's controller's
    if (find(prefix) == nullptr) throw ParamError(key, "no engine '" + prefix + "' is built into this binary or loaded");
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

const EngineInfo* find_engine(std::string_view name) { return EngineSet::builtin().find(name); }
std::unique_ptr<Engine> create_engine(std::string_view name, ModelPtr model) {
  return EngineSet::builtin().create(name, std::move(model));
}
void check_engine_settings_in_run(const Scenario& sc, const std::vector<std::string>& engines) {
  EngineSet::builtin().check_settings_in_run(sc, engines);
}

}  // namespace hopslope

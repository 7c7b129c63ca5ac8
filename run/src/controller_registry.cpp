// The controllers built into this binary and ControllerSet (controller.hpp), and the
// paper's compensator as the controller "paper" (controllers/paper.hpp).
#include <new>
#include <stdexcept>
#include <string>

#include "hopslope/controller.hpp"
#include "hopslope/controller_plugin.hpp"
#include "hopslope/controllers/paper.hpp"
#include "hopslope/controllers/raibert.hpp"

namespace hopslope {
namespace {

bool valid_controller_name(std::string_view n) {
  if (n.empty() || n.size() > 32) return false;
  for (char c : n)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return n[0] >= 'a' && n[0] <= 'z';
}

std::unique_ptr<Controller> make_paper(ModelPtr model) { return std::make_unique<PaperController>(std::move(model)); }

}  // namespace

std::vector<ControllerValue> PaperController::telemetry() const {
  const CompensatorTelemetry& t = comp_.telemetry();
  return {{"flights", static_cast<double>(t.flights), true, "1"},
          {"bounces_ignored", static_cast<double>(t.bounces), true, "1"},
          {"stance_ticks", static_cast<double>(t.stance_ticks), true, "1"},
          {"cone_scaled_ticks", static_cast<double>(t.cone_scaled_ticks), true, "1"},
          {"cone_zeroed_ticks", static_cast<double>(t.cone_zeroed_ticks), true, "1"},
          {"force_limited_ticks", static_cast<double>(t.force_limited_ticks), true, "1"},
          {"last_alpha_target_rad", t.alpha_target_rad, false, "rad"},
          {"last_alpha0_rad", t.alpha0_rad, false, "rad"},
          {"last_flight_time_s", t.flight_time_s, false, "s"},
          {"last_A_rad_s", t.ab.a_rad_s, false, "rad/s"},
          {"last_B_per_s", t.ab.b_per_s, false, "1/s"}};
}

const ControllerInfo& paper_controller_info() {
  static const ControllerInfo info{"paper",
                                   "the paper's slope compensator (step 1: touchdown angle, eq. 11; step 2: stance "
                                   "damping, eqs. 13-14); its settings are the control rows of 'hopslope params'",
                                   &make_paper,
                                   {}};
  return info;
}

const std::vector<ControllerInfo>& controller_registry() {
  static const std::vector<ControllerInfo> registry{paper_controller_info(), raibert_controller_info()};
  return registry;
}

const ControllerSet& ControllerSet::builtin() {
  static const ControllerSet set(controller_registry());
  return set;
}

ControllerSet::ControllerSet(const std::vector<ControllerInfo>& controllers) {
  for (const ControllerInfo& c : controllers) add(c, "", "controller");
}

void ControllerSet::add(const ControllerInfo& info, const std::string& from, const std::string& origin_key) {
  const std::string where = from.empty() ? std::string() : " (from " + from + ")";
  if (info.name == nullptr || !valid_controller_name(info.name))
    throw ParamError(origin_key, "controller name '" + std::string(info.name == nullptr ? "" : info.name) + "'" + where +
                                     " is not a valid controller name (1 to 32 of a-z, 0-9, _, starting with a letter)");
  if (info.create == nullptr)
    throw ParamError(origin_key, "controller '" + std::string(info.name) + "'" + where + " has no factory");
  if (find(info.name) != nullptr) {
    const std::string& first = origin(info.name);
    throw ParamError(origin_key, "controller '" + std::string(info.name) + "'" + where + " clashes with the " +
                                     (first.empty() ? std::string("built-in controller of that name")
                                                    : "controller of that name from " + first));
  }
  controllers_.push_back(info);
  if (controllers_.back().description == nullptr) controllers_.back().description = "";
  origins_.push_back(from);
}

const ControllerInfo* ControllerSet::find(std::string_view name) const {
  for (const ControllerInfo& c : controllers_)
    if (name == c.name) return &c;
  return nullptr;
}

const std::string& ControllerSet::origin(std::string_view name) const {
  static const std::string none;
  for (std::size_t i = 0; i < controllers_.size(); ++i)
    if (name == controllers_[i].name) return origins_[i];
  return none;
}

std::string ControllerSet::names() const {
  std::string list;
  for (const ControllerInfo& c : controllers_) list += (list.empty() ? "" : ", ") + std::string(c.name);
  return list;
}

std::unique_ptr<Controller> ControllerSet::create(std::string_view name, ModelPtr model) const {
  const ControllerInfo* info = find(name);
  if (info == nullptr) throw ParamError("controller", "unknown controller '" + std::string(name) + "' (known: " + names() + ")");
  const std::string& from = origin(name);
  if (from.empty()) return info->create(std::move(model));
  // A plugin's factory: whatever it throws is bad input (exit 2), named with its file.
  std::unique_ptr<Controller> c;
  try {
    c = info->create(std::move(model));
  } catch (const ParamError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& ex) {
    throw ParamError("--plugin", "controller '" + std::string(name) + "' from " + from + ": its factory failed: " + ex.what());
  } catch (...) {
    throw ParamError("--plugin", "controller '" + std::string(name) + "' from " + from + ": its factory threw a non-exception");
  }
  if (c == nullptr) throw ParamError("--plugin", "controller '" + std::string(name) + "' from " + from + ": its factory returned no controller");
  return c;
}

void ControllerSet::check_settings(const Scenario& sc, const EngineSet& engines, const std::vector<std::string>& in_run) const {
  for (const auto& [key, value] : sc.engine_options) {
    const std::string prefix = key.substr(0, key.find('.'));
    if (engines.find(prefix) != nullptr) continue;
    bool run = false;
    for (const std::string& c : in_run) run = run || c == prefix;
    if (run) continue;
    if (find(prefix) == nullptr)
      throw ParamError(key, "no engine '" + prefix + "' or controller of that name is built into this binary or loaded");
    std::string list;
    for (const std::string& c : in_run) list += (list.empty() ? "" : ", ") + c;
    throw ParamError(key, "is a setting of controller '" + prefix + "', which is not in this run (controllers: " + list +
                              "); it would be ignored");
  }
}

void ControllerSet::check_disjoint(const EngineSet& engines, const std::string& key) const {
  for (std::size_t i = 0; i < controllers_.size(); ++i) {
    if (engines.find(controllers_[i].name) == nullptr) continue;
    const std::string& from = origins_[i];
    throw ParamError(key, "'" + std::string(controllers_[i].name) + "' is both an engine and a controller" +
                              (from.empty() ? std::string() : " (the controller from " + from + ")") +
                              "; its settings '" + controllers_[i].name + ".<key>' would be ambiguous");
  }
}

}  // namespace hopslope

// ---- Controllers from plugins (controller_plugin.hpp). ----
namespace hopslope {

LoadedPlugin load_plugin(PluginSet& plugins, const std::string& spec, EngineSet& engines, ControllerSet& controllers,
                         const std::string& key) {
  const PluginSet::Opened o = plugins.open(spec, key);
  LoadedPlugin loaded;
  if (o.entry->controller != nullptr && o.entry->controller_layout != controller_plugin_layout())
    throw ParamError(key, "'" + o.path + "' was built with controller headers whose types differ from this hopslope " +
                              HOPSLOPE_VERSION_STRING + "'s (ABI " + std::to_string(HOPSLOPE_PLUGIN_ABI_VERSION) +
                              ", controller layout fingerprint differs): rebuild the plugin against this hopslope");
  if (o.entry->engine != nullptr) {
    engines.add(*o.entry->engine, o.path, key);
    loaded.engine = o.entry->engine->name;
  }
  if (o.entry->controller != nullptr) {
    controllers.add(*o.entry->controller, o.path, key);
    loaded.controller = o.entry->controller->name;
  }
  controllers.check_disjoint(engines, key);
  return loaded;
}

}  // namespace hopslope

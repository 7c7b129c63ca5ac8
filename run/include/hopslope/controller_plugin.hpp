#pragma once
// Controllers from plugins: the entry point of plugin.hpp (the same loader, the same ABI
// version) with a ControllerInfo in it. A plugin may provide an engine, a controller or
// both:
//
//   #include "hopslope/controller_plugin.hpp"
//   HOPSLOPE_CONTROLLER_PLUGIN((hopslope::ControllerInfo{"mine", "what it does", &make_mine, kMineOptions}))
//   // or, with an engine too:
//   HOPSLOPE_PLUGIN((hopslope::EngineInfo{...}), (hopslope::ControllerInfo{...}))
//
// The host checks the plugin's ABI version and both layout fingerprints before it reads
// anything else; docs/controllers.md shows a whole controller plugin (examples/controller-plugin).
#include <cstdint>
#include <string>
#include <vector>

#include "hopslope/controller.hpp"
#include "hopslope/plugin.hpp"

namespace hopslope {

// A fingerprint of the sizes of the controller types a plugin and the host share (beside
// plugin_layout()'s): catches headers that changed without the ABI version being raised.
constexpr std::uint64_t controller_plugin_layout() {
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint64_t s : {sizeof(ControllerInfo), sizeof(ControllerValue), sizeof(OptionSpec), sizeof(Observation),
                          sizeof(Actuation), sizeof(EngineSetting), sizeof(Scenario), sizeof(ModelPtr),
                          sizeof(std::vector<ControllerValue>), sizeof(std::vector<EngineSetting>)})
    h = (h ^ s) * 1099511628211ull;
  return h;
}

// What one plugin added: its engine's name and its controller's ("" for none).
struct LoadedPlugin {
  std::string engine;
  std::string controller;
};

// Loads the plugin `spec` (PluginSet::open: a path or a name on the search path) and adds its
// engine to `engines` and its controller to `controllers`. Throws ParamError(key, ...) with
// one line for everything PluginSet::load refuses, and for a controller built against other
// controller headers (layout), an invalid or clashing controller name, or a controller
// named like an engine.
LoadedPlugin load_plugin(PluginSet& plugins, const std::string& spec, EngineSet& engines, ControllerSet& controllers,
                         const std::string& key = "--plugin");

}  // namespace hopslope

// Defines the plugin's entry point for a controller only (the ControllerInfo expression in
// parentheses).
#define HOPSLOPE_CONTROLLER_PLUGIN(cinfo)                                                                          \
  extern "C" __attribute__((visibility("default"))) const ::hopslope::PluginEntry* hopslope_engine_plugin() {      \
    static const ::hopslope::ControllerInfo hopslope_plugin_controller_ = cinfo;                                 \
    static const ::hopslope::PluginEntry hopslope_plugin_entry_{                                                 \
        HOPSLOPE_PLUGIN_ABI_VERSION, 0u, ::hopslope::plugin_layout(), HOPSLOPE_VERSION_STRING, nullptr,        \
        &hopslope_plugin_controller_, ::hopslope::controller_plugin_layout()};                                 \
    return &hopslope_plugin_entry_;                                                                              \
  }

// An engine and a controller from one plugin.
#define HOPSLOPE_PLUGIN(info, cinfo)                                                                               \
  extern "C" __attribute__((visibility("default"))) const ::hopslope::PluginEntry* hopslope_engine_plugin() {      \
    static const ::hopslope::EngineInfo hopslope_plugin_engine_ = info;                                          \
    static const ::hopslope::ControllerInfo hopslope_plugin_controller_ = cinfo;                                 \
    static const ::hopslope::PluginEntry hopslope_plugin_entry_{                                                 \
        HOPSLOPE_PLUGIN_ABI_VERSION, 0u, ::hopslope::plugin_layout(), HOPSLOPE_VERSION_STRING,                 \
        &hopslope_plugin_engine_, &hopslope_plugin_controller_, ::hopslope::controller_plugin_layout()};       \
    return &hopslope_plugin_entry_;                                                                              \
  }

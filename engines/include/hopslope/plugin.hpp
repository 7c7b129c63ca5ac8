#pragma once
// The plugin ABI: a shared library built against an installed hopslope exports one C entry
// point, `hopslope_engine_plugin`, that returns a PluginEntry: the ABI version it was built
// for, a fingerprint of the layouts that cross the boundary, and what it provides: an
// engine's EngineInfo (name, description, factory, declared capabilities, conformance
// tolerances, option table), a controller's ControllerInfo (controller.hpp, with its own
// layout fingerprint), or both.
//
//   #include "hopslope/plugin.hpp"
//   HOPSLOPE_ENGINE_PLUGIN((hopslope::EngineInfo{"myengine", "what it is", my_capabilities(),
//                                               &make_my_engine, my_tolerances(), kMyOptions}))
//
// A controller plugin uses HOPSLOPE_CONTROLLER_PLUGIN, one that provides both
// HOPSLOPE_PLUGIN (controller_plugin.hpp, in the run library's headers).
//
// The host (PluginSet, below) reads abi_version and layout before anything else and
// refuses a plugin built for another ABI. Beyond that, the EngineInfo and the Engine it
// creates are C++ objects: the plugin must be built with the same compiler family and C++
// standard library as hopslope (hopslope_add_engine_plugin() in the CMake package does so
// with the installed package's flags). HOPSLOPE_PLUGIN_ABI_VERSION is raised whenever a
// type in engine.hpp, model.hpp, params.hpp, hopper.hpp or (for controller
// plugins) controller.hpp changes its layout or meaning.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hopslope/engine.hpp"
#include "hopslope/version.hpp"  // HOPSLOPE_VERSION_STRING (generated)

#define HOPSLOPE_PLUGIN_ABI_VERSION 7u
#define HOPSLOPE_PLUGIN_ENTRY_NAME "hopslope_engine_plugin"

namespace hopslope {

struct ControllerInfo;  // controller.hpp (the run library's headers)

// A fingerprint of the sizes of the types a plugin and the host share: catches headers
// that changed without the ABI version being raised (not a proof of compatibility).
constexpr std::uint64_t plugin_layout() {
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint64_t s : {sizeof(EngineInfo), sizeof(EngineCapabilities), sizeof(ConformanceTolerances),
                          sizeof(Observation), sizeof(Actuation), sizeof(ContactReport), sizeof(EngineSetting),
                          sizeof(EngineSnapshot), sizeof(Scenario), sizeof(HopperState), sizeof(ModelPtr)})
    h = (h ^ s) * 1099511628211ull;
  return h;
}

struct PluginEntry {
  std::uint32_t abi_version;      // first: read before anything else (HOPSLOPE_PLUGIN_ABI_VERSION)
  std::uint32_t reserved;         // 0
  std::uint64_t layout;           // plugin_layout() as the plugin was compiled
  const char* built_against;      // the hopslope version of the headers it was built with
  const EngineInfo* engine;       // valid for the life of the process; nullptr: no engine
  // From ABI 7: a controller (nullptr: none) and the fingerprint of the controller types'
  // layouts as the plugin was compiled (controller_plugin_layout(), controller_plugin.hpp;
  // 0 without a controller).
  const ControllerInfo* controller;
  std::uint64_t controller_layout;
};

// Plugins loaded into this process. Owned by main() (or a test); the libraries stay
// loaded until the process exits: never dlclose()d, since every engine, EngineInfo string
// and function pointer taken from them must outlive its use, and unloading buys nothing
// in a process that ends after its command (it would also make leak reports unreadable).
class PluginSet {
 public:
  PluginSet() = default;
  PluginSet(const PluginSet&) = delete;
  PluginSet& operator=(const PluginSet&) = delete;

  // Loads the plugin `spec` and adds its engine to `engines`. A spec with a '/' is a path;
  // any other is a name, looked up only in search_path() as `libhopslope_<spec>.so` (then
  // `<spec>` itself), never in the current folder. Throws ParamError(key, ...) with one
  // line for: a missing file, a file that is not a loadable shared library, no entry point,
  // an ABI or layout mismatch, an invalid or clashing engine name. Returns the engine name.
  std::string load(const std::string& spec, EngineSet& engines, const std::string& key = "--plugin");
  // The same checks, without adding anything: the plugin's entry (its engine, its
  // controller, either may be nullptr) and the path it was loaded from. load_plugin()
  // (controller_plugin.hpp) adds what it provides to an EngineSet and a ControllerSet.
  struct Opened {
    const PluginEntry* entry;
    std::string path;
  };
  Opened open(const std::string& spec, const std::string& key = "--plugin");

  // The plugin folders searched for a name: $HOPSLOPE_PLUGIN_PATH (colon-separated), then
  // `install_plugin_dir` (the install's lib/hopslope/plugins, found from the binary).
  static std::vector<std::string> search_path(const std::string& install_plugin_dir);
  void set_install_plugin_dir(std::string dir) { install_dir_ = std::move(dir); }
  // The file `name` resolves to in the search path ("" if none): libhopslope_<name>.so.
  std::string find_in_search_path(const std::string& name) const;
  // Every <name> of a libhopslope_<name>.so in the search path, each once (the first
  // folder that has it wins, as for find_in_search_path), sorted: what a bare name can load.
  std::vector<std::string> names_in_search_path() const;

  const std::vector<std::string>& loaded() const { return paths_; }

 private:
  std::string install_dir_;
  std::vector<std::string> paths_;
  std::vector<void*> handles_;
};

}  // namespace hopslope

// Defines the plugin's entry point for the EngineInfo expression `info` (in parentheses).
#define HOPSLOPE_ENGINE_PLUGIN(info)                                                                      \
  extern "C" __attribute__((visibility("default"))) const ::hopslope::PluginEntry* hopslope_engine_plugin() { \
    static const ::hopslope::EngineInfo hopslope_plugin_engine_ = info;                                   \
    static const ::hopslope::PluginEntry hopslope_plugin_entry_{HOPSLOPE_PLUGIN_ABI_VERSION, 0u,          \
                                                                ::hopslope::plugin_layout(),              \
                                                                HOPSLOPE_VERSION_STRING, &hopslope_plugin_engine_, \
                                                                nullptr, 0u};                             \
    return &hopslope_plugin_entry_;                                                                       \
  }

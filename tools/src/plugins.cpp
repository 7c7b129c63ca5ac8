// The command line's plugins: every --plugin, then any engine named on the command line
// that is neither built in nor loaded, from the plugin search path (plugin.hpp).
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "hopslope/commands.hpp"
#include "hopslope/controller_plugin.hpp"
#include "hopslope/plugin.hpp"

namespace hopslope::cli {

std::string install_plugin_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  return (exe.parent_path() / ".." / "lib" / "hopslope" / "plugins").lexically_normal().string();
}

std::vector<std::string> load_plugins(const std::vector<std::string>& specs, const std::vector<std::string>& wanted,
                                      PluginSet& plugins, EngineSet& engines, ControllerSet* controllers) {
  std::vector<std::string> loaded;
  for (const std::string& p : specs) {
    if (controllers == nullptr) {
      loaded.push_back(plugins.load(p, engines, "--plugin"));
      continue;
    }
    // A plugin may provide an engine, a controller or both (controller_plugin.hpp).
    const LoadedPlugin got = load_plugin(plugins, p, engines, *controllers, "--plugin");
    if (!got.engine.empty()) loaded.push_back(got.engine);
  }
  for (const std::string& name : wanted) {
    if (name.empty() || engines.find(name) != nullptr) continue;
    // Not built in and not loaded: a plugin of that name in the search path, if there is one
    // (otherwise the command names the unknown engine as before).
    if (plugins.find_in_search_path(name).empty()) continue;
    loaded.push_back(plugins.load(name, engines, "engine"));
  }
  return loaded;
}

}  // namespace hopslope::cli

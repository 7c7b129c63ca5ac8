// Loading engine plugins (plugin.hpp): dlopen(RTLD_NOW | RTLD_LOCAL), the entry point, the
// ABI check, and the engine added to an EngineSet. Paths are only ever passed to dlopen
// and stat, never to a shell.
#include <dlfcn.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "hopslope/plugin.hpp"

namespace hopslope {
namespace {

bool is_regular_file(const std::string& p) {
  struct stat st {};
  errno = 0;  // a directory leaves errno as it was: the caller's message must not show a stale one
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string last_dl_error() {
  const char* e = ::dlerror();
  return e == nullptr ? "unknown error" : e;
}

}  // namespace

std::vector<std::string> PluginSet::search_path(const std::string& install_plugin_dir) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("HOPSLOPE_PLUGIN_PATH"); env != nullptr) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = s.find(':', start);
      const std::string d = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!d.empty()) dirs.push_back(d);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  if (!install_plugin_dir.empty()) dirs.push_back(install_plugin_dir);
  return dirs;
}

std::string PluginSet::find_in_search_path(const std::string& name) const {
  if (name.empty() || name.find('/') != std::string::npos) return "";
  for (const std::string& d : search_path(install_dir_))
    for (const std::string& f : {"libhopslope_" + name + ".so", name})
      if (is_regular_file(d + "/" + f)) return d + "/" + f;
  return "";
}

std::vector<std::string> PluginSet::names_in_search_path() const {
  std::vector<std::string> names;
  for (const std::string& d : search_path(install_dir_)) {
    std::error_code ec;
    for (std::filesystem::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string f = it->path().filename().string();
      const std::string pre = "libhopslope_", suf = ".so";
      if (f.size() <= pre.size() + suf.size() || f.rfind(pre, 0) != 0 || f.compare(f.size() - suf.size(), suf.size(), suf) != 0)
        continue;
      const std::string name = f.substr(pre.size(), f.size() - pre.size() - suf.size());
      if (is_regular_file(d + "/" + f) && std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string PluginSet::load(const std::string& spec, EngineSet& engines, const std::string& key) {
  const Opened o = open(spec, key);
  if (o.entry->engine == nullptr)
    throw ParamError(key, "'" + o.path + "': its entry point gives no engine (a controller plugin: load it where controllers are loaded)");
  engines.add(*o.entry->engine, o.path, key);
  return o.entry->engine->name;
}

PluginSet::Opened PluginSet::open(const std::string& spec, const std::string& key) {
  if (spec.empty()) throw ParamError(key, "empty plugin path");
  std::string path;
  // A path must contain a '/' (./NAME for the current folder): a bare name is only ever
  // looked up on the plugin search path, so a file planted in the current folder is not loaded.
  if (spec.find('/') != std::string::npos) {
    path = spec;
  } else {
    path = find_in_search_path(spec);
    if (path.empty()) {
      std::string dirs;
      for (const std::string& d : search_path(install_dir_)) dirs += (dirs.empty() ? "" : ":") + d;
      throw ParamError(key, "no plugin '" + spec + "' (no libhopslope_" + spec + ".so or " + spec +
                                " in the plugin search path: " + (dirs.empty() ? "empty" : dirs) +
                                "; HOPSLOPE_PLUGIN_PATH adds folders; a file path needs a '/', e.g. ./" + spec + ")");
    }
  }
  if (!is_regular_file(path)) {
    const int err = errno;
    throw ParamError(key, "'" + path + "': " + (err != 0 ? std::strerror(err) : "not a regular file"));
  }
  // dlopen() searches the library path for a name without '/': always give it one.
  std::error_code ec;
  const std::string abs = std::filesystem::absolute(path, ec).lexically_normal().string();
  const std::string file = ec ? path : abs;
  for (const std::string& p : paths_)
    if (p == file) throw ParamError(key, "'" + path + "' is loaded twice");

  ::dlerror();
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) throw ParamError(key, "'" + path + "' is not a loadable shared library: " + last_dl_error());
  // From here the library stays loaded, refused or not (see plugin.hpp: never dlclose()d).
  handles_.push_back(handle);

  ::dlerror();
  void* sym = ::dlsym(handle, HOPSLOPE_PLUGIN_ENTRY_NAME);
  if (sym == nullptr)
    throw ParamError(key, "'" + path + "' is not a hopslope plugin: it has no entry point '" +
                              HOPSLOPE_PLUGIN_ENTRY_NAME + "' (HOPSLOPE_ENGINE_PLUGIN() defines it)");
  using EntryFn = const PluginEntry* (*)();
  const auto entry_fn = reinterpret_cast<EntryFn>(sym);
  const PluginEntry* entry = entry_fn();
  if (entry == nullptr) throw ParamError(key, "'" + path + "': its entry point returned nothing");
  if (entry->abi_version != HOPSLOPE_PLUGIN_ABI_VERSION)
    throw ParamError(key, "'" + path + "' was built for hopslope plugin ABI " + std::to_string(entry->abi_version) +
                              ", this hopslope " + HOPSLOPE_VERSION_STRING + " has ABI " +
                              std::to_string(HOPSLOPE_PLUGIN_ABI_VERSION) +
                              ": rebuild the plugin against this hopslope's installed package");
  if (entry->layout != plugin_layout())
    throw ParamError(key, "'" + path + "' was built with hopslope headers whose types differ from this hopslope " +
                              HOPSLOPE_VERSION_STRING + "'s (ABI " + std::to_string(HOPSLOPE_PLUGIN_ABI_VERSION) +
                              ", layout fingerprint differs): rebuild the plugin against this hopslope's installed package");
  if (entry->engine == nullptr && entry->controller == nullptr)
    throw ParamError(key, "'" + path + "': its entry point gives neither an engine nor a controller");
  paths_.push_back(file);
  return {entry, path};
}

}  // namespace hopslope

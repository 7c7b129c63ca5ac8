#pragma once
// Scene export (hopslope export, docs/export.md): an engine whose adapter can write its
// scene as the engine's own file format registers a writer with
// hopslope_scene_exporter(<engine> <format>) in its folder's CMakeLists.txt and defines
// `std::string hopslope::<engine>_export_scene(ModelPtr model, const std::string& comment)`:
// the whole file for `model`, with `comment` (provenance and parameters, no "--") written
// into it as a comment. It throws ParamError for a scenario the format cannot hold.
#include <span>
#include <string>

#include "hopslope/model.hpp"

namespace hopslope {

struct SceneExporter {
  const char* engine;  // the engine's name, as in the registry
  const char* format;  // e.g. "MJCF"
  std::string (*write)(ModelPtr model, const std::string& comment);
};

// Every exporter of the engines built in (generated from the hopslope_scene_exporter() lines).
std::span<const SceneExporter> scene_exporters();

}  // namespace hopslope

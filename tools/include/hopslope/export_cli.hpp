#pragma once
// The `hopslope export` subcommand: a scenario's hopper and slope as an engine's own scene
// file (MJCF for MuJoCo), registered on the main CLI11 app (tools/hopslope_main.cpp calls
// these two functions only). docs/export.md documents the file.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

namespace hopslope::scene_export {

struct ExportCli;
// Adds `export` to `app`; the returned object holds the parsed arguments.
std::shared_ptr<ExportCli> add_export_command(CLI::App& app);
// After parsing: true if `export` was given; then `rc` is its exit status. Throws
// ParamError for bad input (main()'s guarded() makes it one line, exit 2).
bool run_export_command(const ExportCli& cli, const std::vector<std::string>& argv, int& rc);

// The engines that can export, "name (format)" comma-separated ("" if none is built in).
std::string exporting_engines();

}  // namespace hopslope::scene_export

#pragma once
// The `hopslope sweep` subcommand and its `merge` and `plot` subcommands, registered on
// the main CLI11 app (tools/hopslope_main.cpp calls these two functions only).
#include <CLI/CLI.hpp>
#include <atomic>
#include <memory>

#include "hopslope/plugin.hpp"

namespace hopslope::sweep {

struct SweepCli;
// Adds `sweep` to `app`; the returned object holds the parsed arguments.
std::shared_ptr<SweepCli> add_sweep_command(CLI::App& app);
// After parsing: true if `sweep` was given; then `rc` is its exit status. The plugins of
// `sweep --plugin` (and the engines of --engines found in the plugin search path) are
// loaded into `plugins` and `engines`, which main() owns.
bool run_sweep_command(const SweepCli& cli, const std::atomic<int>* stop, EngineSet& engines, PluginSet& plugins,
                       int& rc);

}  // namespace hopslope::sweep

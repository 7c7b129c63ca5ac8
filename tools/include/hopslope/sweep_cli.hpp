#pragma once
// The `hopslope sweep` subcommand and its `merge` and `plot` subcommands, registered on
// the main CLI11 app (tools/hopslope_main.cpp calls these two functions only).
#include <CLI/CLI.hpp>
#include <atomic>
#include <memory>

#include "hopslope/controller.hpp"
#include "hopslope/plugin.hpp"

namespace hopslope::sweep {

struct SweepCli;
// Adds `sweep` to `app`; the returned object holds the parsed arguments.
std::shared_ptr<SweepCli> add_sweep_command(CLI::App& app);
// After parsing: true if `sweep` was given; then `rc` is its exit status. The plugins of
// `sweep --plugin` (and the engines of --engines found in the plugin search path) are
// loaded into `plugins` and `engines` (and their controllers into `controllers`, when
// given), which main() owns.
bool run_sweep_command(const SweepCli& cli, const std::atomic<int>* stop, EngineSet& engines, PluginSet& plugins,
                       int& rc, ControllerSet* controllers = nullptr);

// A CLI11 check for a whole number from `min` to 10^6 (--jobs: 0 = all cores; --repeat):
// its message names the bounds in a few digits.
inline CLI::Validator whole_number(int min) {
  return CLI::Validator(
      [min](std::string& s) -> std::string {
        const std::string bounds = "a whole number from " + std::to_string(min) + " to 1000000";
        if (s.empty() || s.size() > 7 || s.find_first_not_of("0123456789") != std::string::npos)
          return "must be " + bounds + " (got '" + s + "')";
        if (std::stol(s) < min || std::stol(s) > 1000000) return "must be " + bounds + " (got " + s + ")";
        return "";
      },
      "INT", "whole_number");
}

}  // namespace hopslope::sweep

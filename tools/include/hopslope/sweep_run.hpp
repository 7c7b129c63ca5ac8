#pragma once
// hopslope sweep: running a plan (in parallel, sharded, resumable), merging record logs,
// and publishing the results folder with its maps (docs/sweeps.md).
#include <atomic>
#include <string>
#include <vector>

#include "hopslope/sweep.hpp"

namespace hopslope::sweep {

struct SweepArgs {
  std::string spec;
  std::vector<std::string> engines;  // replaces the spec's engine axis
  std::vector<std::string> plugins;  // --plugin, as given (run_sweep_command loads them)
  // The built-in engines and those of --plugin (owned by main()); nullptr = built-in.
  const EngineSet* engine_set = nullptr;
  int jobs = 0;                      // 0 = all cores
  int shard_k = 1, shard_n = 1;      // --shard K/N (1-based)
  std::string shard_text;
  std::string out;                   // the sweep folder; empty = results on stdout only
  bool resume = false;
  bool json = false;
  bool yes = false;
  bool plots = true;
  std::string plot_x, plot_y;
  const std::atomic<int>* stop = nullptr;
};
int cmd_sweep(SweepArgs a);

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool allow_missing = false;
  bool plots = true;
  std::string plot_x, plot_y;
  const std::atomic<int>* stop = nullptr;
};
int cmd_sweep_merge(const MergeArgs& a);

struct PlotArgs {
  std::string dir;  // a results folder (or a sweep folder: its results/)
  std::string plot_x, plot_y;
  const std::atomic<int>* stop = nullptr;
};
int cmd_sweep_plot(const PlotArgs& a);

// "K/N" -> k, n; throws ParamError("--shard", ...).
void parse_shard(const std::string& text, int& k, int& n);

}  // namespace hopslope::sweep

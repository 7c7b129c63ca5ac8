#pragma once
// hopslope sweep: running a plan (in parallel, sharded, resumable), merging record logs,
// and publishing the results folder with its maps (docs/sweeps.md).
#include <atomic>
#include <string>
#include <vector>

#include "hopslope/isolation.hpp"
#include "hopslope/sweep.hpp"

namespace hopslope::sweep {

struct SweepArgs {
  std::string spec;
  std::vector<std::string> engines;  // replaces the spec's engine axis
  std::string controller;            // --controller: every case runs it ("" = the spec's)
  std::vector<std::string> plugins;  // --plugin, as given (run_sweep_command loads them)
  // The built-in engines and those of --plugin (owned by main()); nullptr = built-in.
  const EngineSet* engine_set = nullptr;
  // The built-in controllers and those of --plugin (owned by main()); nullptr = built-in.
  const ControllerSet* controller_set = nullptr;
  int jobs = 0;                      // 0 = all cores
  int shard_k = 1, shard_n = 1;      // --shard K/N (1-based)
  std::string shard_text;
  std::string out;                   // the sweep folder; empty = results on stdout only
  bool resume = false;
  bool dry_run = false;              // --dry-run: print the plan and an estimated time, write nothing
  bool json = false;
  bool yes = false;
  bool plots = true;
  std::string plot_x, plot_y;
  const std::atomic<int>* stop = nullptr;
  // --isolate: which engines run each case in a worker process (isolation.hpp); a worker
  // that dies or hangs is a crashed / exited / timed_out record and the sweep goes on.
  IsolateMode isolate = IsolateMode::plugins;
  std::string isolate_text;          // as given; parsed by cmd_sweep
  // --case-timeout: a worker's wall-time limit per case, seconds; < 0 = the default
  // (default_case_timeout_s of the case's samples), 0 = none.
  double case_timeout_s = -1;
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

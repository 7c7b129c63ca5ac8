#pragma once
// The hopslope subcommands. Each returns the process exit status; bad input is
// reported by throwing ParamError (exit 2, nothing written), a failure to publish by
// OutputError (exit 1, nothing written), a signal by Interrupted (exit 128 + signal).
#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopslope/controller.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/output.hpp"
#include "hopslope/run_plan.hpp"
#include "hopslope/plugin.hpp"

namespace hopslope {
struct RunHooks;  // hopslope/batch.hpp
}  // namespace hopslope

namespace hopslope::cli {

struct CommonArgs {
  std::string scenario = "slope30";
  std::vector<std::string> sets;  // key=value overrides, in order
  bool json = false;
  std::string out;                // output directory, empty = none
  bool plots = true;              // with --out, also write PNG plots
  std::string plot_format = "png";  // --plot-format png | svg | pdf
  std::string trajectory_format = "csv";  // --trajectory-format csv | hdf5 (run, compare, paper)
  int jobs = 0;                   // 0 = all cores
  bool yes = false;               // --yes: run more than kMaxSamplesUnconfirmed samples
  const std::atomic<int>* stop = nullptr;  // set by SIGINT/SIGTERM (the signal number)
  // The built-in engines and those loaded with --plugin (main() owns them); nullptr = built-in.
  const EngineSet* engines = nullptr;
  // The built-in controllers and those of --plugin (main() owns them); nullptr = built-in.
  const ControllerSet* controllers = nullptr;
  std::vector<std::string> plugins;         // --plugin, as given (main() loads them)
  std::vector<std::string> argv;            // the command line (provenance of the files written)
  const RunHooks* run_hooks = nullptr;      // compare in a worker process: its supervisor's (isolation.hpp)
};

// The provenance block of a file hopslope writes ("provenance" in its JSON): the schema id
// (`schema`, e.g. "hopslope-run-1", docs/schema/), hopslope's version, the commit it was
// built from (at configure time; "unknown" outside a git checkout), the UTC date, the host
// and the command line. Two runs of the same command differ only here.
nlohmann::json provenance_json(const CommonArgs& c, const std::string& schema);
// The part of it that a file's content determines: the schema id, hopslope's version and the
// build's commit, without the date, host and command line (a sweep's results.csv, which is
// the same from one run, from shards merged or from a resume).
nlohmann::json build_provenance(const std::string& schema);

inline const EngineSet& engines_of(const CommonArgs& c) {
  return c.engines != nullptr ? *c.engines : EngineSet::builtin();
}
inline const ControllerSet& controllers_of(const CommonArgs& c) {
  return c.controllers != nullptr ? *c.controllers : ControllerSet::builtin();
}

struct RunArgs {
  CommonArgs common;
  std::string engine = "core";
  std::string control;            // empty = the scenario's
  std::string controller;         // empty = the scenario's (Scenario::controller)
};
int cmd_run(const RunArgs& a);

// What every command checks before its first run (each engine of the plan exists and takes
// its scenario's settings, no setting names an engine outside the run, no run too long
// without --yes), then its result folder (--out; nullptr without). Throws ParamError.
// The Python bindings check their runs with it too.
std::unique_ptr<ResultFolder> prepare_output(const CommonArgs& c, const RunPlan& plan);

struct PaperArgs {
  CommonArgs common;
  std::string engine = "core";
  std::vector<double> tilts_deg{0.0, 0.003, 0.006, 0.012, 0.1, 1.0, 5.0};
};
int cmd_paper(const PaperArgs& a);

struct CompareArgs {
  CommonArgs common;
  std::vector<std::string> engines;  // empty = all built
  std::vector<double> tilts_deg{0.0, 0.006, 0.1, 1.0};
  // --controllers (or one --controller): the controller x engine x slope table instead of
  // the engine x mode table; --slopes: its slopes (default: the scenario's).
  std::vector<std::string> controllers;
  std::string controller;
  std::vector<double> slopes_deg;
};
int cmd_compare(const CompareArgs& a);

// hopslope bench: steps/s and real-time factor per engine and case; --accuracy adds the
// dt sweep (tools/src/cmd_bench.cpp, bench/README.md).
struct BenchArgs {
  CommonArgs common;
  std::vector<std::string> engines;  // empty = all built
  bool accuracy = false;
  std::vector<double> dts_s{5e-6, 1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 1e-3};
  int repeat = 1;                    // best of N timings
  bool quick = false;                // --quick: 0.5 s runs, a tenth of the batch steps (a first look)
};
int cmd_bench(const BenchArgs& a);

// hopslope plot DIR: the plots and report.html of a result folder (run, compare, paper or
// sweep) drawn again from its data; the folder is published again whole (its data files
// unchanged, byte for byte). Exit 0, 3 when a plot failed (PLOTS-FAILED.txt), 2 for a
// folder that is not a hopslope result.
struct PlotArgs {
  std::string dir;
  std::string plot_format = "png";
  const std::atomic<int>* stop = nullptr;
};
int cmd_plot(const PlotArgs& a);

// Runs a plot script of share/hopslope with `args` (no shell), unless --no-plots.
void run_plot_script(const CommonArgs& c, const std::string& script, const std::vector<std::string>& args);

// hopslope conformance: the conformance suite (hopslope/conformance.hpp) on one engine,
// built in or from a plugin, with the tolerances it declares (tools/src/cmd_conformance.cpp).
struct ConformanceArgs {
  CommonArgs common;
  std::string engine;                // empty: the engine of the one --plugin
  std::vector<std::string> checks;   // empty = all
};
int cmd_conformance(const ConformanceArgs& a);

// The plugin folder of this binary's install: <bindir>/../lib/hopslope/plugins.
std::string install_plugin_dir();
// Loads each of `specs` (--plugin) into `plugins` and `engines` (and its controller into
// `controllers`, when given; without, a plugin must provide an engine), then, for each engine
// name in `wanted` that is neither built in nor loaded, libhopslope_<name>.so from the
// search path if there is one. Returns the engines loaded, in order. Throws ParamError.
std::vector<std::string> load_plugins(const std::vector<std::string>& specs, const std::vector<std::string>& wanted,
                                      PluginSet& plugins, EngineSet& engines, ControllerSet* controllers = nullptr);

int cmd_params(const CommonArgs& c);
int cmd_engines(const CommonArgs& c);
// hopslope controllers: every controller (built in and --plugin) and its settings.
int cmd_controllers(const CommonArgs& c);

}  // namespace hopslope::cli

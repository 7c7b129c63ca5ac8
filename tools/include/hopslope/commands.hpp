#pragma once
// The hopslope subcommands. Each returns the process exit status; bad input is
// reported by throwing ParamError (exit 2, nothing written), a failure to publish by
// OutputError (exit 1, nothing written), a signal by Interrupted (exit 128 + signal).
#include <atomic>
#include <string>
#include <vector>

namespace hopslope::cli {

struct CommonArgs {
  std::string scenario = "slope30";
  std::vector<std::string> sets;  // key=value overrides, in order
  bool json = false;
  std::string out;                // output directory, empty = none
  bool plots = true;              // with --out, also write PNG plots
  int jobs = 0;                   // 0 = all cores
  bool yes = false;               // --yes: run more than kMaxSamplesUnconfirmed samples
  const std::atomic<int>* stop = nullptr;  // set by SIGINT/SIGTERM (the signal number)
};

struct RunArgs {
  CommonArgs common;
  std::string engine = "core";
  std::string control;            // empty = the scenario's
};
int cmd_run(const RunArgs& a);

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
};
int cmd_bench(const BenchArgs& a);

// Runs a plot script of share/hopslope with `args` (no shell), unless --no-plots.
void run_plot_script(const CommonArgs& c, const std::string& script, const std::vector<std::string>& args);

int cmd_params();
int cmd_engines();

}  // namespace hopslope::cli

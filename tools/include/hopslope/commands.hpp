#pragma once
// The hopslope subcommands. Each returns the process exit status; bad input is
// reported by throwing ParamError (exit 2, nothing written).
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

int cmd_params();
int cmd_engines();

}  // namespace hopslope::cli

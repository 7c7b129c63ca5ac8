#pragma once
// Machine-readable and readable forms of run results: JSON, CSV, Markdown, text.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopslope/runner.hpp"

namespace hopslope {

nlohmann::json params_json(const Scenario& sc);
nlohmann::json run_json(const RunResult& r);
// Trajectory CSV: one row per recorded sample, with a header line.
std::string trajectory_csv(const RunResult& r);
// One CSV row per run (the summary metrics), with a header line.
std::string summary_csv(const std::vector<RunResult>& runs, const std::vector<std::string>& labels);

std::string format_length(double meters);  // "79.0 cm", "2.25 cm", "13.0 um"

// Writes files atomically: each to a temporary name, then renamed into place; on any
// failure nothing is left behind. Creates `dir` if needed.
class OutputDir {
 public:
  explicit OutputDir(std::string dir);
  void add(const std::string& name, const std::string& contents);
  // Writes every added file; throws std::runtime_error (and removes partial files) on failure.
  void commit() const;
  const std::string& path() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> files_;
};

// Runs tools/plot.py with Debian's python3 to turn CSVs into PNGs. Returns false (and
// prints why) if python3 or matplotlib is missing; the data files are written anyway.
bool make_plots(const std::string& kind, const std::string& out_dir, double slope_deg,
                const std::vector<std::string>& csv_files);

}  // namespace hopslope

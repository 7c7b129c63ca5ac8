#pragma once
// Machine-readable and readable forms of run results: JSON, CSV, Markdown, text.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "hopslope/run_plan.hpp"
#include "hopslope/runner.hpp"

namespace hopslope {

// One field of a run's outputs: a metric (the metric table, HOPSLOPE_RUN_METRICS in
// metrics.hpp) or a field of the run itself (engine, status, ...). This table drives the
// top-level keys of run.json, the columns of summary.csv and of a sweep's results.csv.
struct ResultField {
  const char* key;
  const char* unit;
  const char* doc;
  // The value as run.json writes it (null where the run has none); nullptr: a column
  // derived from run.json's other keys, in no run.json (from_json says how).
  nlohmann::json (*value)(const RunResult&);
  int summary_col;  // position among summary.csv's columns (after "label"); 0: not there
  int sweep_col;    // position among results.csv's columns (after case, id, the axes); 0: not there
  // The column's value read back from a run.json (a sweep reads its cases' results so);
  // nullptr: the top-level key `key`.
  nlohmann::json (*from_json)(const nlohmann::json& run) = nullptr;
};
const std::vector<ResultField>& result_fields();
// The fields of summary.csv (by summary_col) or of a sweep's results.csv (by sweep_col), in order.
std::vector<const ResultField*> summary_columns();
std::vector<const ResultField*> sweep_columns();
// A field's value from a run.json: from_json, or the top-level key (null if absent).
nlohmann::json field_of(const ResultField& f, const nlohmann::json& run);

nlohmann::json params_json(const Scenario& sc);
nlohmann::json run_json(const RunResult& r);
// Trajectory CSV: one row per recorded sample, with a header line.
std::string trajectory_csv(const RunResult& r);
// One CSV row per run (the summary metrics), with a header line.
std::string summary_csv(const std::vector<RunResult>& runs, const std::vector<std::string>& labels);

std::string format_length(double meters);  // "79.0 cm", "2.25 cm", "13.0 um"

// ---- The readable reports of the commands: text tables and Markdown. ----

// `hopslope run`: the metrics of one run as lines of text. `written` lists the files of
// --out (empty: none).
std::string run_text(const RunResult& r, const std::string& written);

// The runs `hopslope compare` plans and its report reads, by key.
struct CompareRuns {
  Scenario scenario;                   // as given (alpha0, control, ...)
  std::vector<std::string> engines;
  std::vector<double> tilts_deg;       // the no-control alpha0 sweep
  std::vector<std::string> mu_k_engines;  // engines that also run with their mu = mu_kinetic
  std::vector<std::pair<ControlMode, double>> paper_drift_m;  // the paper's drift per mode (scenarios/paper.json)
  static constexpr ControlMode kModes[] = {ControlMode::none, ControlMode::step1, ControlMode::both};
  static constexpr ControlMode kMuKModes[] = {ControlMode::none, ControlMode::both};

  RunKey mode_run(const std::string& engine, ControlMode mode) const {
    return {engine, mode, scenario.initial.tilt_deg, ""};
  }
  RunKey tilt_run(const std::string& engine, double tilt_deg) const { return {engine, ControlMode::none, tilt_deg, ""}; }
  RunKey mu_k_run(const std::string& engine, ControlMode mode) const {
    return {engine, mode, scenario.initial.tilt_deg, "mu_k"};
  }
  // Every run of the report with its label, in the order of runs.json and summary.csv.
  std::vector<std::pair<std::string, RunKey>> labelled_runs() const;
};
std::string compare_text(const CompareRuns& c, const RunPlan& plan);
// report.md: the command line, the text, the plots, every engine setting and parameter.
// plot_ext: ".png", ".svg" or ".pdf" for the plots drawn, "" with --no-plots (no image links);
// trajectory_ext: ".csv" or ".h5".
std::string compare_markdown(const CompareRuns& c, const RunPlan& plan, const std::string& command_line,
                             const std::string& text, const std::string& plot_ext, const std::string& trajectory_ext);

// The runs of `hopslope paper`: the scenario set's rows (each with the paper's drift) and
// the alpha0 sweep of each row.
struct PaperRow {
  std::string label, title;
  double paper_drift_m = 0.0;
  RunKey key;
};
struct PaperRuns {
  std::string engine;
  std::vector<PaperRow> rows;
  std::vector<double> tilts_deg;
  static RunKey tilt_run(const PaperRow& row, double tilt_deg) {
    RunKey k = row.key;
    k.tilt_deg = tilt_deg;
    return k;
  }
  const PaperRow* row(const std::string& label) const;
};
// The reductions of the paper's section V, each against the baseline the paper uses for it:
// step 1 against no control ("a 97% decrease", Fig. 2 -> Fig. 3) and both steps against
// step 1 ("99.9% less than if only step 1 is applied", Fig. 3 -> Fig. 4), then both
// against none as an extra row the paper does not state. Each is given three ways: from the
// paper's own drifts (the rows' paper_drift_m), on hopslope's compensator rows (step1,
// both, none at the same alpha0) and on hopslope's rows of the paper's own runs ((a), (b),
// (c)). A percentage is 100 (|d| - |d_base|) / |d_base|; NaN where a row is missing, a run
// did not end healthy or the baseline drift is 0.
struct PaperReduction {
  std::string comparison;  // "step1 vs none", "both vs step1", "both vs none"
  std::string paper_says;  // the paper's words, or "" for the extra row
  bool extra = false;      // not a comparison the paper makes
  double paper_pct = 0.0;  // from the paper's drifts
  std::string rows, paper_rows;  // "step1 vs none", "(b) vs (a)"
  double hopslope_pct = 0.0, hopslope_paper_rows_pct = 0.0;
};
std::vector<PaperReduction> paper_reductions(const PaperRuns& p, const RunPlan& plan);
std::string paper_text(const PaperRuns& p, const RunPlan& plan);
nlohmann::json paper_json(const PaperRuns& p, const RunPlan& plan);

// One CSV field as RFC 4180 writes it: quoted (quotes doubled) when it holds a comma, a
// quote or a line break.
std::string csv_field(std::string_view text);

// A boolean in every CSV hopslope writes (summary.csv, a sweep's results.csv, the
// trajectories' stance): "1" or "0". Numeric, so that numpy's loadtxt/genfromtxt, awk and a
// spreadsheet read it as a number and a column's mean is a fraction (e.g. of runs that fell);
// pandas reads it as an integer column. JSON keeps true/false.
const char* csv_bool(bool value);

// The leading comment lines of every CSV hopslope writes: one "# key: value" line per key of
// PROVENANCE (an object: strings as they are, with line breaks as spaces; anything else as
// compact JSON), in the object's key order. pandas (`comment='#'`) and numpy's genfromtxt /
// loadtxt (comments='#', their default) skip them; Python's csv module needs the lines
// filtered first (`csv.DictReader(l for l in f if not l.startswith('#'))`).
std::string csv_provenance(const nlohmann::json& provenance);

}  // namespace hopslope

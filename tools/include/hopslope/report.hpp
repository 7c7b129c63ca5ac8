#pragma once
// Machine-readable and readable forms of run results: JSON, CSV, Markdown, text.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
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

// One CSV field as RFC 4180 writes it: quoted (quotes doubled) when it holds a comma, a
// quote or a line break.
std::string csv_field(std::string_view text);

}  // namespace hopslope

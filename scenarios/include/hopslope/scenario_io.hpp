#pragma once
// Scenarios as files: each scenario is written once, as JSON under scenarios/, and
// embedded in the binary at build time so that every tool, test and benchmark loads
// the same definition. A path (anything ending in .json) loads that file instead.
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hopslope/params.hpp"

namespace hopslope {

// Text from a file or the command line as it may appear in a one-line message: control
// characters shown as '?', at most `max` bytes (then "...").
std::string printable(std::string_view s, std::size_t max = 200);

// Names of the embedded scenarios and scenario sets.
std::vector<std::string> builtin_scenarios();

// Loads a single scenario by built-in name or path. Throws ParamError("scenario", ...)
// for an unknown name, a file that is missing, not a regular file or larger than
// kMaxScenarioBytes; ParamError("scenario FILE", "line L, column C: reason") for a syntax
// error; ParamError(key, ...) for a bad key, type or value. Every message is one line.
// The result is validated.
Scenario load_scenario(const std::string& name_or_path);

inline constexpr std::size_t kMaxScenarioBytes = 1 << 20;

// The same from text already in memory (`source` names it in messages).
Scenario parse_scenario(const std::string& source, const std::string& text);

// Applies "key=value" overrides in order, then validates.
void apply_overrides(Scenario& sc, const std::vector<std::string>& assignments);

// A scenario set (like "paper"): named runs over a base scenario.
struct ScenarioRun {
  std::string label;
  std::string title;
  double paper_drift_m = 0.0;  // what the paper reports, NaN if nothing
  Scenario scenario;
};
struct ScenarioSet {
  std::string name;
  std::string description;
  std::vector<ScenarioRun> runs;
};
// Overrides are applied to every run after the run's own parameters.
ScenarioSet load_scenario_set(const std::string& name_or_path, const std::vector<std::string>& overrides = {});
ScenarioSet parse_scenario_set(const std::string& source, const std::string& text,
                               const std::vector<std::string>& overrides = {});

}  // namespace hopslope

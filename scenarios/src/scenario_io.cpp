#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "hopslope/scenario_io.hpp"

namespace hopslope {
namespace detail {
const std::vector<std::pair<std::string_view, std::string_view>>& embedded_scenarios();
}

namespace {

using nlohmann::json;

bool is_path(const std::string& s) {
  return s.find('/') != std::string::npos || (s.size() > 5 && s.substr(s.size() - 5) == ".json");
}

json read_json(const std::string& name_or_path) {
  std::string text;
  if (is_path(name_or_path)) {
    std::ifstream in(name_or_path);
    if (!in) throw ParamError("scenario", "cannot open file '" + name_or_path + "'");
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  } else {
    for (const auto& [name, body] : detail::embedded_scenarios())
      if (name == name_or_path) text = std::string(body);
    if (text.empty()) {
      std::string list;
      for (const auto& [name, body] : detail::embedded_scenarios()) list += (list.empty() ? "" : ", ") + std::string(name);
      throw ParamError("scenario", "unknown scenario '" + name_or_path + "' (built in: " + list + "; or a path to a .json file)");
    }
  }
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw ParamError("scenario", "'" + name_or_path + "' is not valid JSON: " + e.what());
  }
}

std::string value_text(const std::string& key, const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return v.dump();
  throw ParamError(key, "must be a number or a string in the scenario file");
}

void apply_params(Scenario& sc, const json& params) {
  if (!params.is_object()) throw ParamError("params", "must be a JSON object of key: value");
  for (const auto& [key, value] : params.items()) set_param(sc, key, value_text(key, value));
}

void check_keys(const json& j, std::initializer_list<std::string_view> allowed, const std::string& where) {
  if (!j.is_object()) throw ParamError("scenario", where + " must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    bool ok = false;
    for (auto a : allowed) ok = ok || key == a;
    if (!ok) throw ParamError(key, "unknown key in " + where);
  }
}

Scenario scenario_from_json(const json& j, const std::string& source) {
  check_keys(j, {"name", "description", "params"}, "scenario '" + source + "'");
  Scenario sc;
  sc.name = j.value("name", source);
  sc.description = j.value("description", "");
  if (j.contains("params")) apply_params(sc, j.at("params"));
  validate(sc);
  return sc;
}

}  // namespace

std::vector<std::string> builtin_scenarios() {
  std::vector<std::string> names;
  for (const auto& [name, body] : detail::embedded_scenarios()) names.emplace_back(name);
  return names;
}

Scenario load_scenario(const std::string& name_or_path) {
  const json j = read_json(name_or_path);
  if (j.contains("runs"))
    throw ParamError("scenario", "'" + name_or_path + "' is a scenario set; use 'hopslope paper' or a single scenario");
  return scenario_from_json(j, name_or_path);
}

void apply_overrides(Scenario& sc, const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ParamError(a, "an override must be written key=value");
    set_param(sc, a.substr(0, eq), a.substr(eq + 1));
  }
  validate(sc);
}

ScenarioSet load_scenario_set(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  const json j = read_json(name_or_path);
  check_keys(j, {"name", "description", "base", "runs"}, "scenario set '" + name_or_path + "'");
  if (!j.contains("runs") || !j.at("runs").is_array())
    throw ParamError("runs", "a scenario set needs an array 'runs'");
  ScenarioSet set;
  set.name = j.value("name", name_or_path);
  set.description = j.value("description", "");
  const std::string base = j.value("base", "slope30");
  for (const json& r : j.at("runs")) {
    check_keys(r, {"label", "title", "paper_drift_m", "params"}, "a run of '" + set.name + "'");
    ScenarioRun run;
    run.label = r.value("label", "");
    run.title = r.value("title", "");
    run.paper_drift_m = r.contains("paper_drift_m") ? r.at("paper_drift_m").get<double>()
                                                    : std::numeric_limits<double>::quiet_NaN();
    run.scenario = load_scenario(base);
    run.scenario.name = set.name + "/" + run.label;
    if (r.contains("params")) apply_params(run.scenario, r.at("params"));
    apply_overrides(run.scenario, overrides);
    set.runs.push_back(std::move(run));
  }
  return set;
}

}  // namespace hopslope

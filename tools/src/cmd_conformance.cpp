// hopslope conformance: the conformance suite (hopslope/conformance.hpp, the same checks
// the ctest tests run) on one engine, built in or loaded from a plugin, with the
// tolerances it declares. Each check is printed with its measures, tolerances and result;
// the exit status is 1 if any check failed.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopslope/commands.hpp"
#include "hopslope/conformance.hpp"
#include "hopslope/output.hpp"
#include "hopslope/plugin.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope::cli {

int cmd_conformance(const ConformanceArgs& a) {
  const EngineSet& es = engines_of(a.common);
  if (a.engine.empty()) throw ParamError("--engine", "name the engine to check (--engine E, or one --plugin P)");
  conformance::Target target = conformance::target_for(es, a.engine);
  // --set: engine settings of the engine checked only (the reference core is never changed).
  Scenario probe = load_scenario("slope30");
  for (const std::string& kv : a.common.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw ParamError("--set", "'" + kv + "' must be written <engine>.<key>=value");
    const std::string key = kv.substr(0, eq);
    if (key.rfind(a.engine + ".", 0) != 0)
      throw ParamError("--set", "'" + key + "' is not a setting of engine '" + a.engine + "' (conformance takes <engine>.<key>=value only)");
    set_param(probe, key, kv.substr(eq + 1));
    target.settings.emplace_back(key, kv.substr(eq + 1));
  }
  std::vector<const conformance::Check*> selected;
  for (const std::string& name : a.checks) {
    const conformance::Check* c = conformance::find_check(name);
    if (c == nullptr) {
      std::string list;
      for (const conformance::Check& k : conformance::checks()) list += (list.empty() ? "" : ", ") + std::string(k.name);
      throw ParamError("--check", "unknown check '" + name + "' (checks: " + list + ")");
    }
    selected.push_back(c);
  }
  if (selected.empty())
    for (const conformance::Check& c : conformance::checks()) selected.push_back(&c);
  if (es.find("core") == nullptr) throw ParamError("engine", "the conformance suite needs the built-in engine 'core' as its reference");

  // The engine must start at all (a plugin's factory that throws is bad input, exit 2).
  es.create(a.engine, make_model(probe));
  const std::string& origin = es.origin(a.engine);
  std::vector<conformance::CheckResult> results;
  std::size_t passed = 0, skipped = 0;  // a skipped check counts as passed
  for (std::size_t i = 0; i < selected.size(); ++i) {
    std::fprintf(stderr, "[%zu/%zu] %s %s\n", i + 1, selected.size(), a.engine.c_str(), selected[i]->name);
    throw_if_stopped(a.common.stop);
    results.push_back(conformance::run_check(*selected[i], target));
    passed += results.back().passed() ? 1 : 0;
    skipped += results.back().skipped.empty() ? 0 : 1;
  }
  throw_if_stopped(a.common.stop);
  const bool all = passed == results.size();

  if (a.common.json) {
    nlohmann::json checks = nlohmann::json::array();
    for (std::size_t i = 0; i < results.size(); ++i) {
      const conformance::CheckResult& r = results[i];
      nlohmann::json measures = nlohmann::json::array();
      for (const conformance::Measure& m : r.measures)
        measures.push_back({{"quantity", m.quantity}, {"value", m.value}, {"tolerance", m.tolerance}, {"passed", m.passed}});
      checks.push_back({{"name", r.name}, {"what", selected[i]->what}, {"passed", r.passed()}, {"measures", measures},
                        {"failures", r.failures}, {"skipped", r.skipped}});
    }
    nlohmann::json settings = nlohmann::json::object();
    for (const auto& [key, value] : target.settings) settings[key] = value;
    const nlohmann::json j = {{"engine", a.engine},
                              {"settings", settings},
                              {"origin", origin.empty() ? "built-in" : origin},
                              {"plugin_abi", HOPSLOPE_PLUGIN_ABI_VERSION},
                              {"passed", all},
                              {"checks_passed", passed},
                              {"checks_run", results.size()},
                              {"checks_skipped", skipped},
                              {"checks", checks}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "Conformance of engine '" << a.engine << "' (" << (origin.empty() ? "built in" : "plugin " + origin)
              << "), with the tolerances it declares; a measure passes when |value| <= tolerance.\n";
    for (const auto& [key, value] : target.settings) std::cout << "Setting " << key << " = " << value << " in every run of it.\n";
    std::cout << "\n";
    char line[512];
    for (std::size_t i = 0; i < results.size(); ++i) {
      const conformance::CheckResult& r = results[i];
      std::cout << (!r.skipped.empty() ? "SKIP " : r.passed() ? "PASS " : "FAIL ") << r.name << "  (" << selected[i]->what << ")\n";
      if (!r.skipped.empty()) std::cout << "       skipped: " << r.skipped << "\n";
      for (const conformance::Measure& m : r.measures) {
        std::snprintf(line, sizeof line, "       %-42s %13.6g  tolerance %-10.3g %s\n", m.quantity.c_str(), m.value,
                      m.tolerance, m.passed ? "ok" : "FAILED");
        std::cout << line;
      }
      for (const std::string& f : r.failures) std::cout << "       failed: " << f << "\n";
    }
    std::cout << "\n" << passed << " of " << results.size() << " checks passed"
              << (skipped == 0 ? "" : " (" + std::to_string(skipped) + " skipped: not applicable)") << (all ? "" : "; FAILED") << "\n";
  }
  return all ? 0 : 1;
}

}  // namespace hopslope::cli

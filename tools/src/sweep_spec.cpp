// Sweep specs: the file format (docs/sweeps.md), its checks, and the expansion into a plan.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <map>
#include <set>
#include <string_view>

#include "hopslope/engine.hpp"
#include "hopslope/json_input.hpp"
#include "hopslope/read_file.hpp"
#include "hopslope/report.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/sweep.hpp"

#ifndef HOPSLOPE_VERSION
#define HOPSLOPE_VERSION "unknown"
#endif

namespace hopslope::sweep {

using nlohmann::json;

const char* program_version() { return HOPSLOPE_VERSION; }

std::string content_hash(std::string_view text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

constexpr std::size_t kMaxSpecBytes = 1 << 20;

struct SpecError {
  std::string where;
  const EngineSet* engines = &EngineSet::builtin();  // the engines a key or the engine axis may name
  const ControllerSet* controllers = &ControllerSet::builtin();  // the controllers a key may name
  [[noreturn]] void operator()(const std::string& why) const { throw ParamError(where, why); }
};

std::string read_spec_file(const std::string& path, const SpecError& fail) {
  std::string text;
  const ReadFailure f = read_regular_file(path, text, {.max_bytes = kMaxSpecBytes});
  switch (f.kind) {
    case ReadFailure::none: return text;
    case ReadFailure::open: fail(std::string("cannot open: ") + std::strerror(f.err));
    case ReadFailure::not_regular: fail("not a regular file");
    case ReadFailure::too_large: fail("larger than 1 MiB");
    case ReadFailure::read: break;
  }
  fail(std::string("cannot read: ") + std::strerror(f.err));
}

std::string value_text(const json& v, const SpecError& fail, const std::string& what) {
  if (v.is_number()) return format_double(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  fail(what + ": must be a number or a string");
}

double number(const json& v, const SpecError& fail, const std::string& what) {
  if (!v.is_number()) fail(what + ": must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(what + ": must be finite");
  return d;
}

void only_keys(const json& obj, const std::set<std::string>& allowed, const SpecError& fail, const std::string& what) {
  for (const auto& [k, v] : obj.items()) {
    if (allowed.count(k) == 0) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(what + "unknown key '" + printable(k) + "' (allowed: " + list + ")");
    }
  }
}

bool is_param_key(const std::string& key, const EngineSet& engines, const ControllerSet& controllers) {
  for (const ParamInfo& p : param_table())
    if (key == p.key) return true;
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == key.size()) return false;
  // An engine's setting, or a built-in controller's ("<controller>.<key>").
  return engines.find(key.substr(0, dot)) != nullptr || controllers.find(key.substr(0, dot)) != nullptr;
}

void check_axis_key(const std::string& key, const SpecError& fail, const std::string& what) {
  if (key == "engine") return;
  if (is_param_key(key, *fail.engines, *fail.controllers)) return;
  const std::size_t dot = key.find('.');
  if (dot != std::string::npos)
    fail(what + "'" + printable(key) + "' is not a parameter: no engine '" + printable(key.substr(0, dot)) +
         "' or controller of that name is built into this binary or loaded with --plugin ('hopslope engines', "
         "'hopslope controllers')");
  fail(what + "'" + printable(key) + "' is not a parameter ('hopslope params' lists them; engine settings are "
                                     "<engine>.<key>; \"engine\" is the engine axis)");
}

constexpr long long kMaxAxisValues = 1000000;

std::vector<std::string> range_values(const json& r, bool log, const SpecError& fail, const std::string& what) {
  if (!r.is_object()) fail(what + "must be an object {\"from\": a, \"to\": b, \"count\": n}");
  only_keys(r, {"from", "to", "count"}, fail, what);
  for (const char* k : {"from", "to", "count"})
    if (!r.contains(k)) fail(what + "missing \"" + k + "\"");
  const double a = number(r["from"], fail, what + "from");
  const double b = number(r["to"], fail, what + "to");
  const double n = number(r["count"], fail, what + "count");
  if (n != std::floor(n) || n < 0 || n > kMaxAxisValues) fail(what + "count: must be an integer in [0, 1e6]");
  if (n == 0) fail(what + "count is 0: the axis is empty");
  if (log && !(a > 0.0 && b > 0.0)) fail(what + "a log range needs from > 0 and to > 0");
  const long long count = static_cast<long long>(n);
  std::vector<std::string> out;
  for (long long i = 0; i < count; ++i) {
    const double f = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
    double v = log ? a * std::pow(b / a, f) : a + (b - a) * f;
    if (i == count - 1 && count > 1) v = b;  // the end point exactly as written
    // Rounded to 15 significant digits, so that lin 0.3..1.0 in 8 steps gives 0.4 rather
    // than the 0.39999999999999997 of the arithmetic: the value a reader expects, exactly.
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    out.push_back(format_double(std::strtod(buf, nullptr)));
  }
  return out;
}

Axis parse_axis(const json& a, std::size_t i, const SpecError& fail) {
  const std::string what = "axes[" + std::to_string(i) + "]: ";
  if (!a.is_object()) fail(what + "must be an object with \"key\" and one of \"values\", \"lin\", \"log\"");
  only_keys(a, {"key", "values", "lin", "log", "also"}, fail, what);
  if (!a.contains("key") || !a["key"].is_string()) fail(what + "needs \"key\": a parameter name");
  Axis ax;
  ax.key = a["key"].get<std::string>();
  const std::string w = what + "'" + printable(ax.key) + "': ";
  check_axis_key(ax.key, fail, what);
  const int forms = static_cast<int>(a.contains("values")) + static_cast<int>(a.contains("lin")) +
                    static_cast<int>(a.contains("log"));
  if (forms != 1) fail(w + "needs exactly one of \"values\", \"lin\", \"log\"");
  if (a.contains("values")) {
    if (!a["values"].is_array()) fail(w + "\"values\" must be a list");
    for (const json& v : a["values"]) ax.values.push_back(value_text(v, fail, w + "value"));
    if (ax.values.empty()) fail(w + "\"values\" is empty: the axis is empty");
  } else if (a.contains("lin")) {
    ax.values = range_values(a["lin"], false, fail, w + "lin: ");
  } else {
    ax.values = range_values(a["log"], true, fail, w + "log: ");
  }
  if (a.contains("also")) {
    if (!a["also"].is_object()) fail(w + "\"also\" must be an object {\"key\": factor}");
    if (ax.key == "engine") fail(w + "\"also\" needs a numeric axis");
    for (const auto& [k, v] : a["also"].items()) {
      check_axis_key(k, fail, w + "also: ");
      if (k == "engine") fail(w + "also: \"engine\" is not a parameter");
      ax.also.emplace_back(k, number(v, fail, w + "also: " + k));
    }
  }
  return ax;
}

Sampling parse_sampling(const json& s, const SpecError& fail) {
  const std::string what = "sample: ";
  if (!s.is_object()) fail(what + "must be an object");
  only_keys(s, {"method", "count", "seed", "axes"}, fail, what);
  Sampling out;
  if (!s.contains("method") || !s["method"].is_string()) fail(what + "needs \"method\": \"random\" or \"lhs\"");
  out.method = s["method"].get<std::string>();
  if (out.method != "random" && out.method != "lhs")
    fail(what + "method: '" + printable(out.method) + "' is neither \"random\" nor \"lhs\"");
  const double count = s.contains("count") ? number(s["count"], fail, what + "count") : -1.0;
  if (count != std::floor(count) || count < 1 || count > 1e7) fail(what + "count: must be an integer in [1, 1e7]");
  out.count = static_cast<long long>(count);
  const double seed = s.contains("seed") ? number(s["seed"], fail, what + "seed") : 0.0;
  if (seed != std::floor(seed) || seed < 0 || seed > 9007199254740992.0)
    fail(what + "seed: must be an integer in [0, 2^53]");
  out.seed = static_cast<std::uint64_t>(seed);
  if (!s.contains("axes") || !s["axes"].is_array()) fail(what + "needs \"axes\": a list");
  std::size_t i = 0;
  for (const json& a : s["axes"]) {
    const std::string w = what + "axes[" + std::to_string(i++) + "]: ";
    if (!a.is_object()) fail(w + "must be an object {\"key\", \"from\", \"to\", \"scale\"}");
    only_keys(a, {"key", "from", "to", "scale"}, fail, w);
    if (!a.contains("key") || !a["key"].is_string()) fail(w + "needs \"key\"");
    SampledAxis ax;
    ax.key = a["key"].get<std::string>();
    check_axis_key(ax.key, fail, w);
    if (ax.key == "engine") fail(w + "\"engine\" cannot be sampled; make it a grid axis");
    if (!a.contains("from") || !a.contains("to")) fail(w + "needs \"from\" and \"to\"");
    ax.from = number(a["from"], fail, w + "from");
    ax.to = number(a["to"], fail, w + "to");
    const std::string scale = a.contains("scale") ? value_text(a["scale"], fail, w + "scale") : "lin";
    if (scale != "lin" && scale != "log") fail(w + "scale: must be \"lin\" or \"log\"");
    ax.log = scale == "log";
    if (ax.log && !(ax.from > 0.0 && ax.to > 0.0)) fail(w + "a log range needs from > 0 and to > 0");
    out.axes.push_back(ax);
  }
  if (out.axes.empty()) fail(what + "\"axes\" is empty");
  return out;
}

// FNV-1a, 64 bits.
std::uint64_t fnv1a(std::string_view s, std::uint64_t h = 14695981039346656037ULL) {
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}
std::string hex16(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The FNV-1a hash of a file's bytes (a plugin's identity), 16 hex digits.
std::string file_hash(const std::string& path) {
  std::string bytes;
  const ReadFailure f = read_regular_file(path, bytes);
  if (f.kind == ReadFailure::not_regular) throw ParamError(path, "cannot hash the plugin: not a regular file");
  if (f) throw ParamError(path, std::string("cannot read the plugin to hash it: ") + std::strerror(f.err));
  return hex16(fnv1a(bytes));
}

// splitmix64: a fixed, portable generator (the standard distributions are not portable).
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::uint64_t below(std::uint64_t n) { return next() % n; }
};

// count x axes points in [0, 1): independent uniforms, or a Latin hypercube (each axis
// cut into `count` strata, one point per stratum, strata shuffled per axis).
std::vector<std::vector<double>> unit_points(const Sampling& s) {
  Rng rng{s.seed};
  const std::size_t n = static_cast<std::size_t>(s.count), d = s.axes.size();
  std::vector<std::vector<double>> pts(n, std::vector<double>(d));
  if (s.method == "random") {
    for (auto& p : pts)
      for (double& x : p) x = rng.uniform();
    return pts;
  }
  for (std::size_t j = 0; j < d; ++j) {
    std::vector<std::size_t> perm(n);
    for (std::size_t i = 0; i < n; ++i) perm[i] = i;
    for (std::size_t i = n; i > 1; --i) std::swap(perm[i - 1], perm[rng.below(i)]);
    for (std::size_t i = 0; i < n; ++i)
      pts[i][j] = (static_cast<double>(perm[i]) + rng.uniform()) / static_cast<double>(n);
  }
  return pts;
}

// What run and compare refuse, refused in a spec too: a value twice on one axis (an engine,
// a control mode, a number: duplicated rows), an "also" that sets an axis's own key or
// another axis's (one value would silently win), two "also"s of one key, and an engine
// setting (in "set", an axis or an "also") of an engine that is not in the sweep.
void check_consistency(const Spec& spec, const SpecError& fail) {
  std::set<std::string> axis_keys;
  std::vector<std::string> engines;
  for (const Axis& a : spec.axes) {
    axis_keys.insert(a.key);
    if (a.key == "engine") engines = a.values;
    std::set<std::string> vals;
    for (const std::string& v : a.values)
      if (!vals.insert(v).second) {
        if (a.key == "engine") fail("engines: '" + printable(v) + "' is named twice");
        if (a.key == "control") fail("controls: '" + printable(v) + "' is named twice");
        fail("axis '" + printable(a.key) + "': the value " + printable(v) + " appears twice (a duplicated case)");
      }
  }
  for (const SampledAxis& a : spec.sampling.axes) axis_keys.insert(a.key);
  std::set<std::string> also_keys;
  std::vector<std::pair<std::string, std::string>> setting_keys;  // (key, where)
  for (const std::string& s : spec.sets) setting_keys.emplace_back(s.substr(0, s.find('=')), "set");
  for (const Axis& a : spec.axes) {
    setting_keys.emplace_back(a.key, "axis");
    for (const auto& [k, f] : a.also) {
      if (axis_keys.count(k) != 0)
        fail("axis '" + printable(a.key) + "': also sets '" + printable(k) + "', which is " +
             (k == a.key ? "the axis itself" : "another axis") + ": one value would silently win");
      if (!also_keys.insert(k).second) fail("axis '" + printable(a.key) + "': '" + printable(k) + "' is set by two \"also\"s");
      setting_keys.emplace_back(k, "axis '" + a.key + "': also");
    }
  }
  for (const SampledAxis& a : spec.sampling.axes) setting_keys.emplace_back(a.key, "sample axis");
  for (const auto& [k, where] : setting_keys) {
    const std::size_t dot = k.find('.');
    if (dot == std::string::npos) continue;
    const std::string e = k.substr(0, dot);
    if (std::find(engines.begin(), engines.end(), e) != engines.end()) continue;
    if (fail.controllers->find(e) != nullptr) continue;  // a controller's: checked when the cases are made
    std::string list;
    for (const std::string& x : engines) list += (list.empty() ? "" : ", ") + x;
    fail(where + ": '" + printable(k) + "' is a setting of engine '" + printable(e) +
         "', which is not in this sweep (engines: " + list + "): it would change nothing");
  }
}

}  // namespace

Spec load_spec(const std::string& path, const std::vector<std::string>& engines, const EngineSet& set,
               const ControllerSet& controllers) {
  const SpecError fail{"sweep spec '" + printable(path) + "'", &set, &controllers};
  Spec spec;
  spec.engine_set = &set;
  spec.controller_set = &controllers;
  spec.source = path;
  spec.text = read_spec_file(path, fail);
  // The scenario files' parser: line and column, 1e400, duplicate keys, NUL bytes, trailing bytes.
  const json j = parse_input_json(fail.where, spec.text, /*comments=*/true);
  if (!j.is_object()) fail("must hold one JSON object");
  only_keys(j, {"name", "question", "scenario", "set", "engines", "controls", "axes", "sample", "plot"}, fail, "");
  auto str = [&](const char* k, std::string& out) {
    if (!j.contains(k)) return;
    if (!j[k].is_string()) fail(std::string(k) + ": must be a string");
    out = j[k].get<std::string>();
  };
  str("name", spec.name);
  str("question", spec.question);
  str("scenario", spec.scenario);
  if (spec.name.empty()) fail("needs \"name\"");
  if (j.contains("set")) {
    if (!j["set"].is_object()) fail("set: must be an object {\"key\": value}");
    for (const auto& [k, v] : j["set"].items()) {
      check_axis_key(k, fail, "set: ");
      if (k == "engine") fail("set: \"engine\" is not a parameter; use \"engines\"");
      spec.sets.push_back(k + "=" + value_text(v, fail, "set: " + k));
    }
  }
  // The engine axis: --engines, else the spec's "engines", else every built engine.
  Axis engine_axis{"engine", {}, {}};
  if (!engines.empty()) {
    engine_axis.values = engines;
  } else if (j.contains("engines")) {
    if (!j["engines"].is_array()) fail("engines: must be a list of engine names");
    for (const json& e : j["engines"]) {
      if (!e.is_string()) fail("engines: must be a list of engine names");
      engine_axis.values.push_back(e.get<std::string>());
    }
    if (engine_axis.values.empty()) fail("engines: is empty: the axis is empty");
  } else {
    // Every built engine; in a spec whose axes or settings can take the hopper out of the x-z
    // plane, every one with a 3-D scene (the others would refuse those cases).
    const auto spatial = [](const std::string& k) {
      return k == "slope_heading_deg" || k == "tilt_azimuth_deg" || k == "scene_3d";
    };
    bool in_space = false;
    for (const std::string& kv : spec.sets) in_space = in_space || spatial(kv.substr(0, kv.find('=')));
    if (j.contains("axes") && j["axes"].is_array())
      for (const json& a : j["axes"])
        if (a.is_object() && a.contains("key") && a["key"].is_string()) in_space = in_space || spatial(a["key"].get<std::string>());
    for (const EngineInfo& e : set.engines())
      if (e.capabilities.three_d || !in_space) engine_axis.values.push_back(e.name);
  }
  for (const std::string& e : engine_axis.values)
    if (set.find(e) == nullptr) {
      std::string built;
      for (const EngineInfo& info : set.engines()) built += (built.empty() ? "" : ", ") + std::string(info.name);
      fail("engines: '" + printable(e) + "' is neither built into this binary nor loaded with --plugin (engines: " +
           built + ")");
    }
  Axis control_axis{"control", {}, {}};
  if (j.contains("controls")) {
    if (!j["controls"].is_array()) fail("controls: must be a list of modes");
    for (const json& c : j["controls"]) {
      if (!c.is_string()) fail("controls: must be a list of modes (" + control_mode_names() + ")");
      control_axis.values.push_back(c.get<std::string>());
      try {
        (void)parse_control_mode(control_axis.values.back());
      } catch (const ParamError& e) {
        fail(std::string("controls: ") + e.what());
      }
    }
    if (control_axis.values.empty()) fail("controls: is empty: the axis is empty");
  }
  std::vector<Axis> axes;
  if (j.contains("axes")) {
    if (!j["axes"].is_array()) fail("axes: must be a list");
    for (std::size_t i = 0; i < j["axes"].size(); ++i) axes.push_back(parse_axis(j["axes"][i], i, fail));
  }
  bool has_engine_axis = false;
  for (const Axis& a : axes) has_engine_axis = has_engine_axis || a.key == "engine";
  if (has_engine_axis && (j.contains("engines") || !engines.empty()))
    fail("the engine axis is given twice (\"engines\" and an axis with key \"engine\")");
  for (const Axis& a : axes)
    if (a.key == "control" && j.contains("controls")) fail("the control axis is given twice");
  if (!has_engine_axis) spec.axes.push_back(engine_axis);
  if (!control_axis.values.empty()) spec.axes.push_back(control_axis);
  for (Axis& a : axes) spec.axes.push_back(std::move(a));
  if (j.contains("sample")) spec.sampling = parse_sampling(j["sample"], fail);
  std::set<std::string> seen;
  for (const Axis& a : spec.axes)
    if (!seen.insert(a.key).second) fail("axis '" + printable(a.key) + "' appears twice");
  for (const SampledAxis& a : spec.sampling.axes)
    if (!seen.insert(a.key).second) fail("axis '" + printable(a.key) + "' appears twice");
  check_consistency(spec, fail);
  if (j.contains("plot")) {
    const json& p = j["plot"];
    if (!p.is_object()) fail("plot: must be an object {\"x\": key, \"y\": key}");
    only_keys(p, {"x", "y"}, fail, "plot: ");
    if (p.contains("x")) spec.plot_x = value_text(p["x"], fail, "plot: x");
    if (p.contains("y")) spec.plot_y = value_text(p["y"], fail, "plot: y");
    for (const std::string* k : {&spec.plot_x, &spec.plot_y})
      if (!k->empty() && seen.count(*k) == 0) fail("plot: '" + printable(*k) + "' is not an axis of this sweep");
  }
  return spec;
}

Plan make_plan(const Spec& spec, bool yes) {
  const SpecError fail{"sweep spec '" + printable(spec.source) + "'", spec.engine_set, spec.controller_set};
  double total = 1.0;
  for (const Axis& a : spec.axes) total *= static_cast<double>(a.values.size());
  if (!spec.sampling.method.empty()) total *= static_cast<double>(spec.sampling.count);
  if (total > kMaxCasesUnconfirmed && !yes)
    fail(format_double(total) + " cases is more than " + format_double(kMaxCasesUnconfirmed) +
         "; add --yes to run them");
  if (total > 1e8) fail(format_double(total) + " cases is more than 1e8");

  Scenario base;
  try {
    base = load_scenario(spec.scenario);
    apply_overrides(base, spec.sets);
  } catch (const ParamError& e) {
    fail(std::string("scenario and set: ") + e.what());
  }

  Plan plan;
  plan.name = spec.name;
  plan.question = spec.question;
  plan.spec_source = spec.source;
  plan.spec_text = spec.text;
  plan.plot_x = spec.plot_x;
  plan.plot_y = spec.plot_y;
  for (const Axis& a : spec.axes) plan.axis_keys.push_back(a.key);
  for (const SampledAxis& a : spec.sampling.axes) plan.axis_keys.push_back(a.key);
  const std::vector<std::vector<double>> samples =
      spec.sampling.method.empty() ? std::vector<std::vector<double>>(1) : unit_points(spec.sampling);

  const std::size_t n_axes = spec.axes.size();
  std::vector<std::size_t> idx(n_axes, 0);
  const auto n_cases = static_cast<std::size_t>(total);
  plan.cases.reserve(n_cases);
  std::map<std::string, std::string> plugin_ids;  // plugin file -> its content hash
  std::set<std::string> controller_keys, used_controllers;
  std::uint64_t plan_hash = fnv1a(std::string("hopslope sweep plan\n") + program_version() + "\n");
  for (const std::string& k : plan.axis_keys) plan_hash = fnv1a(k + "\t", plan_hash);
  for (std::size_t k = 0; k < n_cases; ++k) {
    // Grid index: the last axis fastest, the sample points inside the grid's last axis.
    std::size_t rest = k;
    const std::size_t point = rest % samples.size();
    rest /= samples.size();
    for (std::size_t a = n_axes; a-- > 0;) {
      idx[a] = rest % spec.axes[a].values.size();
      rest /= spec.axes[a].values.size();
    }
    Case c;
    c.index = static_cast<long long>(k);
    c.scenario = base;
    c.engine.clear();
    std::string label;
    try {
      for (std::size_t a = 0; a < n_axes; ++a) {
        const Axis& ax = spec.axes[a];
        const std::string& v = ax.values[idx[a]];
        c.coords.push_back(v);
        label += (label.empty() ? "" : ", ") + ax.key + "=" + v;
        if (ax.key == "engine") {
          c.engine = v;
          continue;
        }
        set_param(c.scenario, ax.key, v);
        for (const auto& [key, factor] : ax.also) {
          char* end = nullptr;
          const double x = std::strtod(v.c_str(), &end);
          if (end == v.c_str() || *end != '\0') throw ParamError(ax.key, "\"also\" needs numeric values (got '" + v + "')");
          set_param(c.scenario, key, format_double(x * factor));
        }
      }
      for (std::size_t s = 0; s < spec.sampling.axes.size(); ++s) {
        const SampledAxis& ax = spec.sampling.axes[s];
        const double u = samples[point][s];
        const double x = ax.log ? ax.from * std::pow(ax.to / ax.from, u) : ax.from + (ax.to - ax.from) * u;
        const std::string v = format_double(x);
        c.coords.push_back(v);
        label += (label.empty() ? "" : ", ") + ax.key + "=" + v;
        set_param(c.scenario, ax.key, v);
      }
      // An engine setting of another engine, or a setting of a controller this case does
      // not run, is not part of this case (it would be refused as ignored): the case is
      // the same run for every value of that axis.
      for (const auto& [key, value] : c.scenario.engine_options) {
        const std::string prefix = key.substr(0, key.find('.'));
        if (spec.controller_set->find(prefix) != nullptr) controller_keys.insert(key);
      }
      used_controllers.insert(c.scenario.controller);
      for (auto it = c.scenario.engine_options.begin(); it != c.scenario.engine_options.end();) {
        const std::string prefix = it->first.substr(0, it->first.find('.'));
        if (prefix != c.engine && prefix != c.scenario.controller) it = c.scenario.engine_options.erase(it);
        else ++it;
      }
      if (spec.engine_set->find(c.scenario.controller) != nullptr)
        throw ParamError("controller", "'" + c.scenario.controller + "' is an engine, not a controller (controllers: " +
                                           spec.controller_set->names() + ")");
      c.model = make_model(c.scenario);  // the case's one validation
      if (c.scenario.sim.duration_s < c.scenario.sim.dt_s)
        throw ParamError("duration_s", "is shorter than one sample (dt_s = " + format_double(c.scenario.sim.dt_s) +
                                           " s): no run to make");
      if (c.scenario.sim.duration_s / c.scenario.sim.dt_s > kMaxSamplesUnconfirmed && !yes)
        throw ParamError("duration_s", format_double(std::round(c.scenario.sim.duration_s / c.scenario.sim.dt_s)) +
                                           " samples per run is more than " + format_double(kMaxSamplesUnconfirmed) +
                                           "; add --yes to run it");
      const std::unique_ptr<Controller> controller = spec.controller_set->create(c.scenario.controller, c.model);
      const std::unique_ptr<Engine> engine = spec.engine_set->create(c.engine, c.model);
      // The paper controller's cases keep the ids they had before there were controllers:
      // "controller" is left out of their key.
      nlohmann::json case_params = params_json(c.scenario);
      if (c.scenario.controller == "paper") case_params.erase("controller");
      std::string key = std::string("hopslope sweep case\nversion=") + program_version() + "\nengine=" + c.engine +
                        "\nparams=" + case_params.dump() + "\nsettings=";
      // A plugin's engine: the case is also that build of the plugin (its file's content
      // hash), so that a rebuilt plugin of the same name never shares records with the old.
      if (const std::string& origin = spec.engine_set->origin(c.engine); !origin.empty()) {
        auto it = plugin_ids.find(origin);
        if (it == plugin_ids.end()) it = plugin_ids.emplace(origin, file_hash(origin)).first;
        key = "plugin=" + it->second + "\n" + key;
      }
      for (const EngineSetting& s : engine->settings()) key += s.key + "=" + s.value + "\n";
      for (const EngineSetting& s : controller->settings()) key += s.key + "=" + s.value + "\n";
      c.id = hex16(fnv1a(key));
    } catch (const ParamError& e) {
      fail("case " + std::to_string(k) + " (" + printable(label, 300) + "): " + e.what());
    }
    std::string row = c.id;
    for (const std::string& v : c.coords) row += "\t" + v;
    plan_hash = fnv1a(row + "\n", plan_hash);
    plan.cases.push_back(std::move(c));
  }
  // A controller's setting that no case runs would change nothing.
  for (const std::string& key : controller_keys) {
    const std::string prefix = key.substr(0, key.find('.'));
    if (used_controllers.count(prefix) != 0) continue;
    std::string list;
    for (const std::string& u : used_controllers) list += (list.empty() ? "" : ", ") + u;
    fail("'" + printable(key) + "' is a setting of controller '" + printable(prefix) +
         "', which is not in this sweep (controllers: " + list + "): it would change nothing");
  }
  plan.plan_id = hex16(plan_hash);
  return plan;
}

}  // namespace hopslope::sweep

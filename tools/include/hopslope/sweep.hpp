#pragma once
// hopslope sweep: many runs over a grid or a sample of any parameter, engine and control
// mode (docs/sweeps.md). A spec file (JSON with comments, sweeps/*.json) expands into a
// plan: one case per point, each keyed by a hash of its fully resolved parameters, its
// engine's settings and the program version. Cases run in parallel; each finished case is
// appended to a shard's record log and fsynced before the next is counted done, so a
// sweep killed at any point resumes with the cases that are missing. `merge` turns the
// record logs of one or many folders (shards) into results.csv and results.jsonl in the
// plan's order, byte-identical however the work was split or interrupted.
#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hopslope/controller.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/params.hpp"

namespace hopslope::sweep {

// One axis of the grid: a parameter key (any `--set` key, "<engine>.<key>" engine
// settings included), or "engine". Values as text, exactly as set_param() reads them.
struct Axis {
  std::string key;
  std::vector<std::string> values;
  // Keys set with the axis value times a factor (e.g. mu_kinetic = 0.7 * mu_static).
  std::vector<std::pair<std::string, double>> also;
};

// Seeded random or Latin-hypercube points over continuous ranges, crossed with the grid.
struct SampledAxis {
  std::string key;
  double from = 0.0;
  double to = 0.0;
  bool log = false;
};
struct Sampling {
  std::string method;  // "" (none) | "random" | "lhs"
  long long count = 0;
  std::uint64_t seed = 0;
  std::vector<SampledAxis> axes;
};

struct Spec {
  std::string source;           // the file, as given
  std::string text;             // its bytes
  std::string name;
  std::string question;
  std::string scenario = "slope30";
  std::vector<std::string> sets;  // key=value, applied to every case before the axes
  std::vector<Axis> axes;         // outermost first: "engine", "control", then the spec's axes
  Sampling sampling;
  std::string plot_x, plot_y;     // default map axes ("" = the first two numeric axes)
  // The engines the spec may name (built in, and the plugins of --plugin); never null.
  const EngineSet* engine_set = &EngineSet::builtin();
  // The controllers the spec may name (a "controller" axis or setting); never null.
  const ControllerSet* controller_set = &ControllerSet::builtin();
};

// Throws ParamError("sweep SPEC", ...) naming what is wrong: a malformed file (line and
// column), an unknown key, an empty axis, an axis over something that is not a parameter.
// `engines` (from --engines) replaces the spec's engine axis when not empty. `set` holds the
// engines the spec may name (the built-in ones and those of --plugin); it must outlive the
// Spec and every Plan made from it.
Spec load_spec(const std::string& path, const std::vector<std::string>& engines,
               const EngineSet& set = EngineSet::builtin(), const ControllerSet& controllers = ControllerSet::builtin());

struct Case {
  long long index = 0;                 // position in the plan (the order of the results)
  std::string id;                      // 16 hex digits: the hash of what determines the result
  std::string engine;
  Scenario scenario;
  ModelPtr model;                      // the scenario compiled (validated) once, for every run of the case
  std::vector<std::string> coords;     // one value per plan axis (Plan::axis_keys)
};

struct Plan {
  std::string name;
  std::string question;
  std::string spec_source;
  std::string spec_text;
  std::string plan_id;                 // hash of every case id in order
  std::vector<std::string> axis_keys;  // "engine", "control", the grid axes, the sampled axes
  std::vector<Case> cases;
  std::string plot_x, plot_y;
};

inline constexpr double kMaxCasesUnconfirmed = 1e6;

// Expands a spec into its cases; every case is validated and its engine created once (for
// its settings). Throws ParamError naming the case and the parameter for a case that is not
// valid, for more than kMaxCasesUnconfirmed cases without `yes`, and for a run longer than
// kMaxSamplesUnconfirmed samples without `yes`.
Plan make_plan(const Spec& spec, bool yes);

// The program version that enters every case id.
const char* program_version();

// FNV-1a (64 bits) of `text`, 16 hex digits: the records' checksum (and the hash of case ids).
std::string content_hash(std::string_view text);

}  // namespace hopslope::sweep

#pragma once
// The Engine interface: one hopper on one slope, stepped one sample at a time.
// Every backend (core, bullet, ode, mujoco, ...) implements it; nothing here names
// an engine SDK, and no adapter's headers are included by anything outside its folder.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hopslope/conformance_tolerances.hpp"
#include "hopslope/hopper.hpp"
#include "hopslope/model.hpp"
#include "hopslope/params.hpp"

namespace hopslope {

// Contact diagnostics for metrics and reports; not shown to the compensator.
struct ContactReport {
  double normal_force_N = 0.0;     // ground on foot over the last sample (impulse / dt)
  double penetration_m = 0.0;      // max(0, −clearance) of the foot
  bool body_touched_ground = false;  // rigid engines: the body sphere hit the slope
};

// One engine setting that can change a result, written into every run's output.
struct EngineSetting {
  std::string key;    // e.g. "ode.erp"
  std::string value;  // as text, full precision
  std::string note;   // why / unit
};

// An opaque copy of everything the engine needs to resume bit-for-bit (as far as the
// engine allows: documented per adapter).
struct EngineSnapshot {
  double time_s = 0.0;
  std::vector<double> data;
};

class Engine {
 public:
  virtual ~Engine() = default;
  virtual std::string_view name() const = 0;

  // Advance one sample of scenario.sim.dt_s, with the actuator pair held constant.
  // Spring and actuator forces come from hopslope::internal_forces() on the state at
  // the start of the sample. Must not allocate.
  virtual void step(const Actuation& act) = 0;

  virtual Observation observe() const = 0;
  virtual ContactReport contact() const = 0;

  virtual EngineSnapshot save() const = 0;
  virtual void restore(const EngineSnapshot& snap) = 0;

  // Every setting that changes a result (contact model, solver, margins, ...).
  virtual std::vector<EngineSetting> settings() const = 0;

  // Empty while the engine is healthy; else the first warning or error the engine's own
  // library reported (ODE's message/debug/error handlers, MuJoCo's warning/error hooks),
  // held in the adapter's own buffer. The runner ends the run with status engine_error.
  // Must not allocate.
  virtual std::string_view fault() const { return {}; }
};

// ---- An engine setting: one row of its declarative option table (engine_options.hpp). ----
enum class OptionType { number, integer, flag };

struct OptionSpec {
  const char* key;          // after "<engine>."
  double fallback;          // the default (times dt_s with per_dt)
  double lo;                // bounds, inclusive unless lo_open
  double hi;
  OptionType type = OptionType::number;
  const char* unit = "";    // of the value, for messages and docs
  const char* note = "";    // written beside the value in settings()
  bool lo_open = false;     // the value must be > lo
  bool per_dt = false;      // the default is fallback x sim.dt_s (a time in samples)
  // For an enumerated integer: the names of 0, 1, 2, ... separated by spaces; settings()
  // writes the name instead of the number.
  const char* names = nullptr;
};

// ---- What an engine offers, declared by its adapter (never found by trying). ----
enum class FrictionModel {
  static_and_kinetic,  // mu_static holds, mu_kinetic slides (core)
  // One Coulomb coefficient: mu_static, or mu_kinetic with the engine setting
  // "<engine>.use_kinetic_mu" = 1, which every such engine offers (rigid engines).
  single_coulomb,
};

struct EngineCapabilities {
  // The core integrator closest to this engine's own at its default settings: with it,
  // core and the engine differ in the scene and contact only (the conformance suite's
  // pre-touchdown match).
  Integrator integrator;
  FrictionModel friction;
  // Whether a restitution other than 0 is modelled; if not, creating the engine with one
  // is refused with `no_restitution_why` (a ParamError on "restitution").
  bool restitution;
  const char* no_restitution_why;
  // Whether the engine has a 3-D scene (a run with Model::three_d(): the state in space,
  // no plane locks): a scenario out of the x–z plane (three_d_parameter() in params.hpp:
  // slope_heading_deg ≠ 0, or a lean at tilt_azimuth_deg ≠ 0) is refused with a ParamError
  // naming that parameter if not, and scene_3d = 1 with one naming scene_3d. An engine
  // without one reports y = 0 and ignores the y of every force.
  bool three_d;
};

// ---- Registry: every engine built into this binary. ----
struct EngineInfo {
  const char* name;
  const char* description;
  EngineCapabilities capabilities;
  // Creates the engine for a compiled model (it keeps the pointer); throws ParamError for
  // a bad "<name>.<key>" engine option.
  std::unique_ptr<Engine> (*create)(ModelPtr model);
  // What the conformance suite holds this engine to (conformance_tolerances.hpp).
  ConformanceTolerances conformance;
  // Its settings ("<name>.<key>"), the table its engines are made with; empty if it has
  // none. `hopslope params` lists them.
  std::span<const OptionSpec> options = {};
};

// The engines compiled in, in registration order (core first).
const std::vector<EngineInfo>& engine_registry();

// A set of engines: the built-in ones, then those loaded from plugins (plugin.hpp,
// PluginSet). Immutable once built; a command gets the one main() made and passes it down.
class EngineSet {
 public:
  // The engines compiled into this binary.
  static const EngineSet& builtin();
  EngineSet() = default;
  explicit EngineSet(const std::vector<EngineInfo>& engines);

  // Adds an engine; `origin` is where it came from (a plugin's path), shown in messages.
  // Throws ParamError(origin_key, ...) if its name is taken or not a valid engine name.
  void add(const EngineInfo& info, const std::string& origin, const std::string& origin_key);

  const std::vector<EngineInfo>& engines() const { return engines_; }
  // nullptr if not in the set.
  const EngineInfo* find(std::string_view name) const;
  // "" for a built-in engine, else the plugin file it came from.
  const std::string& origin(std::string_view name) const;
  // Throws ParamError("engine", ...) listing the engines if `name` is unknown, and
  // ParamError(key, ...) for an engine setting of an engine not in the set (a setting of
  // the scenario's controller, "<Scenario::controller>.<key>", is not an engine's). A plugin's
  // factory that throws anything else is reported as ParamError("--plugin", ...).
  std::unique_ptr<Engine> create(std::string_view name, ModelPtr model) const;
  // Throws ParamError(key, ...) for an engine setting ("<engine>.<key>") of an engine that
  // is not among `engines`, the engines of this run: it would be silently ignored.
  void check_settings_in_run(const Scenario& sc, const std::vector<std::string>& engines) const;

 private:
  std::vector<EngineInfo> engines_;
  std::vector<std::string> origins_;
};

// The built-in set's find/create/check (tests, benchmarks):
// nullptr if not built.
const EngineInfo* find_engine(std::string_view name);
std::unique_ptr<Engine> create_engine(std::string_view name, ModelPtr model);
void check_engine_settings_in_run(const Scenario& sc, const std::vector<std::string>& engines);

// An engine's settings are a table of rows (engine_options.hpp: EngineOptions).

}  // namespace hopslope

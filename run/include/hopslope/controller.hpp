#pragma once
// A controller: at each of its control ticks it turns what the hopper reports (an
// Observation) into the actuator pair (an Actuation). The run loop (runner.hpp) calls it
// before every engine step and never knows which controller it runs; the metrics, the
// health checks and the fall detection are the same for every controller.
//
// The paper's compensator (compensator.hpp) is the built-in controller "paper": its
// settings are the scenario's control.* parameters (mode none/step1/damping/both), as they
// always were. Every other controller's settings are "<controller>.<key>" rows of its
// option table (the same declarative OptionSpec rows as an engine's, engine_options.hpp),
// set in a scenario file or with --set like an engine's.
//
// Controllers come from three places: built into this binary (controller_registry()),
// from a plugin (plugin.hpp: a plugin may provide engines, controllers or both), or from
// the caller as an object (RunOptions::controller: a Python controller, a test's).
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hopslope/engine.hpp"  // OptionSpec, EngineSetting
#include "hopslope/hopper.hpp"
#include "hopslope/model.hpp"

namespace hopslope {

// One telemetry value of a controller, written into the run's JSON under the
// controller's name (a count is written as an integer).
struct ControllerValue {
  std::string key;
  double value = 0.0;
  bool integer = false;
  std::string unit;
};

// Thrown by a controller's command() (or by the adapter of a foreign one, a Python
// controller) to end the run with status controller_error and this message. Anything else
// a controller throws is reported the same way; a run never crashes on it.
class ControllerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Controller {
 public:
  virtual ~Controller() = default;

  // The control rate in Hz; 0: every sample. The run loop calls command() at the first
  // sample and then whenever a tick is due (time >= the last tick + 1/rate_hz) and holds
  // the last actuation in between.
  virtual double rate_hz() const { return 0.0; }

  // One control tick. A built-in controller must not allocate here.
  virtual Actuation command(const Observation& obs) = 0;

  // After the run: what the controller did, for the run's JSON and its table.
  virtual std::vector<ControllerValue> telemetry() const { return {}; }

  // The settings the controller ran with ("<controller>.<key>", the value as text, a
  // note): one per row of its option table. Written into the run's output like an
  // engine's settings.
  virtual std::vector<EngineSetting> settings() const { return {}; }
};

// A controller the tools can name (--controller NAME, "controller" in a scenario file or
// a sweep axis).
struct ControllerInfo {
  const char* name;
  const char* description;
  // Creates the controller for a compiled model (it keeps the pointer); throws ParamError
  // for a bad "<name>.<key>" setting.
  std::unique_ptr<Controller> (*create)(ModelPtr model);
  // Its settings ("<name>.<key>"); `hopslope controllers` lists them.
  std::span<const OptionSpec> options = {};
};

// ---- Registry: the controllers built into this binary (controller_registry.cpp). ----
// In registration order, "paper" first.
const std::vector<ControllerInfo>& controller_registry();

// A set of controllers: the built-in ones, then those loaded from plugins (plugin.hpp).
// Immutable once built, like an EngineSet; a command gets the one main() made.
class ControllerSet {
 public:
  // The controllers compiled into this binary.
  static const ControllerSet& builtin();
  ControllerSet() = default;
  explicit ControllerSet(const std::vector<ControllerInfo>& controllers);

  // Adds a controller; `origin` is where it came from (a plugin's path), shown in messages.
  // Throws ParamError(origin_key, ...) if its name is taken or not a valid name (1 to 32
  // of a-z, 0-9, _, starting with a letter), or if it has no factory.
  void add(const ControllerInfo& info, const std::string& origin, const std::string& origin_key);

  const std::vector<ControllerInfo>& controllers() const { return controllers_; }
  // nullptr if not in the set.
  const ControllerInfo* find(std::string_view name) const;
  // "" for a built-in controller, else the plugin file it came from.
  const std::string& origin(std::string_view name) const;
  // "paper, raibert": the names, for messages.
  std::string names() const;
  // Throws ParamError("controller", ...) listing the controllers if `name` is unknown; a
  // plugin's factory that throws anything but a ParamError is ParamError("--plugin", ...).
  std::unique_ptr<Controller> create(std::string_view name, ModelPtr model) const;

  // Every "<prefix>.<key>" setting of `sc` must belong to an engine of `engines` or to a
  // controller of this set, and a controller's setting to one of `in_run`, the run's
  // controllers (it would be ignored otherwise): ParamError(key, ...) naming the prefix.
  // (Each engine and controller checks its own keys and values when it is created.)
  void check_settings(const Scenario& sc, const EngineSet& engines, const std::vector<std::string>& in_run) const;
  // Throws ParamError(key, ...) if a name is both an engine of `engines` and a controller
  // of this set (its "<name>.<key>" settings would be ambiguous).
  void check_disjoint(const EngineSet& engines, const std::string& key = "controller") const;

 private:
  std::vector<ControllerInfo> controllers_;
  std::vector<std::string> origins_;
};

// A controller's settings: its option table read from the scenario's "<name>.<key>" rows
// and validated (unknown key, value out of range: ParamError), as an engine's
// (EngineOptions, engine_options.hpp).

}  // namespace hopslope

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

}  // namespace hopslope

#pragma once
// The compiled model: one Scenario validated once and frozen, with what every consumer
// derives from it (the slope's geometry, the initial state, the sample count) computed
// once. Every consumer of a run takes it — the engine factories (EngineInfo::create), the
// Compensator, the MetricsAccumulator, the HealthMonitor and the core's CoreModel — so no
// one re-reads or re-validates the Scenario. It is shared read-only (ModelPtr): whoever
// holds a pointer keeps the definition alive, and nobody can change it.
//
// The defaults of every parameter are the member initialisers of the definition structs in
// params.hpp, and nowhere else (a default-constructed Scenario is the default definition,
// like Box2D's b2DefaultWorldDef()); a scenario file lists only what differs from them.
#include <atomic>
#include <memory>
#include <string_view>

#include "hopslope/hopper.hpp"
#include "hopslope/params.hpp"

namespace hopslope {

class Model;
using ModelPtr = std::shared_ptr<const Model>;

// Validates `sc` (validate(): throws ParamError naming the first bad parameter) and
// compiles it. The only way to make a Model.
ModelPtr make_model(const Scenario& sc);

// Compiles `sc` WITHOUT validating it: only for tests that feed an engine what validate()
// refuses, to see the engine's own error handling. Never used by a run.
ModelPtr make_model_unvalidated_for_tests(const Scenario& sc);

// While one lives, counts every make_model() call (each one validation) on every thread:
// for tests that show a path compiles each case once (the sweep: one per case). Off, it
// costs make_model() one atomic load. One at a time (a second throws std::logic_error).
class ModelCompileCounter {
 public:
  ModelCompileCounter();
  ~ModelCompileCounter();
  ModelCompileCounter(const ModelCompileCounter&) = delete;
  ModelCompileCounter& operator=(const ModelCompileCounter&) = delete;
  long long count() const { return count_.load(); }

 private:
  friend ModelPtr make_model(const Scenario& sc);
  std::atomic<long long> count_{0};
};

class Model {
  struct Key {
    explicit Key() = default;
  };
  friend ModelPtr make_model(const Scenario& sc);
  friend ModelPtr make_model_unvalidated_for_tests(const Scenario& sc);

 public:
  Model(Key, const Scenario& sc);

  // The definition, as validated (also the echo of every run's parameters).
  const Scenario& scenario() const { return sc_; }
  const HopperDef& hopper() const { return sc_.hopper; }
  const GroundDef& ground() const { return sc_.ground; }
  const InitialDef& initial() const { return sc_.initial; }
  const SimDef& sim() const { return sc_.sim; }
  const ControlDef& control() const { return sc_.control; }

  // Derived once.
  const Slope& slope() const { return slope_; }
  const HopperState& start() const { return start_; }  // docs/definition.md §4, initial_state()
  long long samples() const { return samples_; }       // duration_s / dt_s, rounded
  // The run is in space (runs_in_3d(): scene_3d, or a slope heading or lean azimuth).
  bool three_d() const { return three_d_; }
  double dt_s() const { return sc_.sim.dt_s; }
  double gravity_m_s2() const { return sc_.sim.gravity_m_s2; }

  // What the compensator believes (docs/realism.md): the world's hopper and slope with
  // the assumed_* parameters of ControlDef put in. With their defaults (0) these are
  // copies of hopper() and slope(), equal bit for bit.
  const HopperDef& believed_hopper() const { return believed_hopper_; }
  const Slope& believed_slope() const { return believed_slope_; }

  // The engine setting "<engine>.<key>" if the scenario sets it, else nullptr.
  const double* engine_option(std::string_view engine, std::string_view key) const;

 private:
  Scenario sc_;
  Slope slope_;
  HopperState start_;
  long long samples_;
  bool three_d_;
  HopperDef believed_hopper_;
  Slope believed_slope_;
};

}  // namespace hopslope

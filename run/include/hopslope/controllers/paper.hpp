#pragma once
// The built-in controller "paper": the paper's compensator (compensator.hpp) behind the
// Controller interface. Its settings are the scenario's control.* parameters (mode
// none/step1/damping/both, control_rate_hz, ...), as they always were, so it has no
// "paper.<key>" rows; it keeps its own control.rate_hz hold inside (rate_hz() is 0: the run
// loop calls it every sample, as the compensator always was).
//
// The run loop (runner.cpp) does not call it through the virtual command(): for the paper
// controller it runs the Compensator directly (the same arithmetic, without a virtual call
// per sample), and the sweep's SIMD lanes (sweep_core_lanes.hpp) run only it.
#include <vector>

#include "hopslope/compensator.hpp"
#include "hopslope/controller.hpp"

namespace hopslope {

class PaperController final : public Controller {
 public:
  explicit PaperController(ModelPtr model) : comp_(std::move(model)) {}

  double rate_hz() const override { return 0.0; }
  Actuation command(const Observation& obs) override { return comp_.update(obs); }
  // The compensator's counters and last plan (CompensatorTelemetry) as values; the run's
  // JSON writes them in its "compensator" object, as before.
  std::vector<ControllerValue> telemetry() const override;

  Compensator& compensator() { return comp_; }
  const Compensator& compensator() const { return comp_; }

 private:
  Compensator comp_;
};

const ControllerInfo& paper_controller_info();

}  // namespace hopslope

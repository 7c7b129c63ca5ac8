// Adapter overhead, Siconos: the slope30 scene stepped straight against the scene of
// siconos_scene.hpp (the same Siconos simulation the adapter builds, every siconos.* option
// at its default), so the final state must equal the adapter's bit for bit (counter
// same_state_as_adapter). Planar only (loop.three_d false): no raw loop of the 3-D scene.
// The raw loop does what any user of Siconos must do for this hopper each sample: read the
// two states, compute the leg spring (hopslope::internal_forces), write the two external
// force vectors, TimeStepping::computeOneStep and nextStep. What the adapter adds: the
// virtual call, the solver-status check, the contact report and the time bookkeeping.
#include <stdexcept>

#include "hopslope/engine_options.hpp"
#include "hopslope/model.hpp"
#include "hopslope/raw_loop.hpp"
#include "siconos_options.hpp"

namespace hopslope {
namespace {

HopperState raw_run(const Scenario& sc, long long steps) {
  const ModelPtr model = make_model(sc);
  const EngineOptions defaults("siconos", siconos::kOptions, *model);
  siconos::Scene scene(siconos::make_config(*model, defaults, model->ground().mu_static));
  for (long long n = 0; n < steps; ++n)
    if (!siconos::step_scene(scene, internal_forces(model->hopper(), siconos::read_scene(scene), Actuation{})))
      throw std::runtime_error(std::string("raw siconos: ") + scene.message());
  return siconos::read_scene(scene);
}

}  // namespace

RawLoop raw_loop_siconos() { return {"siconos", &raw_run, false}; }

}  // namespace hopslope

// Adapter overhead, Simbody: the slope30 scene stepped straight against Simbody's API. The
// scene is the adapter's own (simbody_scene.hpp, every simbody.* option at its default:
// the same system, mobilizers, contact materials and fixed-step integrator), so the final
// state must equal the adapter's bit for bit (counter same_state_as_adapter).
// The raw loop does what any user of Simbody must do for this hopper each sample: read the
// two states, compute the leg spring (hopslope::internal_forces), set the two forces and
// step the integrator one dt. What the adapter adds: the virtual call, the contact report
// (a Dynamics realization of the start state and a walk over its contact forces), the
// exception guard and the time bookkeeping.
#include "hopslope/engine_options.hpp"
#include "hopslope/model.hpp"
#include "hopslope/raw_loop.hpp"
#include "simbody_scene.hpp"

namespace hopslope {
namespace {

HopperState raw_run(const Scenario& sc, long long steps) {
  const ModelPtr model = make_model(sc);
  const EngineOptions defaults("simbody", simbody::kOptions, *model);
  const std::unique_ptr<simbody::World> world = simbody::make_world(*model, defaults);
  for (long long n = 0; n < steps; ++n)
    simbody::step(*world, internal_forces(model->hopper(), simbody::state_of(*world), Actuation{}), nullptr);
  return simbody::state_of(*world);
}

}  // namespace

RawLoop raw_loop_simbody() { return {"simbody", &raw_run, true}; }

}  // namespace hopslope

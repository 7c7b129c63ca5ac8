// Adapter overhead, ODE: the slope30 scene stepped straight against ODE's API, once through
// the planar scene and once through the 3-D scene (scene_3d = 1). The scene is the
// adapter's own (ode_scene.hpp, every ode.* option at its default: the same world,
// spheres, Plane2D joints or, in 3-D, one AMotor per sphere, contact template, priming
// steps and collide-and-step sample), so the final state must equal the adapter's bit for
// bit (counter same_state_as_adapter).
// The raw loop does what any user of ODE must do for this hopper each sample: read the two
// states, compute the leg spring (hopslope::internal_forces), apply the two forces, empty
// the contact group, collide and step. What the adapter adds: the virtual call, ODE's
// error guard, the contact report and the time bookkeeping.
#include <stdexcept>

#include "hopslope/engine_options.hpp"
#include "hopslope/model.hpp"
#include "hopslope/raw_loop.hpp"
#include "ode_scene.hpp"

namespace hopslope {
namespace {

HopperState raw_run(const Scenario& sc, long long steps) {
  const ModelPtr model = make_model(sc);
  const EngineOptions defaults("ode", ode::kOptions, *model);
  if (dInitODE2(0) == 0 || dAllocateODEDataForThread(dAllocateMaskAll) == 0)
    throw std::runtime_error("raw ode: dInitODE2 / dAllocateODEDataForThread failed");
  ode::Scene scene;
  scene.build(*model, defaults, model->ground().mu_static);
  scene.prime();
  unsigned long seed = 0;
  for (long long n = 0; n < steps; ++n) scene.step(internal_forces(model->hopper(), scene.state(), Actuation{}), &seed);
  const HopperState out = scene.state();
  scene.destroy([](auto&& call) { call(); });
  dCloseODE();
  return out;
}

}  // namespace

RawLoop raw_loop_ode() { return {"ode", &raw_run, true}; }

}  // namespace hopslope

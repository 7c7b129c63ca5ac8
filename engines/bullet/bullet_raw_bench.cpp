// Adapter overhead, Bullet: the slope30 scene stepped straight against Bullet's API, once
// through the planar scene and once through the 3-D scene (scene_3d = 1). The scene is the adapter's own (bullet_scene.hpp, every bullet.* option at its default), so
// the final state must equal the adapter's bit for bit (counter same_state_as_adapter).
// The raw loop does what any user of Bullet must do for this hopper each sample: read the
// state, compute the leg spring (hopslope::internal_forces), apply the two forces and step.
// What the adapter adds: the virtual call, the manifold scan for the stance impulse (foot
// and body) and the time bookkeeping.
#include "hopslope/engine_options.hpp"
#include "hopslope/model.hpp"
#include "hopslope/raw_loop.hpp"
#include "bullet_scene.hpp"

namespace hopslope {
namespace {

HopperState raw_run(const Scenario& sc, long long steps) {
  const ModelPtr model = make_model(sc);
  const EngineOptions defaults("bullet", bullet::kOptions, *model);
  bullet::Scene scene(*model, defaults, model->ground().mu_static);
  for (long long n = 0; n < steps; ++n) scene.step(internal_forces(model->hopper(), scene.state(), Actuation{}));
  return scene.state();
}

}  // namespace

RawLoop raw_loop_bullet() { return {"bullet", &raw_run, true}; }

}  // namespace hopslope

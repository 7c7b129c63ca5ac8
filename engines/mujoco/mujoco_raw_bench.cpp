// Adapter overhead, MuJoCo: the slope30 scene stepped straight against MuJoCo's API, once
// through the planar scene and once through the 3-D scene (scene_3d = 1). The scene is the adapter's own (mujoco_scene.hpp: the same MJCF with every mujoco.* option at
// its default, the same loading and start state, the same mj_kinematics call), so the
// final state must equal the adapter's bit for bit (counter same_state_as_adapter).
// The raw loop does what any user of MuJoCo must do for this hopper each sample: read
// qpos/qvel, compute the leg spring (hopslope::internal_forces), write qfrc_applied, call
// mj_step, and check mjData's warning counters (mj_step silently resets the data on a bad
// qacc). Left out, as in the raw Bullet loop: the adapter's stance detection after each
// mj_step (the scan of d->contact with mj_contactForce). What the adapter adds beyond
// that: the virtual call and that contact scan.
#include <array>
#include <stdexcept>
#include <string>

#include "hopslope/engine_options.hpp"
#include "hopslope/model.hpp"
#include "hopslope/raw_loop.hpp"
#include "mujoco_scene.hpp"

namespace hopslope {
namespace {

HopperState raw_run(const Scenario& sc, long long steps) {
  const hopslope::ModelPtr model = make_model(sc);
  const EngineOptions defaults("mujoco", mujoco::kOptions, *model);
  const mujoco::MjModelPtr mj = mujoco::load_model(mujoco::make_mjcf(*model, defaults, model->ground().mu_static), model->three_d());
  const mujoco::DataPtr data(mj_makeData(mj.get()));
  if (!data) throw std::runtime_error("raw mujoco: mj_makeData failed");
  const mjModel* m = mj.get();
  mjData* d = data.get();
  mujoco::place_start(*model, m, d);
  mj_kinematics(m, d);  // the adapter's plane-orientation check runs this once
  std::array<int, mjNWARNING> warnings{};
  for (int w = 0; w < mjNWARNING; ++w) warnings[static_cast<std::size_t>(w)] = d->warning[w].number;
  for (long long n = 0; n < steps; ++n) {
    mujoco::apply(m, d, internal_forces(model->hopper(), mujoco::state(m, d), Actuation{}));
    mj_step(m, d);
    for (int w = 0; w < mjNWARNING; ++w)
      if (d->warning[w].number != warnings[static_cast<std::size_t>(w)])
        throw std::runtime_error("raw mujoco: warning " + std::to_string(w) + " raised");
  }
  return mujoco::state(m, d);
}

}  // namespace

RawLoop raw_loop_mujoco() { return {"mujoco", &raw_run, true}; }

}  // namespace hopslope

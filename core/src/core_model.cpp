// The core model: construction from a scenario, and the one-hopper entry points. The
// physics of a sample is in core_kernel.hpp, shared with core_run() and CoreBatch.
#include "hopslope/core_model.hpp"

#include "core_kernel.hpp"

namespace hopslope {

CoreModel make_core_model(const Model& model) {
  if (model.ground().restitution != 0.0) throw ParamError("restitution", kCoreNoRestitution);
  return {model.hopper(),          model.slope(),           model.dt_s(), model.gravity_m_s2(),
          model.ground().mu_static, model.ground().mu_kinetic, model.sim().integrator};
}

CoreState make_core_state(const Model& model) {
  // Every run starts in flight: a foot that starts on the slope enters stance when the
  // touchdown rule fires in the first sample.
  CoreState st;
  st.s = model.start();
  return st;
}

CoreAccel core_accelerations(const CoreModel& m, const CoreState& st, const Actuation& act) {
  using core_kernel::ScalarOps;
  const core_kernel::ModelConsts c{m};
  const core_kernel::Contact<ScalarOps> k = core_kernel::forces_and_contact<ScalarOps, true>(c, core_kernel::lane_of(st, act));
  CoreAccel a;
  a.body_m_s2 = Vec3{k.abx, 0.0, k.abz};
  // The kernel integrates a foot that stops in closed form; as an acceleration that is
  // eq. (4)'s a_f = −v_f/Δt (impact, or a slip that would reverse), or 0 when it sticks.
  a.foot_m_s2 = k.stops && !k.stick ? Vec3(-Vec3{k.fvx, 0.0, k.fvz} / m.dt_s) : Vec3{k.afx, 0.0, k.afz};
  a.phase = k.stance ? ContactPhase::stance : ContactPhase::flight;
  a.normal_force_N = k.normal;
  a.touchdown = k.td;
  a.foot_stops = k.stops;
  a.sliding = k.slide;
  return a;
}

void core_step(const CoreModel& m, CoreState& st, const Actuation& act) {
  using core_kernel::ScalarOps;
  // The constants read off the model as they are used (a copy of them all would cost
  // more than the one sample they serve).
  const core_kernel::ModelConsts c{m};
  core_kernel::Lane<ScalarOps> s = core_kernel::lane_of(st, act);
  if (c.eq1()) core_kernel::step_lane<ScalarOps, true, true>(c, s);
  else core_kernel::step_lane<ScalarOps, false, true>(c, s);
  core_kernel::store_lane(s, st);
  ++st.sample;
  st.time_s = static_cast<double>(st.sample) * m.dt_s;
}

}  // namespace hopslope

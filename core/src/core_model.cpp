#include "hopslope/core_model.hpp"

#include <cmath>

namespace hopslope {

CoreModel make_core_model(const Scenario& sc) {
  validate(sc);
  if (sc.ground.restitution != 0.0)
    throw ParamError("restitution", "the core impact (paper eq. 4) is perfectly plastic; only 0 is supported");
  CoreModel m;
  m.hopper = sc.hopper;
  m.slope = Slope::from_degrees(sc.ground.slope_deg);
  m.dt_s = sc.sim.dt_s;
  m.gravity_m_s2 = sc.sim.gravity_m_s2;
  m.mu_static = sc.ground.mu_static;
  m.mu_kinetic = sc.ground.mu_kinetic;
  m.integrator = sc.sim.integrator;
  return m;
}

CoreState make_core_state(const CoreModel& /*m*/, const Scenario& sc) {
  // Every run starts in flight: a foot that starts on the slope enters stance when the
  // touchdown rule fires in the first sample. (The model argument keeps the signature of
  // the model/state pair; the initial state depends on the scenario only.)
  CoreState st;
  st.s = initial_state(sc);
  return st;
}

namespace {

double sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

}  // namespace

CoreAccel core_accelerations(const CoreModel& m, const CoreState& st, const Actuation& act) {
  const HopperDef& h = m.hopper;
  const Vec2 gravity{0.0, -m.gravity_m_s2};

  // Stage 1 — forces: gravity, spring (eqs. 2–3), actuator pair.
  const InternalForces f = internal_forces(h, st.s, act);
  CoreAccel a;
  a.body_m_s2 = gravity + f.on_body_N / h.body_mass_kg;
  const Vec2 foot_force = h.foot_mass_kg * gravity + f.on_foot_N;  // non-contact force F on the foot

  // Stage 2 — contact of the foot with the slope.
  const Slope& sl = m.slope;
  const Vec2 vf = st.s.foot_vel_m_s;
  if (st.phase == ContactPhase::flight) {
    const double c = sl.clearance(st.s.foot_pos_m, h.foot_radius_m);
    if (c <= 0.0 && dot(sl.normal, vf) < 0.0) {
      // Touchdown, paper eq. (4): the foot's momentum is removed, a_f = −v_f/Δt.
      a.foot_m_s2 = -vf / m.dt_s;
      a.phase = ContactPhase::stance;
      a.touchdown = true;
      a.foot_stops = true;
      a.normal_force_N = -dot(sl.normal, foot_force) - h.foot_mass_kg * dot(sl.normal, vf) / m.dt_s;
      return a;
    }
    a.foot_m_s2 = foot_force / h.foot_mass_kg;
    a.phase = ContactPhase::flight;
    return a;
  }

  // Stance.
  const double normal = -dot(sl.normal, foot_force);  // N = −n·F
  if (normal <= 0.0) {
    // Liftoff by the unilateral rule (SPEC §3): the ground cannot pull.
    a.foot_m_s2 = foot_force / h.foot_mass_kg;
    a.phase = ContactPhase::flight;
    return a;
  }
  a.phase = ContactPhase::stance;
  a.normal_force_N = normal;
  const double ft = dot(sl.tangent, foot_force);  // F_t = t·F
  const double vt = dot(sl.tangent, vf);
  if (vt == 0.0 && std::abs(ft) <= m.mu_static * normal) {
    a.foot_m_s2 = {};  // sticks
    a.foot_stops = true;
    return a;
  }
  // Slides along t with kinetic friction opposing the slip (or the pull, from rest).
  const double dir = vt != 0.0 ? sign(vt) : sign(ft);
  const double at = (ft - m.mu_kinetic * normal * dir) / h.foot_mass_kg;
  a.sliding = true;
  if (vt != 0.0 && sign(vt + at * m.dt_s) != sign(vt)) {
    // The slip would reverse within the sample: friction brings the foot to rest.
    a.foot_m_s2 = -vf / m.dt_s;
    a.foot_stops = true;
    return a;
  }
  a.foot_m_s2 = at * sl.tangent;
  return a;
}

void core_step(const CoreModel& m, CoreState& st, const Actuation& act) {
  const CoreAccel a = core_accelerations(m, st, act);
  const double dt = m.dt_s;
  HopperState& s = st.s;

  // Stage 3 — integration.
  if (m.integrator == Integrator::paper_eq1) {
    // Paper eq. (1): v[n] = v[n−1] + a·Δt;  r[n] = r[n−1] + v[n−1]·Δt + ½·a·Δt².
    s.body_pos_m += dt * s.body_vel_m_s + (0.5 * dt * dt) * a.body_m_s2;
    s.body_vel_m_s += dt * a.body_m_s2;
    if (a.foot_stops) {
      // a_f = −v_f/Δt in eq. (1) gives r += ½·v·Δt and v = 0; written out so that the
      // foot is at rest exactly (the stick test needs v_t == 0, not 1e-19).
      s.foot_pos_m += (0.5 * dt) * s.foot_vel_m_s;
      s.foot_vel_m_s = {};
    } else {
      s.foot_pos_m += dt * s.foot_vel_m_s + (0.5 * dt * dt) * a.foot_m_s2;
      s.foot_vel_m_s += dt * a.foot_m_s2;
    }
  } else {
    // Semi-implicit (symplectic) Euler: v first, then r with the new v.
    s.body_vel_m_s += dt * a.body_m_s2;
    s.body_pos_m += dt * s.body_vel_m_s;
    if (a.foot_stops) {
      s.foot_vel_m_s = {};
    } else {
      s.foot_vel_m_s += dt * a.foot_m_s2;
      s.foot_pos_m += dt * s.foot_vel_m_s;
    }
  }
  st.phase = a.phase;
  st.normal_force_N = a.normal_force_N;
  st.touchdown = a.touchdown;
  st.sliding = a.sliding;
  ++st.sample;
  st.time_s = static_cast<double>(st.sample) * dt;
}

}  // namespace hopslope

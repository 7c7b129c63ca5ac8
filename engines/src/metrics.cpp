#include "hopslope/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace hopslope {

MetricsAccumulator::MetricsAccumulator(const Scenario& sc, const Observation& first)
    : hopper_(sc.hopper),
      slope_(Slope::from_degrees(sc.ground.slope_deg)),
      dt_s_(sc.sim.dt_s),
      gravity_(sc.sim.gravity_m_s2),
      fall_tilt_rad_(deg_to_rad(sc.sim.fall_tilt_deg)),
      prev_(first),
      body_start_(first.state.body_pos_m),
      com_start_(com_pos(sc.hopper, first.state)) {
  // A hop lasts at least a stance of ~pi·sqrt(m_b/k); reserve for far more hops than
  // can happen so the step loop never reallocates.
  const auto cap = static_cast<std::size_t>(sc.sim.duration_s / 0.01) + 16;
  m_.apex_heights_m.reserve(cap);
  m_.stance_durations_s.reserve(cap);
  m_.energy_initial_j = mechanical_energy_j(hopper_, gravity_, first.state);
}

bool MetricsAccumulator::add(const Observation& obs, const ContactReport& contact, const Actuation& applied) {
  const HopperState& s = obs.state;
  ++m_.steps;
  const double height = s.body_pos_m.z - s.body_pos_m.x * std::tan(slope_.phi_rad);

  if (obs.phase == ContactPhase::stance && prev_.phase == ContactPhase::flight) {
    ++m_.touchdowns;
    if (m_.first_touchdown_s < 0.0) m_.first_touchdown_s = obs.time_s;
    if (apex_candidate_m_ > -1e300) m_.apex_heights_m.push_back(apex_candidate_m_);
    apex_candidate_m_ = -1e300;
    stance_start_s_ = obs.time_s;
  } else if (obs.phase == ContactPhase::flight && prev_.phase == ContactPhase::stance) {
    const double stance = obs.time_s - stance_start_s_;
    // A stance shorter than kMinHopStance_s is the foot bouncing off the slope while the
    // leg spring is stretched (it lifts off by the unilateral rule within a few samples),
    // not a hop of the body: counted apart.
    if (stance >= kMinHopStance_s) {
      ++m_.hops;
      m_.stance_durations_s.push_back(stance);
    } else {
      ++m_.foot_bounces;
    }
  }
  if (obs.phase == ContactPhase::flight) apex_candidate_m_ = std::max(apex_candidate_m_, height);

  // Slip counts samples that start and end in stance: the touchdown sample itself is
  // the eq. (4) impact, whose half-step of travel is not sliding.
  if (obs.phase == ContactPhase::stance && prev_.phase == ContactPhase::stance) {
    m_.foot_slip_m += std::abs(dot(slope_.tangent, s.foot_pos_m - prev_.state.foot_pos_m));
  }
  if (obs.phase == ContactPhase::stance && !have_first_foot_) {
    first_foot_ = s.foot_pos_m;
    have_first_foot_ = true;
  }
  m_.peak_penetration_m = std::max(m_.peak_penetration_m, contact.penetration_m);

  const Vec2 p = applied.force_on_body_N;
  const Vec2 d = prev_.state.body_pos_m - prev_.state.foot_pos_m;
  const double pmag = norm(p);
  m_.peak_force_n = std::max(m_.peak_force_n, pmag);
  m_.peak_couple_nm = std::max(m_.peak_couple_nm, std::abs(cross(d, p)));
  const Vec2 rel_vel = 0.5 * ((s.body_vel_m_s - s.foot_vel_m_s) + (prev_.state.body_vel_m_s - prev_.state.foot_vel_m_s));
  m_.actuator_work_j += dot(p, rel_vel) * dt_s_;
  m_.actuator_impulse_ns += pmag * dt_s_;

  const double tilt = std::abs(leg_angle_rad(s) + slope_.phi_rad);
  m_.max_tilt_from_normal_deg = std::max(m_.max_tilt_from_normal_deg, rad_to_deg(tilt));
  m_.max_abs_drift_m = std::max(m_.max_abs_drift_m, std::abs(s.body_pos_m.x - body_start_.x));
  prev_ = obs;

  if (contact.body_touched_ground || slope_.clearance(s.body_pos_m, hopper_.body_radius_m) <= 0.0) {
    m_.fell = true;
    m_.fall_reason = "body touched the slope";
  } else if (tilt > fall_tilt_rad_) {
    m_.fell = true;
    m_.fall_reason = "leg tilt beyond fall_tilt_deg";
  }
  if (m_.fell) {
    m_.fall_time_s = obs.time_s;
    return false;
  }
  return true;
}

RunMetrics MetricsAccumulator::finish(const Observation& last) {
  const Vec2 disp = last.state.body_pos_m - body_start_;
  m_.drift_m = disp.x;
  m_.com_drift_m = com_pos(hopper_, last.state).x - com_start_.x;
  m_.along_slope_m = have_first_foot_ ? dot(slope_.tangent, last.state.foot_pos_m - first_foot_) : 0.0;
  m_.sim_time_s = last.time_s;
  m_.energy_final_j = mechanical_energy_j(hopper_, gravity_, last.state);
  return m_;
}

}  // namespace hopslope

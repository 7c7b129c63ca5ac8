#include "hopslope/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace hopslope {

MetricsAccumulator::MetricsAccumulator(ModelPtr model, const Observation& first)
    : model_(std::move(model)),
      hopper_(model_->hopper()),
      slope_(model_->slope()),
      tan_phi_(std::tan(slope_.phi_rad)),
      dt_s_(model_->dt_s()),
      gravity_(model_->gravity_m_s2()),
      cycle_(hop_cycle_def(model_->scenario())),
      prev_(first),
      body_start_(first.state.body_pos_m),
      com_start_(com_pos(hopper_, first.state)) {
  cycle_.update(first);
  // A hop lasts at least a stance of ~pi·sqrt(m_b/k); reserve for far more hops than
  // can happen so the step loop never reallocates.
  const auto cap = static_cast<std::size_t>(model_->sim().duration_s / 0.01) + 16;
  m_.apex_heights_m.reserve(cap);
  m_.stance_durations_s.reserve(cap);
  m_.energy_initial_J = mechanical_energy_J(hopper_, gravity_, first.state);
  m_.bounce_limit_s = cycle_.def().bounce_max_s;
  if (cycle_.in_contact()) {
    first_contact_foot_ = last_contact_foot_ = first.state.foot_pos_m;
    have_contact_foot_ = true;
    m_.first_touchdown_s = first.time_s;
  }
}

// The sweep's SIMD lanes repeat this function's arithmetic for quiet samples
// (tools/src/sweep_core_lanes.cpp): a change here needs the same change there
// (tests/sweep_core_lanes_test.cpp fails on any bit that differs).
bool MetricsAccumulator::add(const Observation& obs, const ContactReport& contact, const Actuation& applied) {
  const HopperState& s = obs.state;
  ++m_.steps;
  const bool was_in_contact = cycle_.in_contact();
  const HopEvent ev = cycle_.update(obs, contact.body_touched_ground);
  const bool in_contact = cycle_.in_contact();
  const double height = z_of(s.body_pos_m) - slope_.along_h(s.body_pos_m) * tan_phi_;

  // Apex heights and flight lengths of real flights: a liftoff opens one, the contact
  // that turns out to be the next stance closes it (bounces inside it do not).
  if (in_real_flight_) apex_candidate_m_ = std::max(apex_candidate_m_, height);
  // (A stance seen only at its liftoff — coarse observation — closes it too.)
  if (in_real_flight_ && (ev == HopEvent::loaded || ev == HopEvent::liftoff)) {
    m_.apex_heights_m.push_back(apex_candidate_m_);
    const double flight = cycle_.contact_start_s() - cycle_.liftoff_s();
    if (m_.shortest_flight_s < 0.0 || flight < m_.shortest_flight_s) m_.shortest_flight_s = flight;
    in_real_flight_ = false;
  }
  if (ev == HopEvent::liftoff) {
    m_.stance_durations_s.push_back(cycle_.last_contact_s());
    in_real_flight_ = true;
    apex_candidate_m_ = height;
  }
  if (ev == HopEvent::touchdown && m_.first_touchdown_s < 0.0) m_.first_touchdown_s = obs.time_s;

  // Foot slip. Samples in contact at both ends count. So does a skip: the foot leaving
  // at a bounce's end and landing again within the bounce limit moves its footprint by
  // the along-slope distance between the two points (its arc through the air is not
  // slip, only where it comes down).
  // ds along the fall line (+ uphill); dc across it: a planar run has dc = 0, and the
  // path's |Δ| is |ds|.
  const Vec3 dfoot = s.foot_pos_m - prev_.state.foot_pos_m;
  const double ds = slope_.tangent.dot(dfoot);
  const double dc = slope_.across.dot(dfoot);
  if (was_in_contact && in_contact) {
    m_.foot_slip_path_m += dc == 0.0 ? std::abs(ds) : std::sqrt(ds * ds + dc * dc);
    m_.foot_slip_net_m += ds;
  } else if (ev == HopEvent::bounce) {
    gap_start_s_ = obs.time_s;
    gap_net_m_ = ds;
  } else if (gap_start_s_ >= 0.0) {
    gap_net_m_ += ds;
    if (obs.time_s - gap_start_s_ >= cycle_.def().bounce_max_s) {
      gap_start_s_ = -1.0;  // a real flight after all: not slip
    } else if (ev == HopEvent::touchdown) {
      m_.foot_slip_path_m += std::abs(gap_net_m_);
      m_.foot_slip_net_m += gap_net_m_;
      m_.foot_skip_path_m += std::abs(gap_net_m_);
      gap_start_s_ = -1.0;
    }
  }
  if (in_contact) {
    if (!have_contact_foot_) first_contact_foot_ = s.foot_pos_m;
    have_contact_foot_ = true;
    last_contact_foot_ = s.foot_pos_m;
  }
  m_.peak_penetration_m = std::max(m_.peak_penetration_m, contact.penetration_m);

  const Vec3 p = applied.force_on_body_N;
  const Vec3 d = prev_.state.body_pos_m - prev_.state.foot_pos_m;
  const double pmag = p.norm();
  m_.peak_force_N = std::max(m_.peak_force_N, pmag);
  // |d × P|; in the x–z plane its y component alone, |cross(d, P)|.
  const Vec3 couple = d.cross(p);
  m_.peak_couple_N_m = std::max(m_.peak_couple_N_m, (x_of(couple) == 0.0 && z_of(couple) == 0.0)
                                                        ? std::abs(y_of(couple)) : couple.norm());
  const Vec3 rel_vel = 0.5 * ((s.body_vel_m_s - s.foot_vel_m_s) + (prev_.state.body_vel_m_s - prev_.state.foot_vel_m_s));
  m_.actuator_work_J += p.dot(rel_vel) * dt_s_;
  m_.actuator_impulse_N_s += pmag * dt_s_;

  // max |alpha + phi|: the cycle's tilt of this observation (the same slope, so the same
  // bits as std::abs(leg_angle_rad(s) + slope_.phi_rad)). A tilt certainly below one
  // already counted cannot raise the maximum (rad_to_deg is monotonic), so its atan2 is
  // skipped; tan_max_tilt_ is the largest tan of a tilt counted exactly.
  const LegTilt& tilt = cycle_.tilt();
  if (!tilt.certainly_below(tan_max_tilt_)) {
    m_.max_tilt_from_normal_deg = std::max(m_.max_tilt_from_normal_deg, rad_to_deg(tilt.exact()));
    tan_max_tilt_ = std::max(tan_max_tilt_, tilt.tan_tilt());
  }
  const double hx = x_of(s.body_pos_m) - x_of(body_start_), hy = y_of(s.body_pos_m) - y_of(body_start_);
  m_.max_abs_drift_m = std::max(m_.max_abs_drift_m, hy == 0.0 ? std::abs(hx) : std::sqrt(hx * hx + hy * hy));
  prev_ = obs;

  if (ev == HopEvent::fall) {
    m_.fell = true;
    m_.fall_reason = cycle_.fall_reason();
    m_.fall_time_s = obs.time_s;
    return false;
  }
  return true;
}

MetricsAccumulator::QuietLane MetricsAccumulator::quiet_lane() const {
  QuietLane q;
  q.in_contact = cycle_.in_contact();
  q.in_stance = cycle_.in_stance();
  q.hop_pending = cycle_.hop_pending();
  q.in_real_flight = in_real_flight_;
  q.have_contact_foot = have_contact_foot_;
  q.contact_start_s = cycle_.contact_start_s();
  q.liftoff_s = cycle_.liftoff_s();
  q.gap_start_s = gap_start_s_;
  q.steps = m_.steps;
  q.tan_max_tilt = tan_max_tilt_;
  q.max_tilt_deg = m_.max_tilt_from_normal_deg;
  q.apex_candidate_m = apex_candidate_m_;
  q.slip_path_m = m_.foot_slip_path_m;
  q.slip_net_m = m_.foot_slip_net_m;
  q.peak_penetration_m = m_.peak_penetration_m;
  q.peak_force_N = m_.peak_force_N;
  q.peak_couple_N_m = m_.peak_couple_N_m;
  q.work_J = m_.actuator_work_J;
  q.impulse_N_s = m_.actuator_impulse_N_s;
  q.max_abs_drift_m = m_.max_abs_drift_m;
  q.last_contact_foot = last_contact_foot_;
  q.prev = prev_;
  return q;
}

void MetricsAccumulator::set_quiet_lane(const QuietLane& q) {
  m_.steps = q.steps;
  tan_max_tilt_ = q.tan_max_tilt;
  m_.max_tilt_from_normal_deg = q.max_tilt_deg;
  apex_candidate_m_ = q.apex_candidate_m;
  m_.foot_slip_path_m = q.slip_path_m;
  m_.foot_slip_net_m = q.slip_net_m;
  m_.peak_penetration_m = q.peak_penetration_m;
  m_.peak_force_N = q.peak_force_N;
  m_.peak_couple_N_m = q.peak_couple_N_m;
  m_.actuator_work_J = q.work_J;
  m_.actuator_impulse_N_s = q.impulse_N_s;
  m_.max_abs_drift_m = q.max_abs_drift_m;
  last_contact_foot_ = q.last_contact_foot;
  prev_ = q.prev;
}

RunMetrics MetricsAccumulator::finish(const Observation& last) {
  const Vec3 drift = last.state.body_pos_m - body_start_;
  const Vec3 com_drift = com_pos(hopper_, last.state) - com_start_;
  m_.drift_m = slope_.along_h(drift);
  m_.drift_across_m = slope_.across_h(drift);
  m_.drift_xy_m = y_of(drift) == 0.0 ? std::abs(x_of(drift)) : std::sqrt(x_of(drift) * x_of(drift) + y_of(drift) * y_of(drift));
  m_.com_drift_m = slope_.along_h(com_drift);
  m_.com_drift_across_m = slope_.across_h(com_drift);
  m_.foot_travel_m = have_contact_foot_ ? slope_.tangent.dot(last_contact_foot_ - first_contact_foot_) : 0.0;
  m_.hops = cycle_.hops();
  m_.stances = cycle_.stances();
  m_.bounces = cycle_.bounces();
  m_.contacts = cycle_.contacts();
  m_.longest_bounce_s = cycle_.longest_bounce_s();
  m_.sim_time_s = last.time_s;
  m_.energy_final_J = mechanical_energy_J(hopper_, gravity_, last.state);
  return m_;
}

}  // namespace hopslope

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
      frame_{x_of(slope_.tangent), y_of(slope_.tangent), z_of(slope_.tangent), x_of(slope_.across),
             y_of(slope_.across),  z_of(slope_.across),  slope_.planar(),       std::cos(slope_.heading_rad),
             std::sin(slope_.heading_rad), tan_phi_, dt_s_},
      prev_(first),
      body_start_(first.state.body_pos_m),
      com_start_(com_pos(hopper_, first.state)) {
  acc_.gap_start_s = -1.0;        // not skipping
  acc_.apex_candidate_m = -1e300;  // no flight yet
  acc_.body_start_x = x_of(body_start_);
  acc_.body_start_y = y_of(body_start_);
  cycle_.update(first);
  // A hop lasts at least a stance of ~pi·sqrt(m_b/k); reserve for far more hops than
  // can happen so the step loop never reallocates.
  const auto cap = static_cast<std::size_t>(model_->sim().duration_s / 0.01) + 16;
  m_.apex_heights_m.reserve(cap);
  m_.stance_durations_s.reserve(cap);
  m_.energy_initial_J = mechanical_energy_J(hopper_, gravity_, first.state);
  m_.bounce_limit_s = cycle_.def().bounce_max_s;
  if (cycle_.in_contact()) {
    first_contact_foot_ = first.state.foot_pos_m;
    acc_.last_contact_foot_x = x_of(first_contact_foot_);
    acc_.last_contact_foot_y = y_of(first_contact_foot_);
    acc_.last_contact_foot_z = z_of(first_contact_foot_);
    acc_.have_contact_foot = true;
    m_.first_touchdown_s = first.time_s;
  }
}

bool MetricsAccumulator::add(const Observation& obs, const ContactReport& contact, const Actuation& applied) {
  const HopperState& s = obs.state;
  const bool was_in_contact = cycle_.in_contact();
  const HopEvent ev = cycle_.update(obs, contact.body_touched_ground);
  const bool in_contact = cycle_.in_contact();
  if (in_contact && !acc_.have_contact_foot) first_contact_foot_ = s.foot_pos_m;

  // What every sample adds (lanes::metrics_sample(), shared with the sweep's lanes). The
  // tilt is the cycle's of this observation (the same slope, so the same bits as
  // std::abs(leg_angle_rad(s) + slope_.phi_rad)).
  const LegTilt& tilt = cycle_.tilt();
  const Vec3& p = applied.force_on_body_N;
  const lanes::MetricsSample<lanes::ScalarOps> x = lanes::metrics_sample<lanes::ScalarOps>(
      acc_, frame_, lanes::hopper_lane(s), lanes::hopper_lane(prev_.state), x_of(p), y_of(p), z_of(p),
      contact.penetration_m, was_in_contact, in_contact, tilt.lane(),
      [&](bool) { return std::pair<double, bool>{tilt.exact(), true}; });
  prev_ = obs;

  // Apex heights and flight lengths of real flights: a liftoff opens one, the contact
  // that turns out to be the next stance closes it (bounces inside it do not).
  // (A stance seen only at its liftoff — coarse observation — closes it too.)
  if (acc_.in_real_flight && (ev == HopEvent::loaded || ev == HopEvent::liftoff)) {
    m_.apex_heights_m.push_back(acc_.apex_candidate_m);
    const double flight = cycle_.contact_start_s() - cycle_.liftoff_s();
    if (m_.shortest_flight_s < 0.0 || flight < m_.shortest_flight_s) m_.shortest_flight_s = flight;
    acc_.in_real_flight = false;
  }
  if (ev == HopEvent::liftoff) {
    m_.stance_durations_s.push_back(cycle_.last_contact_s());
    acc_.in_real_flight = true;
    acc_.apex_candidate_m = x.height_m;
  }
  if (ev == HopEvent::touchdown && m_.first_touchdown_s < 0.0) m_.first_touchdown_s = obs.time_s;

  // Foot slip: samples in contact at both ends count (above). So does a skip: the foot
  // leaving at a bounce's end and landing again within the bounce limit moves its
  // footprint by the along-slope distance between the two points (its arc through the air
  // is not slip, only where it comes down).
  if (!(was_in_contact && in_contact)) {
    if (ev == HopEvent::bounce) {
      acc_.gap_start_s = obs.time_s;
      gap_net_m_ = x.ds_m;
    } else if (acc_.gap_start_s >= 0.0) {
      gap_net_m_ += x.ds_m;
      if (obs.time_s - acc_.gap_start_s >= cycle_.def().bounce_max_s) {
        acc_.gap_start_s = -1.0;  // a real flight after all: not slip
      } else if (ev == HopEvent::touchdown) {
        acc_.slip_path_m += std::abs(gap_net_m_);
        acc_.slip_net_m += gap_net_m_;
        m_.foot_skip_path_m += std::abs(gap_net_m_);
        acc_.gap_start_s = -1.0;
      }
    }
  }

  if (ev == HopEvent::fall) {
    m_.fell = true;
    m_.fall_reason = cycle_.fall_reason();
    m_.fall_time_s = obs.time_s;
    return false;
  }
  return true;
}

RunMetrics MetricsAccumulator::finish(const Observation& last) {
  m_.steps = static_cast<long long>(acc_.steps);
  m_.max_tilt_from_normal_deg = acc_.max_tilt_deg;
  m_.foot_slip_path_m = acc_.slip_path_m;
  m_.foot_slip_net_m = acc_.slip_net_m;
  m_.peak_penetration_m = acc_.peak_penetration_m;
  m_.peak_force_N = acc_.peak_force_N;
  m_.peak_couple_N_m = acc_.peak_couple_N_m;
  m_.actuator_work_J = acc_.work_J;
  m_.actuator_impulse_N_s = acc_.impulse_N_s;
  m_.max_abs_drift_m = acc_.max_abs_drift_m;
  const Vec3 last_contact_foot{acc_.last_contact_foot_x, acc_.last_contact_foot_y, acc_.last_contact_foot_z};
  const Vec3 drift = last.state.body_pos_m - body_start_;
  const Vec3 com_drift = com_pos(hopper_, last.state) - com_start_;
  m_.drift_m = slope_.along_h(drift);
  m_.drift_across_m = slope_.across_h(drift);
  m_.drift_xy_m = y_of(drift) == 0.0 ? std::abs(x_of(drift)) : std::sqrt(x_of(drift) * x_of(drift) + y_of(drift) * y_of(drift));
  m_.com_drift_m = slope_.along_h(com_drift);
  m_.com_drift_across_m = slope_.across_h(com_drift);
  m_.foot_travel_m = acc_.have_contact_foot ? slope_.tangent.dot(last_contact_foot - first_contact_foot_) : 0.0;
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

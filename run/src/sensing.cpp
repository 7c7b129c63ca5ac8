#include "hopslope/sensing.hpp"

#include <cmath>
#include <numbers>

namespace hopslope {

namespace {
int delay_samples(double delay_s, double dt_s) { return static_cast<int>(std::llround(delay_s / dt_s)); }
double quantise(double v, double q) { return q > 0.0 ? q * std::nearbyint(v / q) : v; }
Vec3 quantise(Vec3 v, double q) { return {quantise(x_of(v), q), quantise(y_of(v), q), quantise(z_of(v), q)}; }
}  // namespace

SensingLayer::SensingLayer(const SensingDef& def, double dt_s, bool three_d)
    : def_(def),
      three_d_(three_d),
      seed_(static_cast<std::uint64_t>(def.seed)),
      lag_gain_(def.actuator_bandwidth_Hz > 0.0 ? -std::expm1(-2.0 * std::numbers::pi * def.actuator_bandwidth_Hz * dt_s)
                                                : 1.0),
      sense_delay_(delay_samples(def.delay_s, dt_s)),
      act_delay_(delay_samples(def.actuator_delay_s, dt_s)),
      obs_ring_(static_cast<std::size_t>(sense_delay_) + 1),
      act_ring_(static_cast<std::size_t>(act_delay_) + 1) {}

Observation SensingLayer::measure(long long n, const Observation& truth) const {
  Observation o = truth;
  const std::uint64_t k = static_cast<std::uint64_t>(n);
  auto noise = [&](NoiseStream s, double sigma) {
    return sigma > 0.0 ? sigma * random_normal(seed_, static_cast<std::uint64_t>(s), k) : 0.0;
  };
  HopperState& s = o.state;
  // The lateral component's draw, in space only (else +0, which leaves y as it was).
  auto lateral = [&](NoiseStream st, double sigma) { return three_d_ ? noise(st, sigma) : 0.0; };
  if (def_.pos_noise_m > 0.0) {
    s.body_pos_m += Vec3{noise(NoiseStream::body_x, def_.pos_noise_m), lateral(NoiseStream::body_y, def_.pos_noise_m),
                         noise(NoiseStream::body_z, def_.pos_noise_m)};
    s.foot_pos_m += Vec3{noise(NoiseStream::foot_x, def_.pos_noise_m), lateral(NoiseStream::foot_y, def_.pos_noise_m),
                         noise(NoiseStream::foot_z, def_.pos_noise_m)};
  }
  if (def_.vel_noise_m_s > 0.0) {
    s.body_vel_m_s += Vec3{noise(NoiseStream::body_vx, def_.vel_noise_m_s), lateral(NoiseStream::body_vy, def_.vel_noise_m_s),
                           noise(NoiseStream::body_vz, def_.vel_noise_m_s)};
    s.foot_vel_m_s += Vec3{noise(NoiseStream::foot_vx, def_.vel_noise_m_s), lateral(NoiseStream::foot_vy, def_.vel_noise_m_s),
                           noise(NoiseStream::foot_vz, def_.vel_noise_m_s)};
  }
  // The leg angle alpha = atan2(dx, dz) of d = body − foot: its noise turns the body about
  // the foot by delta (|d| kept); the rate's adds omega·(dz, −dx) to the body's velocity,
  // which changes the leg rate (dz·ḋx − dx·ḋz)/|d|² by exactly omega and its length rate not at all.
  if (def_.leg_angle_noise_deg > 0.0) {
    const double delta = deg_to_rad(noise(NoiseStream::leg_angle, def_.leg_angle_noise_deg));
    // A rotation of the leg in its x–z plane (about y); y is kept.
    const Vec3 d = s.body_pos_m - s.foot_pos_m;
    const double c = std::cos(delta), sn = std::sin(delta);
    s.body_pos_m = s.foot_pos_m + Vec3{c * x_of(d) + sn * z_of(d), y_of(d), -sn * x_of(d) + c * z_of(d)};
  }
  if (def_.leg_rate_noise_deg_per_s > 0.0) {
    const double omega = deg_to_rad(noise(NoiseStream::leg_rate, def_.leg_rate_noise_deg_per_s));
    const Vec3 d = s.body_pos_m - s.foot_pos_m;
    s.body_vel_m_s += omega * Vec3{z_of(d), 0.0, -x_of(d)};
  }
  if (def_.contact_miss_prob > 0.0 || def_.contact_false_prob > 0.0) {
    const double u = random_uniform(seed_, static_cast<std::uint64_t>(NoiseStream::contact), k);
    if (o.phase == ContactPhase::stance && u < def_.contact_miss_prob) o.phase = ContactPhase::flight;
    else if (o.phase == ContactPhase::flight && u < def_.contact_false_prob) o.phase = ContactPhase::stance;
  }
  s.body_pos_m = quantise(s.body_pos_m, def_.pos_quantum_m);
  s.foot_pos_m = quantise(s.foot_pos_m, def_.pos_quantum_m);
  s.body_vel_m_s = quantise(s.body_vel_m_s, def_.vel_quantum_m_s);
  s.foot_vel_m_s = quantise(s.foot_vel_m_s, def_.vel_quantum_m_s);
  return o;
}

Observation SensingLayer::sense(long long n, const Observation& truth) {
  const std::size_t slots = obs_ring_.size();
  const Observation m = measure(n, truth);
  if (obs_count_ == 0) {
    // Before the first delayed reading exists, the robot sees its first one.
    for (Observation& o : obs_ring_) o = m;
  }
  obs_ring_[static_cast<std::size_t>(obs_count_ % static_cast<long long>(slots))] = m;
  ++obs_count_;
  // The slot written sense_delay_ samples ago (the oldest one in the ring).
  return obs_ring_[static_cast<std::size_t>(obs_count_ % static_cast<long long>(slots))];
}

Actuation SensingLayer::actuate(const Actuation& command) {
  const std::size_t slots = act_ring_.size();
  // Before the first command has come through, the actuator gives no force (slots start at 0).
  act_ring_[static_cast<std::size_t>(act_count_ % static_cast<long long>(slots))] = command;
  ++act_count_;
  const Actuation due = act_ring_[static_cast<std::size_t>(act_count_ % static_cast<long long>(slots))];
  lagged_ = lag_gain_ == 1.0 ? due.force_on_body_N : lagged_ + lag_gain_ * (due.force_on_body_N - lagged_);
  return {quantise(lagged_, def_.actuator_quantum_N)};
}

}  // namespace hopslope

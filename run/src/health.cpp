#include "hopslope/health.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace hopslope {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::ok: return "ok";
    case RunStatus::diverged: return "diverged";
    case RunStatus::engine_error: return "engine_error";
    case RunStatus::interrupted: return "interrupted";
    case RunStatus::controller_error: return "controller_error";
    case RunStatus::crashed: return "crashed";
  }
  return "?";
}

namespace {

// x − x is +0 for a finite x and NaN for ±inf or NaN, so a sum of such differences is
// finite exactly when every term's x is: one test instead of one per component.
double nan_unless_finite(const Vec3& v) { return (x_of(v) - x_of(v)) + (y_of(v) - y_of(v)) + (z_of(v) - z_of(v)); }

bool finite(const Vec3& v) { return std::isfinite(nan_unless_finite(v)); }

bool finite(const HopperState& s) {
  return std::isfinite((nan_unless_finite(s.body_pos_m) + nan_unless_finite(s.body_vel_m_s)) +
                       (nan_unless_finite(s.foot_pos_m) + nan_unless_finite(s.foot_vel_m_s)));
}

}  // namespace

HealthMonitor::HealthMonitor(const ModelPtr& model, const Observation& first)
    : hopper_(model->hopper()),
      gravity_(model->gravity_m_s2()),
      dt_s_(model->dt_s()),
      energy_scale_j_(0.0),
      penetration_limit_m_(hopper_.foot_radius_m),
      frame_{hopper_.body_mass_kg,  hopper_.foot_mass_kg, hopper_.spring_k_N_per_m, hopper_.rest_length_m,
             gravity_, dt_s_, penetration_limit_m_},
      last_ok_(first) {
  lane_.energy0_J = mechanical_energy_J(hopper_, gravity_, first.state);
  const double e0 = lane_.energy0_J;
  // The energy the robot has above the slope point under its starting foot: E0 less the
  // potential energy of the whole robot at that surface height.
  const double total_mass = hopper_.body_mass_kg + hopper_.foot_mass_kg;
  const double surface_z = model->slope().along_h(first.state.foot_pos_m) * std::tan(model->slope().phi_rad);
  energy_scale_j_ = std::max(e0 - total_mass * gravity_ * surface_z,
                             total_mass * gravity_ * hopper_.foot_radius_m);
  lane_.energy_allowance_J = kEnergyAllowance * energy_scale_j_;
  if (!finite(first.state) || !std::isfinite(e0)) {
    fail(RunStatus::diverged, "initial state is not finite", 0, first.time_s);
  }
}

bool HealthMonitor::fail(RunStatus s, const char* what, long long sample, double time_s, double value,
                         double limit) {
  if (status_ != RunStatus::ok) return false;
  bad_value_ = value;
  bad_limit_ = limit;
  status_ = s;
  what_ = what;
  failed_sample_ = sample;
  failed_time_s_ = time_s;
  return false;
}

bool HealthMonitor::check_command(long long sample, double time_s, const Actuation& command) {
  if (status_ != RunStatus::ok) return false;
  if (finite(command.force_on_body_N)) return true;
  return fail(RunStatus::diverged, "actuator command is not finite", sample, time_s);
}

void HealthMonitor::interrupt(long long sample, double time_s) {
  fail(RunStatus::interrupted, "stopped by a signal", sample, time_s);
}

bool HealthMonitor::check(long long sample, const Observation& obs, const ContactReport& contact,
                          const Actuation& applied, const Engine& engine) {
  if (status_ != RunStatus::ok) return false;
  const std::string_view fault = engine.fault();
  if (!fault.empty()) {
    const std::size_t n = std::min(fault.size(), sizeof engine_message_ - 1);
    std::memcpy(engine_message_, fault.data(), n);
    engine_message_[n] = '\0';
    return fail(RunStatus::engine_error, "engine reported", sample, obs.time_s);
  }
  // The previous sample's state is last_ok_'s: a check that fails ends the checking.
  const HopperState& s = obs.state;
  const Vec3& p = applied.force_on_body_N;
  const lanes::HealthSample<lanes::ScalarOps> x =
      lanes::health_sample<lanes::ScalarOps>(frame_, lane_, lanes::hopper_lane(s), lanes::hopper_lane(last_ok_.state),
                                             x_of(p), y_of(p), z_of(p), obs.time_s, contact.penetration_m);
  if (lanes::health_passes<lanes::ScalarOps>(frame_, lane_, x)) {
    lanes::health_record<lanes::ScalarOps>(lane_, x);
    last_ok_ = obs;
    last_ok_sample_ = sample;
    return true;
  }
  // Which check failed, with what check() records up to it.
  if (!std::isfinite(obs.time_s) || !finite(s)) return fail(RunStatus::diverged, "state is not finite", sample, obs.time_s);
  if (!finite(applied.force_on_body_N)) {
    return fail(RunStatus::diverged, "actuator command is not finite", sample, obs.time_s);
  }
  lane_.work_J = x.work_J;
  if (!std::isfinite(x.excess_J)) return fail(RunStatus::diverged, "energy is not finite", sample, obs.time_s);
  lane_.max_excess_J = std::max(lane_.max_excess_J, x.excess_J);
  if (x.excess_J > energy_allowance_J()) {
    return fail(RunStatus::diverged, "energy rose beyond what the actuator's work explains (E - E0 - W > allowance, J)",
                sample, obs.time_s, x.excess_J, energy_allowance_J());
  }
  lane_.max_penetration_m = std::max(lane_.max_penetration_m, contact.penetration_m);
  return fail(RunStatus::diverged, "foot sank deeper than foot_radius_m into the slope (m)", sample, obs.time_s,
              contact.penetration_m, penetration_limit_m_);
}

std::string HealthMonitor::reason() const {
  if (status_ == RunStatus::ok) return "";
  std::string r = what_;
  if (status_ == RunStatus::engine_error) {
    r += ": ";
    r += engine_message_;
  } else if (!std::isnan(bad_limit_)) {  // a bound was exceeded: say by how much
    r += ": " + format_double(bad_value_) + " > " + format_double(bad_limit_);
  }
  return r;
}

}  // namespace hopslope

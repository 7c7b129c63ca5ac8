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
      energy0_j_(mechanical_energy_J(hopper_, gravity_, first.state)),
      energy_scale_j_(0.0),
      penetration_limit_m_(hopper_.foot_radius_m),
      last_ok_(first) {
  // The energy the robot has above the slope point under its starting foot: E0 less the
  // potential energy of the whole robot at that surface height.
  const double total_mass = hopper_.body_mass_kg + hopper_.foot_mass_kg;
  const double surface_z = model->slope().along_h(first.state.foot_pos_m) * std::tan(model->slope().phi_rad);
  energy_scale_j_ = std::max(energy0_j_ - total_mass * gravity_ * surface_z,
                             total_mass * gravity_ * hopper_.foot_radius_m);
  if (!finite(first.state) || !std::isfinite(energy0_j_)) {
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

// The sweep's SIMD lanes repeat this function's arithmetic for quiet samples
// (tools/src/sweep_core_lanes.cpp): a change here needs the same change there
// (tests/sweep_core_lanes_test.cpp fails on any bit that differs).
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
  const HopperState& s = obs.state;
  if (!std::isfinite(obs.time_s) || !finite(s)) return fail(RunStatus::diverged, "state is not finite", sample, obs.time_s);
  if (!finite(applied.force_on_body_N)) {
    return fail(RunStatus::diverged, "actuator command is not finite", sample, obs.time_s);
  }

  // Actuator work over the sample, as the metrics count it: P · (mean relative velocity) dt.
  // The previous sample's state is last_ok_'s: a check that fails ends the checking.
  const HopperState& prev = last_ok_.state;
  const Vec3 rel_vel = 0.5 * ((s.body_vel_m_s - s.foot_vel_m_s) + (prev.body_vel_m_s - prev.foot_vel_m_s));
  work_j_ += applied.force_on_body_N.dot(rel_vel) * dt_s_;
  const double excess = mechanical_energy_J(hopper_, gravity_, s) - energy0_j_ - work_j_;
  if (!std::isfinite(excess)) return fail(RunStatus::diverged, "energy is not finite", sample, obs.time_s);
  max_excess_j_ = std::max(max_excess_j_, excess);
  if (excess > energy_allowance_J()) {
    return fail(RunStatus::diverged, "energy rose beyond what the actuator's work explains (E - E0 - W > allowance, J)",
                sample, obs.time_s, excess, energy_allowance_J());
  }

  max_penetration_m_ = std::max(max_penetration_m_, contact.penetration_m);
  if (!(contact.penetration_m <= penetration_limit_m_)) {
    return fail(RunStatus::diverged, "foot sank deeper than foot_radius_m into the slope (m)", sample, obs.time_s,
                contact.penetration_m, penetration_limit_m_);
  }
  last_ok_ = obs;
  last_ok_sample_ = sample;
  return true;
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

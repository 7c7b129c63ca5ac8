#pragma once
// Numerical health of a run, checked after every sample by the runner (run_loop): a
// state that is no longer finite, mechanical energy rising beyond what the actuator's
// work explains, a foot sunk deeper than its own radius, or a warning or error the engine
// reported. The first failed check ends the run with a status other than `ok`; no drift
// is reported as a number for such a run. docs/results.md ("Numerical health") gives the
// bounds and the margins measured on healthy runs. Nothing here allocates after
// construction.
#include <limits>
#include <string>
#include <string_view>

#include "hopslope/detail/health_lane.hpp"
#include "hopslope/engine.hpp"

namespace hopslope {

enum class RunStatus {
  ok,            // the run finished (or the robot fell) with every check passed
  diverged,      // a check on the state failed: non-finite values, energy, penetration
  engine_error,  // the engine reported a warning or error of its own
  interrupted,   // stopped by SIGINT/SIGTERM before the end
  controller_error,  // the controller threw (controller.hpp: ControllerError or anything else)
  crashed,       // an isolated run whose worker process died in it (a signal): no result
};
const char* to_string(RunStatus s);

// The energy allowance: E(t) <= E0 + W_actuator(t) + kEnergyAllowance * E_scale, with
// E_scale the energy the robot starts with above the slope point under its foot
// (kinetic + spring + M g (z − z_surface(x_f0)), at least M g foot_radius_m).
// The largest excess measured on healthy runs is written in docs/results.md.
inline constexpr double kEnergyAllowance = 1.0;

class HealthMonitor {
 public:
  // Reads the model once, here (it keeps none of it but the hopper's definition).
  HealthMonitor(const ModelPtr& model, const Observation& first);

  // After each sample: the state after it, its contact report and the actuation applied
  // during it. Returns false (and keeps the first failure) once a check fails.
  bool check(long long sample, const Observation& obs, const ContactReport& contact, const Actuation& applied,
             const Engine& engine);
  // Before each sample: the command about to be applied. A non-finite command never
  // reaches an engine (false: the run ends diverged at `sample`).
  bool check_command(long long sample, double time_s, const Actuation& command);
  // Marks the run as stopped by a signal after `sample` samples.
  void interrupt(long long sample, double time_s);

  RunStatus status() const { return status_; }
  // The last observation that passed every check (the first one before any step).
  const Observation& last_healthy() const { return last_ok_; }
  long long last_healthy_sample() const { return last_ok_sample_; }
  long long failed_sample() const { return failed_sample_; }  // -1 while healthy
  double failed_time_s() const { return failed_time_s_; }
  // What failed, in words (built after the run; allocates).
  std::string reason() const;

  double energy_scale_J() const { return energy_scale_j_; }
  double energy_allowance_J() const { return lane_.energy_allowance_J; }
  // Largest E(t) − E0 − W(t) seen so far, and its ratio to E_scale.
  double max_energy_excess_J() const { return lane_.max_excess_J; }
  double max_penetration_m() const { return lane_.max_penetration_m; }
  double penetration_limit_m() const { return penetration_limit_m_; }

  // What check() reads and writes at a sample that passes (lanes::health_sample(), which
  // check() and the sweep's lanes share), and the constants it reads. A caller that
  // computed such samples itself sets the state back with set_lane() and the last
  // observation that passed.
  const lanes::HealthLane<lanes::ScalarOps>& lane() const { return lane_; }
  lanes::HealthLane<lanes::ScalarOps>& lane() { return lane_; }
  const lanes::HealthFrame& frame() const { return frame_; }
  void set_last_healthy(const Observation& obs, long long sample) {
    last_ok_ = obs;
    last_ok_sample_ = sample;
  }

 private:
  // Keeps the first failure; `value` and `limit` (NaN: none) are the numbers that failed a bound.
  bool fail(RunStatus s, const char* what, long long sample, double time_s, double value = kNoValue,
            double limit = kNoValue);
  static constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

  HopperDef hopper_;
  double gravity_;
  double dt_s_;
  double energy_scale_j_;
  double penetration_limit_m_;
  lanes::HealthFrame frame_;
  lanes::HealthLane<lanes::ScalarOps> lane_{};  // E0, the allowance, W, the largest excess and penetration
  Observation last_ok_;
  long long last_ok_sample_ = 0;
  double bad_value_ = kNoValue;  // the value that failed a bound, for reason()
  double bad_limit_ = kNoValue;

  RunStatus status_ = RunStatus::ok;
  const char* what_ = "";
  char engine_message_[256] = {};
  long long failed_sample_ = -1;
  double failed_time_s_ = 0.0;
};

}  // namespace hopslope

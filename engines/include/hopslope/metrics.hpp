#pragma once
// Run metrics of SPEC §4, accumulated sample by sample without allocation
// (the per-hop lists are reserved when the run is set up).
#include <string>
#include <vector>

#include "hopslope/engine.hpp"

namespace hopslope {

struct RunMetrics {
  double drift_m = 0.0;              // x_b(end) − x_b(0)
  double com_drift_m = 0.0;          // x_c(end) − x_c(0), the centre of mass (flight rotation of the leg cannot move it)
  double along_slope_m = 0.0;        // foot travel along the slope, t·(r_f(end) − r_f(first touchdown))
  int hops = 0;                      // liftoffs after a stance of at least kMinHopStance_s
  int foot_bounces = 0;              // liftoffs after a shorter stance (the foot bouncing)
  int touchdowns = 0;
  bool fell = false;
  double fall_time_s = -1.0;
  std::string fall_reason;           // "" | "body touched the slope" | "leg tilt beyond fall_tilt_deg"
  long long steps = 0;
  double sim_time_s = 0.0;
  double first_touchdown_s = -1.0;
  std::vector<double> apex_heights_m;     // body height above the slope (vertical) at each flight's apex
  std::vector<double> stance_durations_s;
  double foot_slip_m = 0.0;          // path length of the foot along the slope while in stance
  double peak_penetration_m = 0.0;
  double peak_force_n = 0.0;         // max |P|
  double peak_couple_nm = 0.0;       // max |d × P| (hip couple)
  double actuator_work_j = 0.0;      // ∫ P·(v_b − v_f) dt
  double actuator_impulse_ns = 0.0;  // ∫ |P| dt
  double energy_initial_j = 0.0;
  double energy_final_j = 0.0;
  double max_tilt_from_normal_deg = 0.0;  // max |alpha + phi|
  double max_abs_drift_m = 0.0;
};

// Stances shorter than this are foot bounces, not hops (a hop's stance is ~43 ms here).
inline constexpr double kMinHopStance_s = 0.005;

class MetricsAccumulator {
 public:
  MetricsAccumulator(const Scenario& sc, const Observation& first);
  // After each step: the state after it, the actuation that was applied during it.
  // Returns false once the robot has fallen (the run stops there).
  bool add(const Observation& obs, const ContactReport& contact, const Actuation& applied);
  RunMetrics finish(const Observation& last);

 private:
  HopperDef hopper_;
  Slope slope_;
  double dt_s_;
  double gravity_;
  double fall_tilt_rad_;
  Observation prev_;
  Vec2 body_start_;
  Vec2 com_start_;
  RunMetrics m_;
  double stance_start_s_ = 0.0;
  double apex_candidate_m_ = -1e300;
  Vec2 first_foot_{};
  bool have_first_foot_ = false;
};

}  // namespace hopslope

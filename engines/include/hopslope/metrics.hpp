#pragma once
// Run metrics, accumulated sample by sample without allocation (the per-hop lists are
// reserved when the run is set up). The phases — stance, bounce, liftoff, hop, fall —
// come from the hop cycle (hop_cycle.hpp), the same definition the compensator uses;
// docs/model.md defines every metric.
#include <string>
#include <vector>

#include "hopslope/engine.hpp"
#include "hopslope/hop_cycle.hpp"

namespace hopslope {

struct RunMetrics {
  // The body's horizontal displacement r_b(end) − r_b(0): its component along the fall
  // line's heading (+ uphill; x for a planar slope), across it (+ to the left of uphill; y),
  // and its length in the x–y plane. A planar run has drift_across_m = 0 and
  // drift_xy_m = |drift_m|.
  double drift_m = 0.0;
  double drift_across_m = 0.0;
  double drift_xy_m = 0.0;
  double com_drift_m = 0.0;          // the centre of mass's, along the fall line (flight rotation of the leg cannot move it)
  double com_drift_across_m = 0.0;   // ... across it
  double max_abs_drift_m = 0.0;      // max over the run of the body's horizontal distance from its start (x–y)
  // The foot's along-slope displacement between its first and its last sample in
  // contact: both points lie on the slope, so no height can enter it.
  double foot_travel_m = 0.0;
  // The foot's motion along the slope while on the ground: over samples that start and
  // end in contact, plus each skip — a flight from a bounce's end to the next contact,
  // shorter than the bounce limit — as the along-slope distance from where the foot
  // left to where it came down. The touchdown sample itself (the impact) and real
  // flights are not slip.
  double foot_slip_path_m = 0.0;     // path length, sum of |Δs|
  double foot_slip_net_m = 0.0;      // net displacement, sum of Δs (+ uphill)
  double foot_skip_path_m = 0.0;     // the part of foot_slip_path_m made by skips
  int hops = 0;                      // completed stance → flight cycles (hop_cycle.hpp)
  int stances = 0;                   // contacts that carried the body
  int bounces = 0;                   // contacts shorter than the bounce limit
  int contacts = 0;                  // every contact: stances + bounces (+ one still open)
  double longest_bounce_s = 0.0;
  double bounce_limit_s = 0.0;       // the hop cycle's bounce_max_s for this hopper
  bool fell = false;
  double fall_time_s = -1.0;
  std::string fall_reason;           // "" | "body touched the slope" | "leg tilt beyond fall_tilt_deg"
  long long steps = 0;
  double sim_time_s = 0.0;
  double first_touchdown_s = -1.0;   // the first contact of any kind
  std::vector<double> apex_heights_m;     // body height above the slope (vertical) at the apex of each real
                                          // flight: from a liftoff to the next stance, bounces inside it
  std::vector<double> stance_durations_s; // each stance that ended in a liftoff
  double shortest_flight_s = -1.0;   // shortest real flight (liftoff → next stance); -1: none completed
  double peak_penetration_m = 0.0;
  double peak_force_N = 0.0;         // max |P|
  double peak_couple_N_m = 0.0;      // max |d × P| (hip couple)
  double actuator_work_J = 0.0;      // ∫ P·(v_b − v_f) dt
  double actuator_impulse_N_s = 0.0; // ∫ |P| dt
  double energy_initial_J = 0.0;
  double energy_final_J = 0.0;
  double max_tilt_from_normal_deg = 0.0;  // max angle of the leg from the slope normal (|alpha + phi| in the plane)
};

class MetricsAccumulator {
 public:
  // Holds the model (shared, read-only) for its whole life.
  MetricsAccumulator(ModelPtr model, const Observation& first);
  // After each step: the state after it, the actuation that was applied during it.
  // Returns false once the robot has fallen (the run stops there).
  bool add(const Observation& obs, const ContactReport& contact, const Actuation& applied);
  RunMetrics finish(const Observation& last);
  // The last observation given to add() (the first one before any).
  const Observation& last_observation() const { return prev_; }

  // A quiet sample is one at which add() finds no hop-cycle event, no fall, no skip in
  // progress and no first contact foot: it only advances the accumulators below. The
  // sweep's SIMD lanes (sweep_core_lanes.cpp) compute such samples outside this object,
  // bit for bit as add() does, and hand every other sample to add(); QuietLane is what
  // they read (its first two lines) and write (the rest).
  struct QuietLane {
    bool in_contact = false, in_stance = false, hop_pending = false, in_real_flight = false, have_contact_foot = false;
    double contact_start_s = 0.0, liftoff_s = 0.0, gap_start_s = 0.0;
    long long steps = 0;
    double tan_max_tilt = 0.0, max_tilt_deg = 0.0;
    double apex_candidate_m = 0.0, slip_path_m = 0.0, slip_net_m = 0.0, peak_penetration_m = 0.0, peak_force_N = 0.0,
           peak_couple_N_m = 0.0, work_J = 0.0, impulse_N_s = 0.0, max_abs_drift_m = 0.0;
    Vec3 last_contact_foot = Vec3::Zero();
    Observation prev;
  };
  QuietLane quiet_lane() const;
  void set_quiet_lane(const QuietLane& q);  // writes all but the first two lines
  const HopCycle& cycle() const { return cycle_; }
  const Vec3& body_start() const { return body_start_; }
  const Slope& slope() const { return slope_; }
  double tan_phi() const { return tan_phi_; }
  double dt_s() const { return dt_s_; }

 private:
  ModelPtr model_;
  const HopperDef& hopper_;
  const Slope& slope_;
  double tan_phi_;                   // tan(phi), once: the height above the slope is read every sample
  double dt_s_;
  double gravity_;
  HopCycle cycle_;
  Observation prev_;
  Vec3 body_start_ = Vec3::Zero();
  Vec3 com_start_ = Vec3::Zero();
  RunMetrics m_;
  double tan_max_tilt_ = 0.0;        // see add(): tilts certainly below this one do not raise the max
  double apex_candidate_m_ = -1e300;
  bool in_real_flight_ = false;      // between a liftoff and the next stance
  double gap_start_s_ = -1.0;        // end of the last bounce (-1: not skipping)
  double gap_net_m_ = 0.0;          // the footprint's along-slope move since then, kept if it lands in time
  Vec3 first_contact_foot_ = Vec3::Zero();
  Vec3 last_contact_foot_ = Vec3::Zero();
  bool have_contact_foot_ = false;
};

}  // namespace hopslope

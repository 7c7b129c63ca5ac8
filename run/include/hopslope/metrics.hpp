#pragma once
// Run metrics, accumulated sample by sample without allocation (the per-hop lists are
// reserved when the run is set up). The phases — stance, bounce, liftoff, hop, fall —
// come from the hop cycle (hop_cycle.hpp), the same definition the compensator uses;
// docs/model.md defines every metric.
#include <string>
#include <vector>

#include "hopslope/detail/metrics_lane.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/hop_cycle.hpp"

namespace hopslope {

// How run.json writes a metric: its value, or null where the value is not one.
enum class MetricJson {
  value,             // always the value
  null_unless_ok,    // null for a run that did not end healthy (the drift family: no number is reported)
  null_if_negative,  // null while the value is its -1 "none yet" (no flight completed, no contact)
  null_unless_fell,  // null unless the robot fell
};

// The metric table: every metric of a run, written once. Each row declares the field of
// RunMetrics below and says how the outputs show it (tools/src/report.cpp reads this table
// for run.json, summary.csv and a sweep's results.csv):
//   X(type, key, initial value, unit, MetricJson rule, summary.csv column, results.csv column, meaning)
// A column number orders that file's columns among the run's other fields (report.cpp's
// result_fields()); 0: not in that file. A new metric is a row here (the next free column
// numbers, or 0), its computation in MetricsAccumulator (metrics.cpp) and its definition in
// docs/model.md.
#define HOPSLOPE_RUN_METRICS(X)                                                                                      \
  /* The body's horizontal displacement r_b(end) - r_b(0): along the fall line's heading (+ uphill; x for a      \
     planar slope), across it (+ to the left of uphill; y), and its length in the x-y plane. A planar run has    \
     drift_across_m = 0 and drift_xy_m = |drift_m|. */                                                              \
  X(double, drift_m, 0.0, "m", null_unless_ok, 6, 2, "body's horizontal displacement along the fall line (+ uphill)") \
  X(double, drift_across_m, 0.0, "m", null_unless_ok, 22, 13, "body's horizontal displacement across the fall line (+ left of uphill)") \
  X(double, drift_xy_m, 0.0, "m", null_unless_ok, 23, 14, "length of the body's horizontal (x-y) displacement")        \
  /* The centre of mass's (flight rotation of the leg cannot move it). */                                           \
  X(double, com_drift_m, 0.0, "m", null_unless_ok, 7, 7, "centre of mass's displacement along the fall line")          \
  X(double, com_drift_across_m, 0.0, "m", null_unless_ok, 0, 0, "centre of mass's displacement across the fall line")  \
  X(double, max_abs_drift_m, 0.0, "m", null_unless_ok, 8, 6, "max over the run of the body's horizontal distance from its start (x-y)") \
  /* The foot's along-slope displacement between its first and its last sample in contact: both points lie on   \
     the slope, so no height can enter it. */                                                                       \
  X(double, foot_travel_m, 0.0, "m", null_unless_ok, 0, 0, "foot's along-slope displacement, first to last contact") \
  /* The foot's motion along the slope while on the ground: over samples that start and end in contact, plus    \
     each skip (a flight from a bounce's end to the next contact, shorter than the bounce limit) as the          \
     along-slope distance from where the foot left to where it came down. The touchdown sample itself (the       \
     impact) and real flights are not slip. */                                                                      \
  X(double, foot_slip_path_m, 0.0, "m", value, 12, 8, "foot slip path length, sum of |ds|")                          \
  X(double, foot_slip_net_m, 0.0, "m", value, 0, 0, "foot slip net displacement, sum of ds (+ uphill)")              \
  X(double, foot_skip_path_m, 0.0, "m", value, 0, 0, "the part of foot_slip_path_m made by skips")                   \
  X(int, hops, 0, "1", value, 9, 5, "completed stance -> flight cycles (hop_cycle.hpp)")                              \
  X(int, stances, 0, "1", value, 0, 0, "contacts that carried the body")                                              \
  X(int, bounces, 0, "1", value, 0, 0, "contacts shorter than the bounce limit")                                      \
  X(int, contacts, 0, "1", value, 0, 0, "every contact: stances + bounces (+ one still open)")                         \
  X(double, longest_bounce_s, 0.0, "s", value, 0, 0, "longest bounce")                                                \
  X(double, bounce_limit_s, 0.0, "s", value, 0, 0, "the hop cycle's bounce_max_s for this hopper")                     \
  X(bool, fell, false, "-", value, 10, 3, "whether the robot fell")                                                   \
  X(double, fall_time_s, -1.0, "s", null_unless_fell, 11, 4, "time of the fall")                                      \
  X(std::string, fall_reason, {}, "-", value, 0, 0, "\"\" | \"body touched the slope\" | \"leg tilt beyond fall_tilt_deg\"") \
  X(long long, steps, 0, "1", value, 17, 0, "samples run")                                                            \
  X(double, sim_time_s, 0.0, "s", value, 18, 0, "simulated time")                                                     \
  X(double, first_touchdown_s, -1.0, "s", null_if_negative, 0, 0, "the first contact of any kind (-1: none)")          \
  /* Body height above the slope (vertical) at the apex of each real flight: from a liftoff to the next stance, \
     bounces inside it. */                                                                                          \
  X(std::vector<double>, apex_heights_m, {}, "m", value, 0, 0, "body height above the slope at each real flight's apex") \
  X(std::vector<double>, stance_durations_s, {}, "s", value, 0, 0, "each stance that ended in a liftoff")              \
  X(double, shortest_flight_s, -1.0, "s", null_if_negative, 0, 0, "shortest real flight, liftoff -> next stance (-1: none completed)") \
  X(double, peak_penetration_m, 0.0, "m", value, 13, 0, "deepest foot penetration")                                   \
  X(double, peak_force_N, 0.0, "N", value, 14, 0, "max |P|")                                                          \
  X(double, peak_couple_N_m, 0.0, "N m", value, 15, 0, "max |d x P| (hip couple)")                                    \
  X(double, actuator_work_J, 0.0, "J", value, 16, 0, "integral of P.(v_b - v_f) dt")                                  \
  X(double, actuator_impulse_N_s, 0.0, "N s", value, 0, 0, "integral of |P| dt")                                      \
  X(double, energy_initial_J, 0.0, "J", value, 0, 0, "total energy at the start")                                     \
  X(double, energy_final_J, 0.0, "J", value, 0, 0, "total energy at the end")                                         \
  X(double, max_tilt_from_normal_deg, 0.0, "deg", value, 0, 0, "max angle of the leg from the slope normal (|alpha + phi| in the plane)")

// A run's metrics (the table above), accumulated sample by sample by MetricsAccumulator.
struct RunMetrics {
#define HOPSLOPE_METRIC_FIELD(type, key, init, ...) type key = init;
  HOPSLOPE_RUN_METRICS(HOPSLOPE_METRIC_FIELD)
#undef HOPSLOPE_METRIC_FIELD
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

  // What add() advances at every sample (lanes::metrics_sample(), which add() and the
  // sweep's lanes share) and the constants it reads. A caller that computed such samples
  // itself sets the state back with lane() and set_last_observation().
  const lanes::MetricsLane<lanes::ScalarOps>& lane() const { return acc_; }
  lanes::MetricsLane<lanes::ScalarOps>& lane() { return acc_; }
  const lanes::MetricsFrame& frame() const { return frame_; }
  void set_last_observation(const Observation& obs) { prev_ = obs; }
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
  lanes::MetricsFrame frame_;
  Observation prev_;
  Vec3 body_start_ = Vec3::Zero();
  Vec3 com_start_ = Vec3::Zero();
  RunMetrics m_;  // the per-hop lists, the events' numbers; the accumulators are acc_'s until finish()
  // The accumulators (see add()): 0 / false but for the two the constructor sets.
  lanes::MetricsLane<lanes::ScalarOps> acc_{};
  double gap_net_m_ = 0.0;          // the footprint's along-slope move since gap_start_s, kept if it lands in time
  Vec3 first_contact_foot_ = Vec3::Zero();
};

}  // namespace hopslope

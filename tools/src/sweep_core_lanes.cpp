// Core-model runs as lanes of one CoreBatch, each with its own compensator (see
// sweep_core_lanes.hpp). The per-lane bookkeeping is run_scenario()'s, in the same order.
#include "hopslope/sweep_core_lanes.hpp"

#include <memory>
#include <optional>
#include <stdexcept>

#include "hopslope/core_contact.hpp"
#include "hopslope/report.hpp"

namespace hopslope {

std::string core_model_key(const Scenario& sc) {
  // The parameters a CoreModel is not built from (make_core_model reads the hopper, the
  // ground, dt, gravity and the integrator); each must be a key of the parameter table, so
  // that a renamed key fails here instead of silently splitting batches.
  static const char* const kNotInModel[] = {
      "drop_height_m",   "tilt_deg",         "foot_x_m",           "leg_stretch_m",   "duration_s",
      "fall_tilt_deg",   "decimation",       "control",            "gamma_kg_per_s",  "stance_window_s",
      "touchdown_angle_deg", "control_rate_hz", "servo_time_s",    "min_horizon_s",   "eq11_flight_weight",
      "arrive_early_s",  "assumed_mu",       "friction_use",       "impact_model",
      "assumed_slope_error_deg", "assumed_body_mass_kg", "assumed_foot_mass_kg", "assumed_spring_k_N_per_m",
      // The sensing layer (each lane has its own, as run_scenario() does).
      "sense_pos_noise_m", "sense_vel_noise_m_s", "sense_leg_angle_noise_deg", "sense_leg_rate_noise_deg_per_s",
      "contact_miss_prob", "contact_false_prob", "sense_delay_s", "sense_pos_quantum_m", "sense_vel_quantum_m_s",
      "actuator_delay_s", "actuator_bandwidth_Hz", "actuator_quantum_N", "seed"};
  nlohmann::json p = params_json(sc);
  for (const char* k : kNotInModel) {
    if (!p.contains(k)) throw std::logic_error(std::string("core_model_key: '") + k + "' is not a parameter key");
    p.erase(k);
  }
  return p.dump();
}

namespace {

struct LaneRun {
  const Scenario* sc = nullptr;
  std::unique_ptr<Engine> engine;  // the core engine of this scenario: its settings, its fault()
  std::optional<Compensator> comp;
  std::optional<MetricsAccumulator> metrics;
  std::optional<HealthMonitor> health;
  CoreState start;
  Observation obs;
  std::optional<SensingLayer> sensing;  // only when a knob acts, as in run_model()
  Observation seen;                     // what the compensator sees through it
  Actuation act{};
  long long steps = 0;
  bool live = false;
};

// run_scenario()'s ending: status, metrics to the last healthy sample, telemetry, health.
void finish_lane(LaneRun& L, RunResult& r) {
  r.engine = "core";
  r.scenario = *L.sc;
  r.settings = L.engine->settings();
  const HealthMonitor& h = *L.health;
  if (h.status() != RunStatus::ok) {
    r.status = h.status();
    r.status_sample = h.failed_sample();
    r.status_time_s = h.failed_time_s();
    r.status_reason = h.reason();
  }
  r.metrics = L.metrics->finish(r.status == RunStatus::ok ? L.obs : h.last_healthy());
  r.control = L.comp->telemetry();
  r.energy_allowance_J = h.energy_allowance_J();
  r.max_energy_excess_J = h.max_energy_excess_J();
  r.max_penetration_m = h.max_penetration_m();
  r.penetration_limit_m = h.penetration_limit_m();
  L.live = false;
}

}  // namespace

std::vector<RunResult> run_core_lanes(const std::vector<const Scenario*>& lanes, const std::atomic<int>* stop,
                                      SimdIsa isa) {
  std::vector<RunResult> results(lanes.size());
  if (lanes.empty()) return results;
  for (const Scenario* sc : lanes)
    if (!core_lane_capable(*sc)) throw ParamError("mu_sigma", "run_core_lanes: friction that varies per touchdown cannot run as a lane");
  const std::string key = core_model_key(*lanes.front());
  for (const Scenario* sc : lanes) {
    validate(*sc);
    if (core_model_key(*sc) != key) throw ParamError("lanes", "the scenarios of one core batch must share one model");
  }
  const CoreModel model = make_core_model(*lanes.front());
  CoreBatch batch(model, lanes.size());
  std::vector<LaneRun> run(lanes.size());
  std::size_t live = 0;
  long long longest = 0;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    LaneRun& L = run[i];
    L.sc = lanes[i];
    L.engine = create_engine("core", *L.sc);
    L.comp.emplace(*L.sc);
    L.start = make_core_state(model, *L.sc);
    L.obs = {L.start.time_s, L.start.s, L.start.phase};
    if (L.sc->sensing.active()) {
      L.sensing.emplace(L.sc->sensing, L.sc->sim.dt_s);
      L.seen = L.sensing->sense(0, L.obs);
    }
    L.metrics.emplace(*L.sc, L.obs);
    L.health.emplace(*L.sc, L.obs);
    L.steps = sample_count(*L.sc);
    batch.set_state(i, L.start);
    L.live = true;
    if (L.health->status() != RunStatus::ok || L.steps <= 0) {
      finish_lane(L, results[i]);
      continue;
    }
    ++live;
    longest = std::max(longest, L.steps);
  }
  constexpr long long kStopMask = kStopCheckSamples - 1;
  const Actuation zero{};
  // A finished lane goes back to its start with no force and keeps stepping unseen: a
  // harmless, finite state (no NaN or subnormal slow paths) until the batch ends.
  auto retire = [&](std::size_t i) {
    batch.set_state(i, run[i].start);
    batch.set_actuation(i, zero);
    --live;
  };
  for (long long n = 0; live > 0 && n < longest;) {
    for (std::size_t i = 0; i < run.size(); ++i) {
      LaneRun& L = run[i];
      if (!L.live) continue;
      L.act = L.sensing ? L.sensing->actuate(L.comp->update(L.seen)) : L.comp->update(L.obs);
      if (!L.health->check_command(n + 1, L.obs.time_s, L.act)) {
        finish_lane(L, results[i]);
        retire(i);
        continue;
      }
      batch.set_actuation(i, L.act);
    }
    if (live == 0) break;
    batch.run(1, 1, isa);
    ++n;
    const bool check_stop = (n & kStopMask) == 0 && stop != nullptr && stop->load(std::memory_order_relaxed) != 0;
    for (std::size_t i = 0; i < run.size(); ++i) {
      LaneRun& L = run[i];
      if (!L.live) continue;
      const CoreState st = batch.state(i);
      L.obs = {st.time_s, st.s, st.phase};
      if (L.sensing) L.seen = L.sensing->sense(n, L.obs);
      const ContactReport contact = core_contact_report(model, st);
      bool end = !L.health->check(n, L.obs, contact, L.act, *L.engine);
      if (!end) end = !L.metrics->add(L.obs, contact, L.act);
      if (!end && check_stop) {  // run_loop checks the stop flag before its loop condition
        L.health->interrupt(n, L.obs.time_s);
        end = true;
      }
      if (!end && n >= L.steps) end = true;
      if (end) {
        finish_lane(L, results[i]);
        retire(i);
      }
    }
  }
  return results;
}

}  // namespace hopslope

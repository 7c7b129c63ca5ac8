#include "hopslope/runner.hpp"

#include <chrono>
#include <cmath>
#include <new>
#include <optional>

namespace hopslope {

long long sample_count(const Scenario& sc) { return std::llround(sc.sim.duration_s / sc.sim.dt_s); }

long long run_loop(Engine& engine, Compensator& comp, MetricsAccumulator& metrics, long long steps,
                   const RunOptions& opts, std::vector<TrajectorySample>* trajectory, int decimation,
                   HealthMonitor* health, SensingLayer* sensing) {
  constexpr long long kProgressMask = (1LL << 17) - 1;
  constexpr long long kStopMask = kStopCheckSamples - 1;
  static_assert((kStopCheckSamples & kStopMask) == 0, "kStopCheckSamples must be a power of two");
  Observation obs = engine.observe();
  // With a sensing layer the compensator sees `seen` and the engine gets the layer's
  // actuation; without one (every knob 0) both are exactly what they were.
  Observation seen;
  if (sensing != nullptr) seen = sensing->sense(0, obs);
  long long n = 0;
  while (n < steps) {
    const Actuation act = sensing != nullptr ? sensing->actuate(comp.update(seen)) : comp.update(obs);
    if (health != nullptr && !health->check_command(n + 1, obs.time_s, act)) break;
    engine.step(act);
    ++n;
    // Constructed in place from the engine's return value (an Observation is trivially
    // destructible): `obs = engine.observe()` would copy it once more, through a temporary.
    ::new (static_cast<void*>(&obs)) Observation(engine.observe());
    if (sensing != nullptr) seen = sensing->sense(n, obs);
    const ContactReport contact = engine.contact();
    if (health != nullptr && !health->check(n, obs, contact, act, engine)) break;
    const bool alive = metrics.add(obs, contact, act);
    if (trajectory != nullptr && (n % decimation == 0 || !alive)) {
      trajectory->push_back({obs.time_s, obs.state.body_pos_m, obs.state.foot_pos_m, obs.state.body_vel_m_s,
                             leg_angle_rad(obs.state), obs.phase == ContactPhase::stance ? 1 : 0,
                             act.force_on_body_N, contact.normal_force_N});
    }
    if (!alive) break;
    if ((n & kProgressMask) == 0 && opts.progress) opts.progress(static_cast<double>(n) / static_cast<double>(steps));
    if ((n & kStopMask) == 0 && opts.stop != nullptr && opts.stop->load(std::memory_order_relaxed) != 0) {
      if (health != nullptr) health->interrupt(n, obs.time_s);
      break;
    }
  }
  return n;
}

RunResult run_scenario(const Scenario& sc, const std::string& engine_name, const RunOptions& opts) {
  // An unknown engine is named before the scenario is checked.
  const EngineSet& engines = opts.engines != nullptr ? *opts.engines : EngineSet::builtin();
  if (engines.find(engine_name) == nullptr) engines.create(engine_name, ModelPtr());
  return run_model(make_model(sc), engine_name, opts);
}

RunResult run_model(const ModelPtr& model, const std::string& engine_name, const RunOptions& opts) {
  const EngineSet& engines = opts.engines != nullptr ? *opts.engines : EngineSet::builtin();
  std::unique_ptr<Engine> engine = engines.create(engine_name, model);
  Compensator comp(model);
  const Observation first = engine->observe();
  MetricsAccumulator metrics(model, first);
  HealthMonitor health(model, first);
  const long long steps = model->samples();
  std::optional<SensingLayer> sensing;
  if (model->scenario().sensing.active()) sensing.emplace(model->scenario().sensing, model->sim().dt_s, model->three_d());

  RunResult r;
  r.engine = engine_name;
  r.scenario = model->scenario();
  r.settings = engine->settings();
  const int decimation = model->sim().trajectory_decimation;
  if (opts.record_trajectory) {
    r.trajectory.reserve(static_cast<std::size_t>(steps / decimation) + 3);
    r.trajectory.push_back({first.time_s, first.state.body_pos_m, first.state.foot_pos_m, first.state.body_vel_m_s,
                            leg_angle_rad(first.state), first.phase == ContactPhase::stance ? 1 : 0, Vec3::Zero(), 0.0});
  }
  const auto t0 = std::chrono::steady_clock::now();
  long long taken = 0;
  if (health.status() == RunStatus::ok) {
    try {
      taken = run_loop(*engine, comp, metrics, steps, opts, opts.record_trajectory ? &r.trajectory : nullptr,
                       decimation, &health, sensing ? &*sensing : nullptr);
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      // An engine that throws from step() has failed inside its library: record it as
      // this run's status and let the other runs of a batch go on.
      r.status = RunStatus::engine_error;
      r.status_reason = e.what();
      r.status_sample = health.last_healthy_sample() + 1;
      r.status_time_s = health.last_healthy().time_s;
      taken = r.status_sample;
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  r.wall_s = std::chrono::duration<double>(t1 - t0).count();
  r.steps_per_s = r.wall_s > 0.0 ? static_cast<double>(taken) / r.wall_s : 0.0;
  if (r.status == RunStatus::ok && health.status() != RunStatus::ok) {
    r.status = health.status();
    r.status_sample = health.failed_sample();
    r.status_time_s = health.failed_time_s();
    r.status_reason = health.reason();
  }
  // The metrics end at the last sample that passed every check.
  r.metrics = metrics.finish(r.status == RunStatus::ok ? engine->observe() : health.last_healthy());
  r.control = comp.telemetry();
  r.energy_allowance_J = health.energy_allowance_J();
  r.max_energy_excess_J = health.max_energy_excess_J();
  r.max_penetration_m = health.max_penetration_m();
  r.penetration_limit_m = health.penetration_limit_m();
  return r;
}

}  // namespace hopslope

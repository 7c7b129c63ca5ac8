#include "hopslope/runner.hpp"

#include <chrono>
#include <cmath>
#include <new>
#include <optional>

#include "hopslope/controllers/paper.hpp"

namespace hopslope {

long long sample_count(const Scenario& sc) { return std::llround(sc.sim.duration_s / sc.sim.dt_s); }

namespace {

// The paper's compensator, called directly: Compensator::update() holds its own
// control_rate_hz, and the loop below inlines it as it always did.
struct CompensatorCommand {
  Compensator& comp;
  Actuation operator()(const Observation& obs) { return comp.update(obs); }
};

// Any other controller through its interface: command() at the first sample and then at
// its ticks, the last actuation held in between (the compensator's own schedule: a tick is
// due at time + 1e-12 >= next, next advancing by the period from the first tick). Whatever
// command() throws becomes a ControllerError with its message.
class TickedCommand {
 public:
  explicit TickedCommand(Controller& c) : c_(c) {
    const double rate = call([&] { return c_.rate_hz(); });
    if (!(rate >= 0.0) || !std::isfinite(rate))
      throw ControllerError("rate_hz() returned " + format_double(rate) + ": must be a finite number >= 0 (0 = every sample)");
    period_s_ = rate > 0.0 ? 1.0 / rate : 0.0;
  }
  Actuation operator()(const Observation& obs) {
    if (period_s_ == 0.0) return call([&] { return c_.command(obs); });
    if (!started_ || obs.time_s + 1e-12 >= next_tick_s_) {
      held_ = call([&] { return c_.command(obs); });
      next_tick_s_ = started_ ? next_tick_s_ + period_s_ : obs.time_s + period_s_;
      if (next_tick_s_ <= obs.time_s) next_tick_s_ = obs.time_s + period_s_;
      started_ = true;
    }
    return held_;
  }

 private:
  template <typename F>
  static auto call(F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const ControllerError&) {
      throw;
    } catch (const std::exception& e) {
      throw ControllerError(e.what());
    } catch (...) {
      throw ControllerError("the controller threw something that is not a std::exception");
    }
  }

  Controller& c_;
  double period_s_ = 0.0;
  bool started_ = false;
  double next_tick_s_ = 0.0;
  Actuation held_{};
};

template <typename Command>
long long run_loop_with(Engine& engine, Command&& command, MetricsAccumulator& metrics, long long steps,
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
    const Actuation act = sensing != nullptr ? sensing->actuate(command(seen)) : command(obs);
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

}  // namespace

long long run_loop(Engine& engine, Compensator& comp, MetricsAccumulator& metrics, long long steps,
                   const RunOptions& opts, std::vector<TrajectorySample>* trajectory, int decimation,
                   HealthMonitor* health, SensingLayer* sensing) {
  return run_loop_with(engine, CompensatorCommand{comp}, metrics, steps, opts, trajectory, decimation, health, sensing);
}

long long run_loop(Engine& engine, Controller& controller, MetricsAccumulator& metrics, long long steps,
                   const RunOptions& opts, std::vector<TrajectorySample>* trajectory, int decimation,
                   HealthMonitor* health, SensingLayer* sensing) {
  if (auto* paper = dynamic_cast<PaperController*>(&controller); paper != nullptr)
    return run_loop(engine, paper->compensator(), metrics, steps, opts, trajectory, decimation, health, sensing);
  return run_loop_with(engine, TickedCommand(controller), metrics, steps, opts, trajectory, decimation, health, sensing);
}

RunResult run_scenario(const Scenario& sc, const std::string& engine_name, const RunOptions& opts) {
  // An unknown engine is named before the scenario is checked.
  const EngineSet& engines = opts.engines != nullptr ? *opts.engines : EngineSet::builtin();
  if (engines.find(engine_name) == nullptr) engines.create(engine_name, ModelPtr());
  return run_model(make_model(sc), engine_name, opts);
}

RunResult run_model(const ModelPtr& model, const std::string& engine_name, const RunOptions& opts) {
  const EngineSet& engines = opts.engines != nullptr ? *opts.engines : EngineSet::builtin();
  const ControllerSet& controllers = opts.controllers != nullptr ? *opts.controllers : ControllerSet::builtin();
  const std::string& controller_name = opts.controller != nullptr ? opts.controller_name : model->scenario().controller;
  // The controller's name and every setting's owner before the engine sees them: an
  // unknown controller, a setting of no engine or controller, or of a controller not in
  // this run, is named as such.
  if (engines.find(controller_name) != nullptr)
    throw ParamError("controller", "'" + controller_name + "' is an engine, not a controller (controllers: " + controllers.names() + ")");
  const ControllerInfo* info = opts.controller != nullptr ? nullptr : controllers.find(controller_name);
  if (opts.controller == nullptr && info == nullptr)
    throw ParamError("controller", "unknown controller '" + controller_name + "' (known: " + controllers.names() + ")");
  controllers.check_settings(model->scenario(), engines, {controller_name});
  std::unique_ptr<Engine> engine = engines.create(engine_name, model);
  // The paper's compensator runs as it always did, directly (no virtual call per sample);
  // any other controller through the Controller interface.
  std::optional<Compensator> own_comp;
  Compensator* comp = nullptr;
  std::unique_ptr<Controller> own_controller;
  Controller* controller = opts.controller;
  if (auto* paper = dynamic_cast<PaperController*>(controller); paper != nullptr) {
    comp = &paper->compensator();
    controller = nullptr;
  } else if (controller == nullptr && info->create == paper_controller_info().create) {
    comp = &own_comp.emplace(model);
  } else if (controller == nullptr) {
    own_controller = controllers.create(controller_name, model);
    controller = own_controller.get();
  }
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
  r.controller = controller_name;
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
      std::vector<TrajectorySample>* trajectory = opts.record_trajectory ? &r.trajectory : nullptr;
      SensingLayer* sense = sensing ? &*sensing : nullptr;
      taken = comp != nullptr
                  ? run_loop_with(*engine, CompensatorCommand{*comp}, metrics, steps, opts, trajectory, decimation, &health, sense)
                  : run_loop_with(*engine, TickedCommand(*controller), metrics, steps, opts, trajectory, decimation, &health, sense);
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const ControllerError& e) {
      // The controller threw (run_loop made it a ControllerError): this run's status, its
      // message; the metrics stop at the last healthy sample, as for an engine's error.
      r.status = RunStatus::controller_error;
      r.status_reason = e.what();
      r.status_sample = health.last_healthy_sample() + 1;
      r.status_time_s = health.last_healthy().time_s;
      taken = r.status_sample;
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
  if (controller != nullptr) {
    // What the controller reports after the run; one that throws here has failed too.
    try {
      r.controller_settings = controller->settings();
      r.controller_telemetry = controller->telemetry();
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      if (r.status == RunStatus::ok && health.status() == RunStatus::ok) {
        r.status = RunStatus::controller_error;
        r.status_reason = std::string("settings() or telemetry() threw: ") + e.what();
        r.status_sample = health.last_healthy_sample() + 1;
        r.status_time_s = health.last_healthy().time_s;
      }
    }
  }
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
  if (comp != nullptr) r.control = comp->telemetry();
  r.energy_allowance_J = health.energy_allowance_J();
  r.max_energy_excess_J = health.max_energy_excess_J();
  r.max_penetration_m = health.max_penetration_m();
  r.penetration_limit_m = health.penetration_limit_m();
  return r;
}

}  // namespace hopslope

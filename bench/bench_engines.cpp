// Every engine of bench_engines() (built in or built as a plugin), through the Engine interface and the same loop
// as `hopslope run` (run_loop: compensator, engine step, observe, contact, metrics), on
// slope30 at 5 us. Cases: the first flight only (0.3 s, no contact) and the whole 3 s
// run (it stops early if the robot falls; the counters use the samples actually taken),
// each with the compensator off (none) and on (both).
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "hopslope/runner.hpp"

namespace hopslope::bench {
namespace {

// One case's whole run per iteration (its set-up untimed), on scenario `sc`.
void case_run(benchmark::State& state, const Scenario& sc, const EngineCase& c) {
  double taken = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    EngineCaseRun run(sc, c, &bench_engines());
    state.ResumeTiming();
    taken += static_cast<double>(run.run());
  }
  set_rate_counters(state, taken, sc.sim.dt_s);
}

void engine_run(benchmark::State& state, const EngineCase& c) { case_run(state, slope30(), c); }

// The price of the third dimension on each engine: slope30 with both steps through its
// planar scene, the same planar scenario through its 3-D scene (scene_3d = 1) and
// slope30_3d (the lean at 45 deg, motion in space).
void scene_run(benchmark::State& state, const Scenario& sc, const std::string& engine) {
  EngineCase c;
  c.engine = engine;
  c.control = ControlMode::both;
  case_run(state, sc, c);
}

}  // namespace

void register_engine_benchmarks() {
  for (const EngineInfo& info : bench_engines().engines()) {
    Scenario planar = slope30();
    Scenario space = planar;
    space.sim.scene_3d = 1.0;
    Scenario lean = planar;
    lean.initial.tilt_azimuth_deg = 45.0;
    for (const auto& [label, sc] : {std::pair{"planar", planar}, std::pair{"scene_3d", space}, std::pair{"slope30_3d", lean}}) {
      if (sc.sim.scene_3d != 0.0 || sc.initial.tilt_azimuth_deg != 0.0)
        if (!info.capabilities.three_d) continue;  // no 3-D scene: the registry refuses runs in space
      const std::string name = std::string("scene/") + info.name + "/" + label + "/both";
      benchmark::RegisterBenchmark(name.c_str(), scene_run, sc, std::string(info.name))
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.2);
    }
  }
  std::vector<std::string> engines;
  for (const EngineInfo& info : bench_engines().engines()) engines.emplace_back(info.name);
  for (const EngineCase& c : engine_cases(engines)) {
    const std::string name = "engine/" + c.engine + "/" + c.name();
    benchmark::RegisterBenchmark(name.c_str(), engine_run, c)->Unit(benchmark::kMillisecond)->MinTime(0.2);
  }
}

}  // namespace hopslope::bench

namespace hopslope::bench {

Scenario overhead_scenario(bool scene_3d) {
  Scenario sc = slope30("none");
  if (scene_3d) set_param(sc, "scene_3d", "1");
  return sc;
}

HopperState interface_run(const std::string& engine, long long steps, bool full, bool scene_3d) {
  const Scenario sc = overhead_scenario(scene_3d);
  std::unique_ptr<Engine> e = bench_engines().create(engine, make_model(sc));
  const Actuation zero{};
  double sink = 0.0;
  for (long long n = 0; n < steps; ++n) {
    e->step(zero);
    if (full) {
      const Observation obs = e->observe();
      const ContactReport c = e->contact();
      sink += x_of(obs.state.body_pos_m) + c.normal_force_N;
    }
  }
  benchmark::DoNotOptimize(sink);
  return e->observe().state;
}

namespace {

void interface_bench(benchmark::State& state, const std::string& engine, long long steps, bool full, bool scene_3d) {
  const Scenario sc = overhead_scenario(scene_3d);
  for (auto _ : state) benchmark::DoNotOptimize(interface_run(engine, steps, full, scene_3d));
  set_rate_counters(state, static_cast<double>(steps) * static_cast<double>(state.iterations()), sc.sim.dt_s);
}

}  // namespace

void register_interface_overhead(const std::string& engine, bool scene_3d) {
  for (bool full : {false, true})
    for (long long steps : {kFlightSteps, kMixedSteps}) {
      const std::string name = "overhead/" + engine + (full ? "/iface_full" : "/iface_step") + (scene_3d ? "_3d/" : "/") +
                               (steps == kFlightSteps ? "flight" : "mixed");
      benchmark::RegisterBenchmark(name.c_str(), interface_bench, engine, steps, full, scene_3d)
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.3);
    }
}

namespace {

void raw_bench(benchmark::State& state, const std::string& engine, RawRun raw_run, long long steps, bool scene_3d) {
  HopperState last{};
  for (auto _ : state) last = raw_run(overhead_scenario(scene_3d), steps);
  set_rate_counters(state, static_cast<double>(steps) * static_cast<double>(state.iterations()), slope30().sim.dt_s);
  check_same_state(state, engine, steps, last, scene_3d);
}

}  // namespace

void register_raw_loop(const RawLoop& loop) {
  const std::string engine = loop.engine;
  const RawRun raw_run = loop.run;
  for (bool scene_3d : {false, true}) {
    if (scene_3d && !loop.three_d) continue;
    for (long long steps : {kFlightSteps, kMixedSteps}) {
      const std::string name = "overhead/" + engine + (scene_3d ? "/raw_3d/" : "/raw/") + (steps == kFlightSteps ? "flight" : "mixed");
      benchmark::RegisterBenchmark(name.c_str(), raw_bench, engine, raw_run, steps, scene_3d)
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.3);
    }
    register_interface_overhead(engine, scene_3d);
  }
}

void check_same_state(benchmark::State& state, const std::string& engine, long long steps, const HopperState& raw,
                      bool scene_3d) {
  const HopperState a = interface_run(engine, steps, false, scene_3d);
  const bool same = a.body_pos_m == raw.body_pos_m && a.body_vel_m_s == raw.body_vel_m_s &&
                    a.foot_pos_m == raw.foot_pos_m && a.foot_vel_m_s == raw.foot_vel_m_s;
  state.counters["same_state_as_adapter"] = same ? 1.0 : 0.0;
}

}  // namespace hopslope::bench

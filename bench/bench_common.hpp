#pragma once
// Shared pieces of the benchmark suite: the slope30 scene and the counters every
// benchmark reports (steps/s and real-time factor, simulated seconds per wall second).
#include <benchmark/benchmark.h>

#include <string>

#include "hopslope/bench_cases.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/hopper.hpp"
#include "hopslope/params.hpp"
#include "hopslope/raw_loop.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope::bench {

// slope30 as shipped (alpha0 = 0.006 deg, 200 kHz), with a compensator mode.
inline Scenario slope30(const std::string& control = "none") {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "control", control);
  validate(sc);
  return sc;
}

inline void set_rate_counters(benchmark::State& state, double steps, double dt_s) {
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["rtf"] = benchmark::Counter(steps * dt_s, benchmark::Counter::kIsRate);
  state.SetItemsProcessed(static_cast<long long>(steps));
  // Every benchmark carries the same counters (the CSV reporter needs that).
  state.counters["samples_per_run"] = state.iterations() > 0 ? steps / static_cast<double>(state.iterations()) : 0.0;
  state.counters["same_state_as_adapter"] = -1.0;  // -1: not a raw-loop benchmark
}

// The engines measured: those built in, and the engines built as plugins
// (HOPSLOPE_ENGINE_<NAME>=PLUGIN), loaded from the build's libhopslope_<name>.so as
// hopslope loads them (generated, bench/raw_registry.cpp.in).
const EngineSet& bench_engines();

void register_core_benchmarks();
void register_engine_benchmarks();
void register_sweep_benchmarks();  // bench_sweep.cpp: the sweep's core lanes
// Generated (bench/raw_registry.cpp.in): calls register_raw_<name>() of every engine
// folder's <name>_raw_bench.cpp that was built.
void register_raw_benchmarks();

}  // namespace hopslope::bench

namespace hopslope::bench {

// The scenes used by the adapter-overhead benchmarks: slope30, control none, from the
// start: the first flight only, or 0.5 s (flight, touchdown and 0.15 s of contact); each
// through the engine's planar scene and, for an engine with the three_d capability, the
// same scenario through its 3-D scene (scene_3d = 1: no plane constraints).
constexpr long long kMixedSteps = 100000;
Scenario overhead_scenario(bool scene_3d);

// Through the Engine interface, actuation zero: step() only (`full` false) or step() +
// observe() + contact() each sample (what run_loop asks of an engine). Final state out.
HopperState interface_run(const std::string& engine, long long steps, bool full, bool scene_3d);
// Registers overhead/<engine>/iface_step{,_3d}/<scene> and overhead/<engine>/iface_full{,_3d}/<scene>.
void register_interface_overhead(const std::string& engine, bool scene_3d);
// An engine folder's raw loop (hopslope/raw_loop.hpp): the adapter's scene for `sc`
// stepped straight against the SDK for `steps` samples, final state out.
using RawRun = decltype(RawLoop::run);
// Registers overhead/<engine>/raw/{flight,mixed} (planar scene) and, when the loop has a
// 3-D scene, overhead/<engine>/raw_3d/{flight,mixed} with the counter
// same_state_as_adapter, and the engine's interface overhead for the same scenes.
void register_raw_loop(const RawLoop& loop);
// Counter `same_state_as_adapter`: 1 if `raw` equals the adapter's final state bit for bit.
void check_same_state(benchmark::State& state, const std::string& engine, long long steps, const HopperState& raw,
                      bool scene_3d);

}  // namespace hopslope::bench

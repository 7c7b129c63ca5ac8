// The core model's own speed: core_step() (one sample per call, the state through
// memory), core_run() (many samples, the state in registers) and CoreBatch (many
// hoppers, SIMD lanes, 1 or 2 threads). All three run the one kernel in
// core/src/core_kernel.hpp and give the same bits (tests/core_batch_test.cpp); here only
// their speed is measured.
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "hopslope/core3d.hpp"
#include "hopslope/core_batch.hpp"
#include "hopslope/core_model.hpp"

namespace hopslope::bench {
namespace {

// One hopper, core_step() in a loop; `steps` samples from the slope30 start.
void core_step_loop(benchmark::State& state, long long steps) {
  const ModelPtr model = make_model(slope30());
  const CoreModel m = make_core_model(*model);
  const CoreState start = make_core_state(*model);
  for (auto _ : state) {
    CoreState st = start;
    for (long long n = 0; n < steps; ++n) core_step(m, st, Actuation{});
    benchmark::DoNotOptimize(st);
  }
  set_rate_counters(state, static_cast<double>(steps) * static_cast<double>(state.iterations()), m.dt_s);
}

void core_run_loop(benchmark::State& state, long long steps) {
  const ModelPtr model = make_model(slope30());
  const CoreModel m = make_core_model(*model);
  const CoreState start = make_core_state(*model);
  for (auto _ : state) {
    CoreState st = start;
    core_run(m, st, Actuation{}, steps);
    benchmark::DoNotOptimize(st);
  }
  set_rate_counters(state, static_cast<double>(steps) * static_cast<double>(state.iterations()), m.dt_s);
}

// The 3-D core (core3d.hpp), core3_run(), on `sc`: against core_run above, the price of
// the third dimension (slope30 itself, and slope30 with the fall line at heading 45° and the
// lean at azimuth 45°, the same hop rotated).
void core3_run_loop(benchmark::State& state, long long steps, double heading_deg) {
  Scenario sc = slope30();
  sc.ground.slope_heading_deg = heading_deg;
  sc.initial.tilt_azimuth_deg = heading_deg;
  const ModelPtr model = make_model(sc);
  const CoreModel m = make_core_model(*model);
  const CoreState start = make_core_state(*model);
  for (auto _ : state) {
    CoreState st = start;
    core3_run(m, st, Vec3::Zero(), steps);
    benchmark::DoNotOptimize(st);
  }
  set_rate_counters(state, static_cast<double>(steps) * static_cast<double>(state.iterations()), m.dt_s);
}

// `lanes` hoppers of an alpha0 sweep (0.001 deg apart), `steps` samples each.
void core_batch(benchmark::State& state, SimdIsa isa, std::size_t lanes, int threads, long long steps) {
  if (!simd_isa_supported(isa)) {
    state.SkipWithError("ISA not supported by this CPU");
    return;
  }
  const Scenario sc = slope30();
  const CoreModel m = make_core_model(*make_model(sc));
  CoreBatch batch(m, lanes);
  const std::vector<CoreState> start = alpha0_sweep_states(sc, lanes);
  for (auto _ : state) {
    state.PauseTiming();
    load_states(batch, start);
    state.ResumeTiming();
    batch.run(steps, threads, isa);
  }
  benchmark::DoNotOptimize(batch.state(0));
  const double hopper_steps = static_cast<double>(steps) * static_cast<double>(lanes) * static_cast<double>(state.iterations());
  set_rate_counters(state, hopper_steps, m.dt_s);
}

}  // namespace

void register_core_benchmarks() {
  const long long whole = 600000;  // 3 s
  benchmark::RegisterBenchmark("core_single/core_step/flight", core_step_loop, kFlightSteps)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("core_single/core_step/whole", core_step_loop, whole)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("core_single/core_run/flight", core_run_loop, kFlightSteps)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("core_single/core_run/whole", core_run_loop, whole)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("core3d/core3_run/whole/heading:0", core3_run_loop, whole, 0.0)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("core3d/core3_run/whole/heading:45", core3_run_loop, whole, 45.0)->Unit(benchmark::kMillisecond);
  for (SimdIsa isa : {SimdIsa::scalar, SimdIsa::sse2, SimdIsa::avx2, SimdIsa::avx512})
    for (int threads : {1, 2}) {
      const std::string name = std::string("core_batch/") + to_string(isa) + "/lanes:1024/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(name.c_str(), core_batch, isa, std::size_t{1024}, threads, 20000LL)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
}

}  // namespace hopslope::bench

// The sweep's core path: run_core_lanes() (CoreBatch lanes, each with its compensator,
// metrics and health monitor, one sample at a time) against run_scenario() one run at a
// time, and the batch kernel alone stepped the same way (a sample per call, no
// compensator), to show where a lane's time goes. One thread each; `hopslope sweep --jobs
// N` runs N such workers. Counters: hopper-steps/s (steps_per_s), summed over lanes.
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "hopslope/core_batch.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/sweep_core_lanes.hpp"

namespace hopslope::bench {
namespace {

constexpr long long kSteps = 120000;  // 0.6 s at 5 us: the drop, a touchdown and the first stance

std::vector<Scenario> lane_scenarios(const std::string& control, std::size_t lanes) {
  std::vector<Scenario> out;
  for (std::size_t i = 0; i < lanes; ++i) {
    Scenario sc = slope30(control);
    sc.sim.duration_s = static_cast<double>(kSteps) * sc.sim.dt_s;
    sc.initial.tilt_deg = 0.006 + 0.001 * static_cast<double>(i);
    out.push_back(sc);
  }
  return out;
}

void lanes_bench(benchmark::State& state, std::string control, std::size_t lanes, SimdIsa isa) {
  if (!simd_isa_supported(isa)) {
    state.SkipWithError("this CPU (or an unoptimised build) has no such SIMD instruction set");
    return;
  }
  const std::vector<Scenario> cases = lane_scenarios(control, lanes);
  std::vector<ModelPtr> models;
  for (const Scenario& sc : cases) models.push_back(make_model(sc));
  double steps = 0;
  CoreLaneStats stats;
  for (auto _ : state) {
    const std::vector<RunResult> r = run_core_lanes(models, nullptr, isa, &stats);
    for (const RunResult& x : r) steps += static_cast<double>(x.metrics.steps);
    benchmark::DoNotOptimize(r.data());
  }
  set_rate_counters(state, steps, cases.front().sim.dt_s);
  // The shares of lane-samples whose command, and whose health check and metrics, the
  // quiet passes computed.
  const double all = static_cast<double>(std::max(stats.lane_samples, 1LL));
  state.counters["quiet_commands"] = static_cast<double>(stats.quiet_commands) / all;
  state.counters["quiet_checks"] = static_cast<double>(stats.quiet_samples) / all;
}

void single_bench(benchmark::State& state, std::string control) {
  const Scenario sc = lane_scenarios(control, 1).front();
  double steps = 0;
  for (auto _ : state) {
    const RunResult r = run_scenario(sc, "core");
    steps += static_cast<double>(r.metrics.steps);
    benchmark::DoNotOptimize(r.metrics.drift_m);
  }
  set_rate_counters(state, steps, sc.sim.dt_s);
}

// The kernel as the lanes use it: run(1) per sample, the state read back per lane.
void kernel_per_sample_bench(benchmark::State& state, std::size_t lanes) {
  const std::vector<Scenario> cases = lane_scenarios("none", lanes);
  std::vector<CoreState> start;
  for (const Scenario& sc : cases) start.push_back(make_core_state(*make_model(sc)));
  const CoreModel m = make_core_model(*make_model(cases.front()));
  CoreBatch batch(m, lanes);
  double steps = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < lanes; ++i) batch.set_state(i, start[i]);
    double sink = 0;
    for (long long n = 0; n < kSteps; ++n) {
      batch.run(1, 1);
      for (std::size_t i = 0; i < lanes; ++i) sink += x_of(batch.state(i).s.body_pos_m);
    }
    benchmark::DoNotOptimize(sink);
    steps += static_cast<double>(kSteps) * static_cast<double>(lanes);
  }
  set_rate_counters(state, steps, m.dt_s);
}

}  // namespace

void register_sweep_benchmarks() {
  for (const char* mode : {"none", "both"}) {
    benchmark::RegisterBenchmark((std::string("sweep_core/lanes64/") + mode).c_str(), lanes_bench, std::string(mode),
                                 std::size_t{64}, SimdIsa::best)
        ->Unit(benchmark::kMillisecond);
    // The kernel and the quiet passes on 8-wide vectors instead of SimdIsa::best's AVX2.
    benchmark::RegisterBenchmark((std::string("sweep_core/lanes64_avx512/") + mode).c_str(), lanes_bench,
                                 std::string(mode), std::size_t{64}, SimdIsa::avx512)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("sweep_core/run_scenario/") + mode).c_str(), single_bench,
                                 std::string(mode))
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("sweep_core/kernel_per_sample/lanes64", kernel_per_sample_bench, std::size_t{64})
      ->Unit(benchmark::kMillisecond);
}

}  // namespace hopslope::bench

// What loading an engine as a plugin costs: the built-in engine "core" against the same
// physics loaded from examples/core-plugin (engine "core_plugin", libhopslope_core_plugin.so,
// dlopen'ed with the loader every command uses), on the suite's engine cases (bench/cases:
// the runner's loop on slope30, with compensator, metrics and health monitor).
//
// Interleaved, in one run: each iteration times one whole run of each, alternating which
// goes first (ABBA), so that drift in clock speed or load falls on both alike; the counters
// are each one's steps/s over all iterations and their ratio plugin/built-in (1 = no cost).
// Times are this thread's CPU time (the manual time reported is their sum), so that time
// spent preempted on a busy machine counts for neither.
//   build/release/bench/hopslope_bench_plugin [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <time.h>

#include <cstdio>
#include <memory>
#include <string>

#include "bench_common.hpp"
#include "hopslope/plugin.hpp"
#include "hopslope/bench_cases.hpp"
#include "hopslope/runner.hpp"

namespace {

using namespace hopslope;

// This thread's CPU time: on a shared machine, time spent preempted is not the engine's.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One engine case of the benchmark suite (bench/cases: engine, compensator, metrics and
// health monitor built before the clock starts), the engine taken from `es`.
double timed_run(const EngineSet& es, const char* engine, const Scenario& sc, const bench::EngineCase& c, long long* taken) {
  bench::EngineCase k = c;
  k.engine = engine;
  bench::EngineCaseRun run(sc, k, &es);
  const double t0 = thread_cpu_s();
  *taken = run.run();
  return thread_cpu_s() - t0;
}

void plugin_vs_builtin(benchmark::State& state, const EngineSet* es, ControlMode control, bool flight_only) {
  const Scenario sc = bench::slope30();
  const bench::EngineCase c{"core", control, flight_only};
  double wall_builtin = 0.0, wall_plugin = 0.0;
  double steps_builtin = 0.0, steps_plugin = 0.0;
  long long k = 0;
  for (auto _ : state) {
    long long n_b = 0, n_p = 0;
    double w_b = 0.0, w_p = 0.0;
    if (k++ % 2 == 0) {
      w_b = timed_run(*es, "core", sc, c, &n_b);
      w_p = timed_run(*es, "core_plugin", sc, c, &n_p);
    } else {
      w_p = timed_run(*es, "core_plugin", sc, c, &n_p);
      w_b = timed_run(*es, "core", sc, c, &n_b);
    }
    if (n_b != n_p) state.SkipWithError("the plugin took another number of steps than the built-in engine");
    wall_builtin += w_b;
    wall_plugin += w_p;
    steps_builtin += static_cast<double>(n_b);
    steps_plugin += static_cast<double>(n_p);
    state.SetIterationTime(w_b + w_p);
  }
  const double rate_b = steps_builtin / wall_builtin, rate_p = steps_plugin / wall_plugin;
  state.counters["builtin_steps_per_s"] = rate_b;
  state.counters["plugin_steps_per_s"] = rate_p;
  state.counters["plugin_over_builtin"] = rate_p / rate_b;
}

}  // namespace

int main(int argc, char** argv) {
  EngineSet engines = EngineSet::builtin();
  PluginSet plugins;
  try {
    plugins.load(HOPSLOPE_BENCH_PLUGIN, engines);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hopslope_bench_plugin: %s\n", e.what());
    return 2;
  }
  for (ControlMode control : {ControlMode::none, ControlMode::both})
    for (bool flight : {true, false}) {
      const std::string name = "plugin_vs_builtin/core/" + bench::EngineCase{"core", control, flight}.name();
      benchmark::RegisterBenchmark(name.c_str(), plugin_vs_builtin, &engines, control, flight)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->MinTime(1.0);
    }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

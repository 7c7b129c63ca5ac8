// hopslope_bench: Google Benchmark main. Benchmarks are registered at run time so that
// every engine built (in the binary or as a plugin, bench_engines()) is measured without
// naming it here.
#include "bench_common.hpp"

int main(int argc, char** argv) {
  namespace b = hopslope::bench;
  b::register_core_benchmarks();
  b::register_sweep_benchmarks();
  b::register_engine_benchmarks();
  b::register_raw_benchmarks();  // generated: every engine's raw loop that was built
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

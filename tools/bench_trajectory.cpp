// The cost of a trajectory file (Google Benchmark): trajectory_csv() against trajectory_hdf5() (shuffle +
// deflate, in memory) on the same run, the bytes each gives as a counter. The run is
// compare's: slope30 (3 s) on core in mode both, with its trajectory; it is made once per
// benchmark, outside the timed loop. docs/schema/README.md, "Trajectories in HDF5", has the
// numbers and the command.
#include <benchmark/benchmark.h>

#include "hopslope/report.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/trajectory_file.hpp"

namespace {

hopslope::RunResult compare_run() {
  hopslope::Scenario sc = hopslope::load_scenario("slope30");
  sc.control.mode = hopslope::ControlMode::both;
  hopslope::RunOptions o;
  o.record_trajectory = true;
  return hopslope::run_scenario(sc, "core", o);
}

void BM_TrajectoryCsv(benchmark::State& state) {
  const hopslope::RunResult r = compare_run();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string s = hopslope::trajectory_csv(r);
    benchmark::DoNotOptimize(s.data());
    bytes = s.size();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["rows"] = static_cast<double>(r.trajectory.size());
}
BENCHMARK(BM_TrajectoryCsv)->Unit(benchmark::kMillisecond);

void BM_TrajectoryHdf5(benchmark::State& state) {
  if (!hopslope::hdf5_available()) {
    state.SkipWithError("this build has no HDF5");
    return;
  }
  const hopslope::RunResult r = compare_run();
  const std::vector<std::pair<std::string, std::string>> attrs{{"schema", "hopslope-trajectory-hdf5-1"}, {"engine", "core"}};
  const std::vector<std::string> command{"hopslope", "compare"};
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string s = hopslope::trajectory_hdf5(r, attrs, command);
    benchmark::DoNotOptimize(s.data());
    bytes = s.size();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["rows"] = static_cast<double>(r.trajectory.size());
}
BENCHMARK(BM_TrajectoryHdf5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

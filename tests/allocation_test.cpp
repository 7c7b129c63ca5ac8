// The step loop allocates nothing: every engine's step, the compensator and the
// metrics and the health checks, counted by the interposed allocator of alloc_counter.cpp.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <vector>

#include "alloc_counter.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope {
namespace {

TEST(Allocation, CounterSeesAllocations) {
  if (!testing::allocation_counting_enabled()) GTEST_SKIP() << "sanitizer build";
  const long long before = testing::allocation_count();
  void* p = std::malloc(64);
  asm volatile("" : : "r"(p) : "memory");  // keep the optimiser from eliding the pair
  std::free(p);
  std::vector<double>* v = new std::vector<double>(100);
  asm volatile("" : : "r"(v) : "memory");
  delete v;
  EXPECT_GE(testing::allocation_count() - before, 3);  // the check can fail
}

TEST(Allocation, StepLoopAllocatesNothingOnAnyEngine) {
  if (!testing::allocation_counting_enabled()) GTEST_SKIP() << "sanitizer build";
  for (const EngineInfo& info : engine_registry()) {
    for (const char* mode : {"none", "both"}) {
      Scenario sc = load_scenario("slope30");
      set_param(sc, "control", mode);
      auto engine = create_engine(info.name, sc);
      Compensator comp(sc);
      MetricsAccumulator metrics(sc, engine->observe());
      HealthMonitor health(sc, engine->observe());  // the checks run_scenario makes every sample
      std::atomic<int> stop{0};
      RunOptions opts;
      opts.stop = &stop;
      // Through touchdown, stance and liftoff: 0.45 s.
      const long long before = testing::allocation_count();
      const long long steps = run_loop(*engine, comp, metrics, 90000, opts, nullptr, 1, &health);
      const long long allocated = testing::allocation_count() - before;
      EXPECT_EQ(allocated, 0) << info.name << " / " << mode << ": " << allocated << " allocations in " << steps << " steps";
      EXPECT_EQ(steps, 90000) << info.name;
      EXPECT_EQ(health.status(), RunStatus::ok) << info.name << ": " << health.reason();
    }
  }
}

}  // namespace
}  // namespace hopslope

// The step loop allocates nothing: every engine's step, the compensator and the
// metrics and the health checks, counted by the interposed allocator of alloc_counter.cpp.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "alloc_counter.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "scenario_helpers.hpp"

namespace hopslope {
namespace {

// What an engine's step loop may allocate: 0, except for an engine whose SDK allocates
// inside its own step, which no adapter can avoid (its ENGINE.md says where). Siconos 4.4:
// TimeStepping's GMP clock (EventsManager::insertEv) and the interaction blocks and
// temporaries LinearOSNS rebuilds every step; measured 12.8-13.8 per step on these runs.
// The bound sits 3 % above that, so one more allocation per step (in the adapter, or in
// hopslope's own loop) still fails.
long long allowed_allocations(std::string_view engine, long long steps) {
  if (engine == "siconos") return steps * 142 / 10;
  return 0;
}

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
    // Not simbody: Simbody allocates inside every step (about 64 operator new per sample,
    // engines/simbody/ENGINE.md), which no adapter can avoid.
    if (std::string_view(info.name) == "simbody") continue;
    for (const char* mode : {"none", "both"}) {
      Scenario sc = load_scenario("slope30");
      set_param(sc, "control", mode);
      auto engine = create_engine(info.name, sc);
      Compensator comp(make_model(sc));
      MetricsAccumulator metrics(make_model(sc), engine->observe());
      HealthMonitor health(make_model(sc), engine->observe());  // the checks run_scenario makes every sample
      std::atomic<int> stop{0};
      RunOptions opts;
      opts.stop = &stop;
      // Through touchdown, stance and liftoff: 0.45 s.
      const long long before = testing::allocation_count();
      const long long steps = run_loop(*engine, comp, metrics, 90000, opts, nullptr, 1, &health);
      const long long allocated = testing::allocation_count() - before;
      EXPECT_LE(allocated, allowed_allocations(info.name, steps)) << info.name << " / " << mode << ": " << allocated << " allocations in " << steps << " steps";
      EXPECT_EQ(steps, 90000) << info.name;
      EXPECT_EQ(health.status(), RunStatus::ok) << info.name << ": " << health.reason();
    }
  }
}

// With the sensing layer on (every knob, delays included) the loop still allocates nothing:
// its ring buffers are allocated when it is built.
TEST(Allocation, StepLoopWithSensingLayerAllocatesNothing) {
  if (!testing::allocation_counting_enabled()) GTEST_SKIP() << "sanitizer build";
  Scenario sc = load_scenario("slope30");
  apply_overrides(sc, {"control=both", "sense_pos_noise_m=1e-5", "sense_vel_noise_m_s=1e-3",
                       "sense_leg_angle_noise_deg=0.01", "sense_leg_rate_noise_deg_per_s=0.1", "contact_miss_prob=1e-4",
                       "contact_false_prob=1e-5", "sense_delay_s=2e-4", "sense_pos_quantum_m=1e-7",
                       "sense_vel_quantum_m_s=1e-5", "actuator_delay_s=1e-4", "actuator_bandwidth_Hz=500",
                       "actuator_quantum_N=1e-4", "seed=7"});
  auto engine = create_engine("core", sc);
  Compensator comp(make_model(sc));
  MetricsAccumulator metrics(make_model(sc), engine->observe());
  HealthMonitor health(make_model(sc), engine->observe());
  SensingLayer sensing(sc.sensing, sc.sim.dt_s);
  ASSERT_EQ(sensing.sense_delay_samples(), 40);
  const long long before = testing::allocation_count();
  const long long steps = run_loop(*engine, comp, metrics, 90000, {}, nullptr, 1, &health, &sensing);
  const long long allocated = testing::allocation_count() - before;
  EXPECT_EQ(allocated, 0) << allocated << " allocations in " << steps << " steps";
  EXPECT_GT(steps, 1000);
}

// Friction patches (set_mu() whenever the foot enters another patch) and the slope
// estimator (a new estimate at each liftoff) allocate nothing either, on every engine:
// 1.2 s, through two stances, so that the estimator has produced an estimate.
TEST(Allocation, StepLoopWithPatchesAndSlopeEstimatorAllocatesNothing) {
  if (!testing::allocation_counting_enabled()) GTEST_SKIP() << "sanitizer build";
  for (const EngineInfo& info : engine_registry()) {
    // Not simbody: Simbody allocates inside every step (about 64 operator new per sample,
    // engines/simbody/ENGINE.md), which no adapter can avoid.
    if (std::string_view(info.name) == "simbody") continue;
    Scenario sc = load_scenario("slope30");
    apply_overrides(sc, {"control=both", "tilt_deg=3", "mu_sigma=0.01", "mu_patch_m=0.002", "seed=3",
                         "assumed_slope_error_deg=-30", "slope_estimator=1"});
    auto engine = create_engine(info.name, sc);
    Compensator comp(make_model(sc));
    MetricsAccumulator metrics(make_model(sc), engine->observe());
    HealthMonitor health(make_model(sc), engine->observe());
    const long long before = testing::allocation_count();
    const long long steps = run_loop(*engine, comp, metrics, 240000, {}, nullptr, 1, &health);
    const long long allocated = testing::allocation_count() - before;
    EXPECT_LE(allocated, allowed_allocations(info.name, steps)) << info.name << ": " << allocated << " allocations in " << steps << " steps";
    EXPECT_EQ(steps, 240000) << info.name;
    EXPECT_GE(comp.telemetry().footholds, 2) << info.name;
  }
}

}  // namespace
}  // namespace hopslope

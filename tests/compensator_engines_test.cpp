// The compensator on every engine, at compare's standard case: with both steps the
// hopper stands for 3 s, within 1 mm, and no worse than step 1 alone. A property of
// the compensator and each engine's contact together; the numbers behind it are in
// docs/results.md (and over a grid of slopes, frictions, time steps and control rates).
#include <gtest/gtest.h>

#include <cmath>

#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope {
namespace {

class CompensatorOnEngine : public ::testing::TestWithParam<std::string> {};

TEST_P(CompensatorOnEngine, BothStandsAndIsNoWorseThanStepOne) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "control", "step1");
  const RunResult step1 = run_scenario(sc, GetParam());
  set_param(sc, "control", "both");
  const RunResult both = run_scenario(sc, GetParam());
  EXPECT_FALSE(both.metrics.fell) << both.metrics.fall_reason;
  EXPECT_NEAR(both.metrics.sim_time_s, 3.0, 1e-9);
  EXPECT_GE(both.metrics.hops, 4);
  EXPECT_LE(std::abs(both.metrics.drift_m), 1e-3);
  EXPECT_LE(std::abs(both.metrics.drift_m), std::abs(step1.metrics.drift_m))
      << "both " << both.metrics.drift_m << " m, step1 " << step1.metrics.drift_m << " m";
  // A bounce never re-plans a flight: one plan at the start and one per liftoff.
  EXPECT_EQ(both.control.flights, 1 + static_cast<int>(both.metrics.stance_durations_s.size()));
}

// In space (slope30_3d: the lean at 45 deg to the fall line; cross_slope: across it): with
// both steps every engine stands for 3 s with a horizontal (x-y) drift of at most 1 mm;
// without control every engine falls.
TEST_P(CompensatorOnEngine, BothStandsInSpace) {
  for (const char* name : {"slope30_3d", "cross_slope"}) {
    Scenario sc = load_scenario(name);
    set_param(sc, "control", "both");
    const RunResult both = run_scenario(sc, GetParam());
    ASSERT_EQ(both.status, RunStatus::ok) << name << ": " << both.status_reason;
    EXPECT_FALSE(both.metrics.fell) << name << ": " << both.metrics.fall_reason;
    EXPECT_NEAR(both.metrics.sim_time_s, 3.0, 1e-9) << name;
    EXPECT_LE(both.metrics.drift_xy_m, 1e-3) << name;
    EXPECT_LE(both.metrics.max_abs_drift_m, 1e-3) << name;
    set_param(sc, "control", "none");
    const RunResult none = run_scenario(sc, GetParam());
    EXPECT_TRUE(none.metrics.fell) << name;
  }
}

// A planar scenario through the 3-D path (scene_3d = 1: the 3-D core, the rigid scenes
// without their plane locks, the compensator's cross section): on core, Bullet and ODE the
// same run to the last bit; MuJoCo's solver sees a third slide joint and differs
// (docs/engines.md), but holds in both.
TEST_P(CompensatorOnEngine, PlanarScenarioThroughTheThreeDPath) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "control", "both");
  set_param(sc, "duration_s", "1");
  const RunResult planar = run_scenario(sc, GetParam());
  set_param(sc, "scene_3d", "1");
  const RunResult space = run_scenario(sc, GetParam());
  EXPECT_FALSE(planar.metrics.fell);
  EXPECT_FALSE(space.metrics.fell);
  EXPECT_EQ(space.metrics.drift_across_m, 0.0);
  if (GetParam() == "mujoco") return;
  EXPECT_EQ(planar.metrics.drift_m, space.metrics.drift_m);
  EXPECT_EQ(planar.metrics.energy_final_J, space.metrics.energy_final_J);
  EXPECT_EQ(planar.metrics.actuator_work_J, space.metrics.actuator_work_J);
  EXPECT_EQ(planar.metrics.peak_penetration_m, space.metrics.peak_penetration_m);
  EXPECT_EQ(planar.metrics.hops, space.metrics.hops);
  EXPECT_EQ(planar.metrics.bounces, space.metrics.bounces);
}

std::vector<std::string> engine_names() {
  std::vector<std::string> names;
  for (const EngineInfo& e : engine_registry()) names.emplace_back(e.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllEngines, CompensatorOnEngine, ::testing::ValuesIn(engine_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace hopslope

// The compensator on every engine, at compare's standard case: with both steps the
// hopper stands for 3 s, within 1 mm, and no worse than step 1 alone. A property of
// the compensator and each engine's contact together; the numbers behind it are in
// docs/results.md (and over a grid of slopes, frictions, time steps and control rates).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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
  if (!find_engine(GetParam())->capabilities.three_d)
    GTEST_SKIP() << GetParam() << " has no 3-D scene (EngineCapabilities::three_d): runs in space are refused";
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
// (docs/engines.md), but holds in both. Checked off slope30's defaults too: other slopes,
// a larger lean, a level floor, another friction and time step, and without control.
TEST_P(CompensatorOnEngine, PlanarScenarioThroughTheThreeDPath) {
  if (!find_engine(GetParam())->capabilities.three_d)
    GTEST_SKIP() << GetParam() << " has no 3-D scene (EngineCapabilities::three_d): runs in space are refused";
  struct Case {
    const char* control;
    std::vector<std::pair<const char*, const char*>> set;
    bool holds;  // with control: stands for the 1 s
  };
  const std::vector<Case> cases = {
      {"both", {}, true},
      {"both", {{"slope_deg", "10"}, {"tilt_deg", "1"}}, true},
      {"both", {{"slope_deg", "20"}, {"mu_static", "0.8"}, {"dt_s", "2e-5"}}, true},
      {"both", {{"slope_deg", "0"}, {"tilt_deg", "2"}}, true},
      {"none", {{"slope_deg", "20"}, {"tilt_deg", "1"}}, false},
  };
  for (const Case& c : cases) {
    Scenario sc = load_scenario("slope30");
    set_param(sc, "control", c.control);
    set_param(sc, "duration_s", "1");
    std::string name = c.control;
    for (const auto& [k, v] : c.set) {
      set_param(sc, k, v);
      name += std::string(" ") + k + "=" + v;
    }
    const RunResult planar = run_scenario(sc, GetParam());
    set_param(sc, "scene_3d", "1");
    const RunResult space = run_scenario(sc, GetParam());
    ASSERT_EQ(planar.status, RunStatus::ok) << name << ": " << planar.status_reason;
    ASSERT_EQ(space.status, RunStatus::ok) << name << ": " << space.status_reason;
    if (c.holds) {
      EXPECT_FALSE(planar.metrics.fell) << name;
      EXPECT_FALSE(space.metrics.fell) << name;
    }
    EXPECT_EQ(space.metrics.drift_across_m, 0.0) << name;
    if (GetParam() == "mujoco") continue;
    EXPECT_EQ(planar.metrics.drift_m, space.metrics.drift_m) << name;
    EXPECT_EQ(planar.metrics.com_drift_m, space.metrics.com_drift_m) << name;
    EXPECT_EQ(planar.metrics.energy_final_J, space.metrics.energy_final_J) << name;
    EXPECT_EQ(planar.metrics.actuator_work_J, space.metrics.actuator_work_J) << name;
    EXPECT_EQ(planar.metrics.peak_penetration_m, space.metrics.peak_penetration_m) << name;
    EXPECT_EQ(planar.metrics.foot_slip_path_m, space.metrics.foot_slip_path_m) << name;
    EXPECT_EQ(planar.metrics.fell, space.metrics.fell) << name;
    EXPECT_EQ(planar.metrics.sim_time_s, space.metrics.sim_time_s) << name;
    EXPECT_EQ(planar.metrics.hops, space.metrics.hops) << name;
    EXPECT_EQ(planar.metrics.bounces, space.metrics.bounces) << name;
  }
}

std::vector<std::string> engine_names() {
  std::vector<std::string> names;
  // Not simbody: its compliant landing slides on slope30 (mu_kinetic 0.42 < tan 30 deg, the
  // impact's friction is mu_kinetic N), so `both` falls there by the physics, not the
  // compensator; engines/simbody/simbody_conformance_test.cpp checks what holds on it.
  for (const EngineInfo& e : engine_registry())
    if (std::string_view(e.name) != "simbody") names.emplace_back(e.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllEngines, CompensatorOnEngine, ::testing::ValuesIn(engine_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace hopslope

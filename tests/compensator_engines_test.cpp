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

std::vector<std::string> engine_names() {
  std::vector<std::string> names;
  for (const EngineInfo& e : engine_registry()) names.emplace_back(e.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllEngines, CompensatorOnEngine, ::testing::ValuesIn(engine_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace hopslope

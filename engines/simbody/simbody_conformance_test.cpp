// The docs/definition.md §7 conformance suite against the Simbody adapter, with the
// tolerances it declares (simbody_tolerances.cpp; reasons in ENGINE.md), and Simbody's
// own results on slope30 (ENGINE.md, "Measured"), each a check that can fail.
#include <cmath>

#include "conformance_gtest.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope::testing {
INSTANTIATE_TEST_SUITE_P(Simbody, Conformance, ::testing::Values(ConformanceCase{"simbody"}), CaseName);

namespace {

RunResult run(Scenario sc, const char* control, const char* engine) {
  set_param(sc, "control", control);
  RunOptions opts;
  opts.engines = &conformance_engines();  // built in, and simbody's plugin when built as one
  return run_scenario(sc, engine, opts);
}

// The target: with mu_static 0.6 and mu_kinetic 0.42 as given (no use_kinetic_mu),
// Simbody's no-control run is core's mu_k slide (core with mu_static = mu_kinetic = 0.42)
// within 10 %: measured drift +1.5 %, foot slip +1.9 %, the fall 1 ms earlier.
TEST(SimbodyOnSlope30, NoControlSlideIsCoresKineticSlideWithinTenPercent) {
  const Scenario sc = load_scenario("slope30");
  Scenario kinetic = sc;
  set_param(kinetic, "mu_static", "0.42");
  const RunResult core = run(kinetic, "none", "core");
  const RunResult simbody = run(sc, "none", "simbody");
  ASSERT_EQ(simbody.status, RunStatus::ok) << simbody.status_reason;
  ASSERT_TRUE(core.metrics.fell);
  ASSERT_TRUE(simbody.metrics.fell);
  EXPECT_LE(std::abs(simbody.metrics.drift_m / core.metrics.drift_m - 1.0), 0.10)
      << "simbody " << simbody.metrics.drift_m << " m, core mu_k " << core.metrics.drift_m << " m";
  EXPECT_LE(std::abs(simbody.metrics.foot_slip_path_m / core.metrics.foot_slip_path_m - 1.0), 0.10)
      << "simbody " << simbody.metrics.foot_slip_path_m << " m, core mu_k " << core.metrics.foot_slip_path_m << " m";
  EXPECT_NEAR(simbody.metrics.fall_time_s, core.metrics.fall_time_s, 0.1 * core.metrics.fall_time_s);
}

// The compensator on slope30: both is no worse than step1, and both fall at the first
// landing, which slides (a compliant impact's friction is mu_kinetic times the normal force
// while the foot slips fast, and the landing's tangential-to-normal ratio tan 30 deg =
// 0.577 exceeds mu_kinetic 0.42; ENGINE.md). Core, with its sticking impact, stands.
TEST(SimbodyOnSlope30, BothIsNoWorseThanStepOneAndTheFirstLandingSlides) {
  const Scenario sc = load_scenario("slope30");
  const RunResult step1 = run(sc, "step1", "simbody");
  const RunResult both = run(sc, "both", "simbody");
  ASSERT_EQ(both.status, RunStatus::ok) << both.status_reason;
  EXPECT_LE(std::abs(both.metrics.drift_m), std::abs(step1.metrics.drift_m));
  EXPECT_TRUE(both.metrics.fell);
  EXPECT_EQ(both.metrics.hops, 0);
  EXPECT_GT(both.metrics.foot_slip_path_m, 0.01) << "the first landing should slide on";
  EXPECT_FALSE(run(sc, "both", "core").metrics.fell);
}

// Where the landing's ratio is inside mu_kinetic (tan 10 deg = 0.18), the compensator
// stands on Simbody too (1 s: the first two hops; the 3 s grid is in docs/results.md).
TEST(SimbodyOnTenDegrees, BothStands) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "slope_deg", "10");
  set_param(sc, "duration_s", "1");
  const RunResult both = run(sc, "both", "simbody");
  ASSERT_EQ(both.status, RunStatus::ok) << both.status_reason;
  EXPECT_FALSE(both.metrics.fell) << both.metrics.fall_reason;
  EXPECT_GE(both.metrics.hops, 1);
  EXPECT_LE(std::abs(both.metrics.drift_m), 1e-3);
}

}  // namespace
}  // namespace hopslope::testing

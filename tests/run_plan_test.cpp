// The run plan of the tools: runs found by key, never by position; a key names one
// scenario; a key planned twice runs once.
#include <gtest/gtest.h>

#include <stdexcept>

#include "hopslope/run_plan.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope {
namespace {

Scenario short_run(ControlMode mode, double tilt_deg) {
  Scenario sc = load_scenario("slope30");
  sc.sim.duration_s = 0.02;
  sc.control.mode = mode;
  sc.initial.tilt_deg = tilt_deg;
  validate(sc);
  return sc;
}

TEST(RunPlan, ResultsAreFoundByKeyWhateverTheOrderOfAdding) {
  RunPlan forward, backward;
  const ControlMode modes[] = {ControlMode::none, ControlMode::step1, ControlMode::both};
  for (ControlMode m : modes) forward.add({"core", m, 0.5, ""}, short_run(m, 0.5));
  for (int i = 2; i >= 0; --i) backward.add({"core", modes[i], 0.5, ""}, short_run(modes[i], 0.5));
  forward.run(2, false, nullptr);
  backward.run(1, false, nullptr);
  for (ControlMode m : modes) {
    const RunResult& a = forward.result({"core", m, 0.5, ""});
    const RunResult& b = backward.result({"core", m, 0.5, ""});
    EXPECT_EQ(a.scenario.control.mode, m);
    EXPECT_EQ(b.scenario.control.mode, m);
    EXPECT_EQ(a.metrics.drift_m, b.metrics.drift_m) << to_string(m);
  }
  EXPECT_EQ(forward.keys().front().mode, ControlMode::none);
  EXPECT_EQ(backward.keys().front().mode, ControlMode::both);
}

TEST(RunPlan, AKeyPlannedTwiceRunsOnceAndKeepsTheTrajectoryIfEitherAsks) {
  RunPlan plan;
  plan.add({"core", ControlMode::none, 0.0, ""}, short_run(ControlMode::none, 0.0), false);
  plan.add({"core", ControlMode::none, 0.0, ""}, short_run(ControlMode::none, 0.0), true);
  plan.add({"core", ControlMode::none, 0.0, "copy"}, short_run(ControlMode::none, 0.0), false);
  EXPECT_EQ(plan.size(), 2u);
  EXPECT_TRUE(plan.requests()[0].record_trajectory);
  plan.run(1, false, nullptr);
  EXPECT_FALSE(plan.result({"core", ControlMode::none, 0.0, ""}).trajectory.empty());
  EXPECT_TRUE(plan.result({"core", ControlMode::none, 0.0, "copy"}).trajectory.empty());
}

TEST(RunPlan, AKeyForTwoScenariosOrTheWrongScenarioIsAProgrammingError) {
  RunPlan plan;
  plan.add({"core", ControlMode::none, 0.0, ""}, short_run(ControlMode::none, 0.0));
  Scenario other = short_run(ControlMode::none, 0.0);
  other.ground.mu_static = 0.7;
  EXPECT_THROW(plan.add({"core", ControlMode::none, 0.0, ""}, other), std::logic_error);
  other.engine_options["ode.erp"] = 0.5;
  EXPECT_THROW(plan.add({"core", ControlMode::none, 0.0, ""}, other), std::logic_error);
  // The key's mode and alpha0 are the scenario's.
  EXPECT_THROW(plan.add({"core", ControlMode::both, 0.0, ""}, short_run(ControlMode::none, 0.0)), std::logic_error);
  EXPECT_THROW(plan.add({"core", ControlMode::none, 1.0, ""}, short_run(ControlMode::none, 0.0)), std::logic_error);
}

TEST(RunPlan, AskingForARunThatWasNotPlannedNamesIt) {
  RunPlan plan;
  plan.add({"core", ControlMode::none, 0.0, ""}, short_run(ControlMode::none, 0.0));
  EXPECT_THROW(plan.result({"core", ControlMode::none, 0.0, ""}), std::logic_error);  // before run()
  plan.run(1, false, nullptr);
  try {
    plan.result({"ode", ControlMode::both, 0.0, "mu_k"});
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("ode both a0=0 mu_k"), std::string::npos) << e.what();
  }
}

TEST(RunPlan, FingerprintSeesEveryParameterAndEngineSetting) {
  const Scenario a = short_run(ControlMode::none, 0.0);
  for (const ParamInfo& p : param_table()) {
    Scenario b = a;
    const std::string v = get_param(a, p.key);
    // A different valid value for every kind of key.
    std::string other;
    if (std::string(p.key) == "control") other = "both";
    else if (std::string(p.key) == "integrator") other = "semi_implicit_euler";
    else if (std::string(p.key) == "impact_model") other = "normal";
    else if (std::string(p.key) == "controller") other = "raibert";
    else if (std::string(p.key) == "decimation") other = "7";
    else other = format_double(std::stod(v) == 0.0 ? 0.001 : std::stod(v) * 0.5);
    set_param(b, p.key, other);
    EXPECT_NE(scenario_fingerprint(a), scenario_fingerprint(b)) << p.key;
  }
  Scenario c = a;
  c.engine_options["bullet.solver_iterations"] = 20;
  EXPECT_NE(scenario_fingerprint(a), scenario_fingerprint(c));
}

}  // namespace
}  // namespace hopslope

// Bad input is caught once, at creation, with the parameter's name and the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <string>

#include "hopslope/engine.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope {
namespace {

void expect_rejected(const std::string& key, const std::string& value, const std::string& reason_part) {
  Scenario sc = load_scenario("slope30");
  try {
    apply_overrides(sc, {key + "=" + value});
    FAIL() << key << "=" << value << " was accepted";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(reason_part), std::string::npos) << e.what();
  }
}

TEST(Params, BadValuesNameTheParameterAndTheReason) {
  expect_rejected("body_mass_kg", "-0.1", "> 0");
  expect_rejected("foot_mass_kg", "0", "> 0");
  expect_rejected("dt_s", "0", "> 0");
  expect_rejected("dt_s", "-1e-6", "> 0");
  expect_rejected("mu_static", "-0.1", ">= 0");
  expect_rejected("mu_kinetic", "-1", ">= 0");
  expect_rejected("mu_kinetic", "0.7", "must not exceed mu_static");
  expect_rejected("slope_deg", "90", "[0, 90)");
  expect_rejected("slope_deg", "95", "[0, 90)");
  expect_rejected("slope_deg", "nan", "finite");
  expect_rejected("tilt_deg", "inf", "finite");
  expect_rejected("gravity_m_s2", "NaN", "finite");
  expect_rejected("restitution", "1.5", "[0, 1]");
  expect_rejected("decimation", "0", "integer >= 1");
  expect_rejected("decimation", "2.5", "integer >= 1");
  expect_rejected("control", "all", "unknown mode");
  expect_rejected("integrator", "rk4", "unknown integrator");
  expect_rejected("slope_deg", "thirty", "not a number");
  expect_rejected("rest_length_m", "0.01", "overlap");
}

TEST(Params, UnknownKeyIsRejected) {
  Scenario sc = load_scenario("slope30");
  try {
    apply_overrides(sc, {"slope_degrees=20"});
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "slope_degrees");
    EXPECT_NE(std::string(e.what()).find("unknown parameter"), std::string::npos);
  }
  EXPECT_THROW(apply_overrides(sc, {"novalue"}), ParamError);
}

TEST(Params, RenamedKeysNameTheirNewName) {
  const std::pair<const char*, const char*> renamed[] = {
      {"spring_k_n_per_m", "spring_k_N_per_m"}, {"max_force_n", "max_force_N"}, {"gamma_kg_s", "gamma_kg_per_s"}};
  for (const auto& [old_key, new_key] : renamed) {
    Scenario sc = load_scenario("slope30");
    try {
      set_param(sc, old_key, "1");
      FAIL() << old_key;
    } catch (const ParamError& e) {
      EXPECT_EQ(e.key(), old_key);
      EXPECT_NE(std::string(e.what()).find(std::string("renamed to ") + new_key), std::string::npos) << e.what();
    }
    set_param(sc, new_key, "1");  // the new key is a parameter
    EXPECT_EQ(get_param(sc, new_key), "1");
  }
}

TEST(Params, OverridesApplyInOrder) {
  Scenario sc = load_scenario("slope30");
  apply_overrides(sc, {"slope_deg=20", "tilt_deg=0.006", "slope_deg=25"});
  EXPECT_EQ(sc.ground.slope_deg, 25.0);
  EXPECT_EQ(sc.initial.tilt_deg, 0.006);
}

TEST(Params, EveryKeyRoundTripsThroughText) {
  const Scenario sc = load_scenario("slope30");
  Scenario copy;
  for (const ParamInfo& p : param_table()) set_param(copy, p.key, get_param(sc, p.key));
  for (const ParamInfo& p : param_table()) EXPECT_EQ(get_param(copy, p.key), get_param(sc, p.key)) << p.key;
}

TEST(Params, Slope30FileIsTheDefaultsWithItsTilt) {
  // The definition structs' defaults are the paper's robot; slope30.json lists only what
  // differs from them: the start tilt.
  const Scenario from_file = load_scenario("slope30");
  Scenario defaults;
  set_param(defaults, "tilt_deg", "0.006");  // the paper's alpha0 for slope30
  for (const ParamInfo& p : param_table()) EXPECT_EQ(get_param(from_file, p.key), get_param(defaults, p.key)) << p.key;
}

TEST(Params, ScenarioLoadErrors) {
  EXPECT_THROW(load_scenario("no_such_scenario"), ParamError);
  EXPECT_THROW(load_scenario("/nonexistent/file.json"), ParamError);
  EXPECT_THROW(load_scenario("paper"), ParamError);  // a set, not a scenario
  const ScenarioSet set = load_scenario_set("paper");
  ASSERT_EQ(set.runs.size(), 7u);  // (a), (b), (c), then slope30 under none, step1, both, both*
  EXPECT_EQ(set.runs[0].scenario.initial.tilt_deg, 0.0);
  EXPECT_EQ(set.runs[2].scenario.control.mode, ControlMode::damping);
  EXPECT_EQ(set.runs[5].label, "both");
  EXPECT_EQ(set.runs[5].scenario.control.mode, ControlMode::both);
  EXPECT_EQ(set.runs[6].scenario.control.eq11_flight_weight, 0.0);
  EXPECT_EQ(set.runs[4].paper_drift_m, 0.0225);  // the paper's step-1 drift
}

TEST(Params, EngineOptionsAreCheckedByTheirEngine) {
  Scenario sc = load_scenario("slope30");
  apply_overrides(sc, {"core.anything=1"});
  EXPECT_THROW(create_engine("core", sc), ParamError);
  EXPECT_THROW(create_engine("no_such_engine", load_scenario("slope30")), ParamError);
}

}  // namespace
}  // namespace hopslope

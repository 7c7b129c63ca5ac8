// Bad input is caught once, at creation, with the parameter's name and the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <string>

#include "hopslope/engine.hpp"
#include "hopslope/model.hpp"
#include "hopslope/scenario_io.hpp"
#include "scenario_helpers.hpp"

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

TEST(Model, ValidatesOnceAndDerivesWhatEveryConsumerReads) {
  Scenario bad = load_scenario("slope30");
  bad.hopper.body_mass_kg = -1.0;
  EXPECT_THROW(make_model(bad), ParamError);
  const Scenario sc = load_scenario("slope30");
  const ModelPtr m = make_model(sc);
  EXPECT_EQ(m->samples(), 600000);
  EXPECT_EQ(m->slope().phi_rad, Slope::from_degrees(30.0).phi_rad);
  EXPECT_EQ(m->start().body_pos_m, initial_state(sc).body_pos_m);
  EXPECT_EQ(m->engine_option("ode", "erp"), nullptr);
  Scenario with = sc;
  set_param(with, "ode.erp", "0.5");
  ASSERT_NE(make_model(with)->engine_option("ode", "erp"), nullptr);
  EXPECT_EQ(*make_model(with)->engine_option("ode", "erp"), 0.5);
}

TEST(Params, ScenarioFileNumbersAreTheParsedDoubles) {
  // A number in a file reaches its field as the double the JSON parser read.
  const Scenario sc = parse_scenario("t", R"({"params": {"dt_s": 0.1e-5, "tilt_deg": 1e-300, "ode.erp": 0.30000000000000004}})");
  EXPECT_EQ(sc.sim.dt_s, 1e-6);
  EXPECT_EQ(sc.initial.tilt_deg, 1e-300);
  EXPECT_EQ(sc.engine_options.at("ode.erp"), 0.30000000000000004);
  // Numbers for keys that take no plain number keep their messages.
  EXPECT_THROW(parse_scenario("t", R"({"params": {"control": 1}})"), ParamError);
  EXPECT_THROW(parse_scenario("t", R"({"params": {"decimation": 2.5}})"), ParamError);
  EXPECT_EQ(parse_scenario("t", R"({"params": {"decimation": 7}})").sim.trajectory_decimation, 7);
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

// Bad input is caught once, at creation, with the parameter's name and the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <string>

#include "hopslope/engine.hpp"
#include "hopslope/model.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/text.hpp"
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
  expect_rejected("body_mass_kg", "-0.1", "must be in [1e-04, 1000] kg (got -0.1)");
  expect_rejected("foot_mass_kg", "0", "must be in [1e-04, 1000] kg (got 0)");
  expect_rejected("dt_s", "0", "must be in [1e-08, 0.01] s");
  expect_rejected("dt_s", "-1e-6", "must be in [1e-08, 0.01] s");
  expect_rejected("mu_static", "-0.1", "must be in [0, 10]");
  expect_rejected("mu_kinetic", "-1", "must be in [0, 10]");
  expect_rejected("mu_kinetic", "0.7", "must not exceed mu_static");
  expect_rejected("slope_deg", "90", "[0, 90)");
  expect_rejected("slope_deg", "95", "[0, 90)");
  expect_rejected("slope_deg", "nan", "finite");
  expect_rejected("tilt_deg", "inf", "finite");
  expect_rejected("gravity_m_s2", "NaN", "finite");
  expect_rejected("restitution", "1.5", "[0, 1]");
  expect_rejected("decimation", "0", "must be an integer in [1, 1e+09] samples");
  expect_rejected("decimation", "2.5", "must be an integer in [1, 1e+09] samples");
  expect_rejected("control", "all", "unknown mode");
  expect_rejected("integrator", "rk4", "unknown integrator");
  expect_rejected("slope_deg", "thirty", "not a number");
  expect_rejected("rest_length_m", "0.01", "overlap");
}

TEST(Params, MessagesSayTheTablesRange) {
  expect_rejected("slope_prior_sigma_deg", "0", "must be in (0, 90] deg (got 0)");
  expect_rejected("control_rate_hz", "1e-4", "must be 0 (every sample) or in [0.001, 1e+09] Hz (got 1e-04)");
  expect_rejected("scene_3d", "0.5", "must be 0 or 1 (got 0.5)");
  expect_rejected("seed", "1.5", "must be an integer in [0, 9007199254740991] (got 1.5)");
  expect_rejected("leg_stretch_m", "0.2", "must be in [-rest_length_m, rest_length_m] = [-0.1, 0.1] m (got 0.2)");
  expect_rejected("control", "all", "(none | step1 | damping | both)");
}

// Every bounded row of the table, just outside each end of its range (and, for a whole
// number, half-way between two), is refused naming that row and its range; each end
// itself, where closed, is accepted by the row's own check. Nothing here restates a range:
// the values come from the table, so the test follows it and checks that validate() reads it.
TEST(Params, ValidateChecksEveryRowOfTheTable) {
  int rows = 0;
  for (const ParamInfo& p : param_table()) {
    const ParamBounds& b = p.bounds;
    if (!b.bounded) continue;
    ++rows;
    const auto refuses = [&](double v) {
      Scenario sc;
      try {
        set_param(sc, p.key, format_double(v));  // "decimation" is checked here, the rest in validate()
        validate(sc);
        ADD_FAILURE() << p.key << "=" << format_double(v) << " was accepted";
      } catch (const ParamError& e) {
        EXPECT_EQ(e.key(), p.key) << e.what();
        EXPECT_NE(std::string(e.what()).find("must be " + param_bounds_text(p)), std::string::npos) << e.what();
      }
    };
    const double step_lo = 1e-9 * std::max(1.0, std::abs(b.lo)), step_hi = 1e-9 * std::max(1.0, std::abs(b.hi));
    refuses(b.lo_open ? b.lo : b.lo - step_lo);
    refuses(b.hi_open ? b.hi : b.hi + step_hi);
    if (b.integer) refuses(b.lo + 0.5);
    if (b.zero_means != nullptr) refuses(0.5 * b.lo);
    EXPECT_NO_THROW(check_param_bounds(p, b.lo_open ? b.lo + step_lo : b.lo)) << p.key;
    EXPECT_NO_THROW(check_param_bounds(p, b.hi_open ? b.hi - step_hi : b.hi)) << p.key;
    if (b.zero_means != nullptr) {
      EXPECT_NO_THROW(check_param_bounds(p, 0.0)) << p.key;
    }
    EXPECT_THROW(check_param_bounds(p, std::nan("")), ParamError) << p.key;
  }
  EXPECT_GE(rows, 50);  // every number has a range; only the enumerated keys have none
  Scenario sc;
  EXPECT_NO_THROW(validate(sc));  // the defaults lie inside every range
}

// The control-mode table has one row per enumerator, in the enumeration's order, each name
// once; step 2's window needs the stance step it runs in.
TEST(Params, ControlModeTableHasEveryMode) {
  std::set<std::string> names;
  int i = 0;
  for (const ControlModeName& m : kControlModes) {
    EXPECT_EQ(static_cast<int>(m.mode), i++) << m.name;
    EXPECT_EQ(&control_mode(m.mode), &m) << m.name;
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_STREQ(to_string(m.mode), m.name);
    EXPECT_EQ(parse_control_mode(m.name), m.mode);
    EXPECT_TRUE(!m.window || m.stance) << m.name;
  }
  const ControlModeName& none = control_mode(ControlMode::none);
  EXPECT_FALSE(none.flight || none.stance || none.window);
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

// A stream whose buffer failed to grow (libstdc++ swallows the bad_alloc and sets badbit,
// the state setstate() puts it in here) must not hand out the prefix it holds as a text.
TEST(Text, AStreamThatFailedIsAnOutOfMemoryErrorNotACutShortText) {
  std::ostringstream whole;
  whole << "t_s," << 1.5 << '\n';
  EXPECT_EQ(text_of(whole), "t_s,1.5\n");
  std::ostringstream cut;
  cut << "t_s,";
  cut.setstate(std::ios::badbit);
  cut << "rows that never arrive";
  EXPECT_THROW(text_of(cut), std::bad_alloc);
}

}  // namespace
}  // namespace hopslope

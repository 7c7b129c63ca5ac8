// Numerical health (run/include/hopslope/health.hpp): extreme parameter values never
// reach an engine (every one is refused with its key, or runs healthy, or ends with a
// status), blow-ups end as `diverged` instead of a fall, healthy runs are not flagged, a
// non-finite command never crashes an engine, and SIGINT's stop flag ends a run.
#include <gtest/gtest.h>

#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "hopslope/engine.hpp"
#include "hopslope/health.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "scenario_helpers.hpp"

namespace hopslope {
namespace {

std::vector<std::string> engines() {
  std::vector<std::string> names;
  for (const EngineInfo& e : engine_registry()) names.emplace_back(e.name);
  return names;
}

bool finite_metrics(const RunResult& r) {
  const RunMetrics& m = r.metrics;
  return std::isfinite(m.drift_m) && std::isfinite(m.com_drift_m) && std::isfinite(m.max_abs_drift_m) &&
         std::isfinite(m.energy_final_J) && std::isfinite(m.actuator_work_J) && std::isfinite(m.peak_penetration_m);
}

// Every numeric parameter at 1e308, -1e308, denormals and the smallest normal doubles, on
// every engine: refused with a message naming that parameter, or a run that is healthy with
// finite numbers, or a run that ends with a status. Never an abort, a crash or a non-finite
// number reported as ok. (Denormals are refused for every parameter; +-DBL_MIN are normal
// and legitimate for some, a tilt among them, so some runs do reach every engine.)
TEST(Health, ExtremeValuesAreRefusedOrRunHealthyOnEveryEngine) {
  const double values[] = {1e308, -1e308, 5e-324, -5e-324, 1e-310, DBL_MIN, -DBL_MIN};
  int refused = 0, ran = 0;
  for (const ParamInfo& p : param_table()) {
    const std::string key = p.key;
    if (key == "integrator" || key == "control" || key == "impact_model" || key == "decimation") continue;
    for (const double v : values) {
      Scenario sc = load_scenario("slope30");
      set_param(sc, "control", "both");
      if (key != "duration_s") set_param(sc, "duration_s", "0.02");
      if (key == "mu_static") set_param(sc, "mu_kinetic", "0");  // mu_kinetic <= mu_static
      try {
        set_param(sc, key, format_double(v));
        validate(sc);
      } catch (const ParamError& e) {
        EXPECT_EQ(e.key(), key) << e.what();
        ++refused;
        continue;
      }
      for (const std::string& engine : engines()) {
        RunResult r;
        try {
          r = run_scenario(sc, engine);
        } catch (const ParamError& e) {
          EXPECT_EQ(e.key(), key) << engine << ": " << e.what();  // an engine's own, narrower limit
          continue;
        }
        ++ran;
        if (r.status == RunStatus::ok) {
          EXPECT_TRUE(finite_metrics(r)) << engine << " " << key << "=" << v;
        } else {
          EXPECT_FALSE(r.status_reason.empty()) << engine << " " << key << "=" << v;
        }
      }
    }
  }
  EXPECT_GT(refused, 20);  // most keys have a range that excludes these values
  EXPECT_GT(ran, 0);       // and some values are legitimate (a tilt of DBL_MIN, ...)
}

RunResult run(const std::string& engine, const std::vector<std::string>& sets) {
  Scenario sc = load_scenario("slope30");
  apply_overrides(sc, sets);
  return run_scenario(sc, engine);
}

// Known blow-ups: a sample of 10 ms on every engine (the leg spring's
// omega*dt = 3.2: semi-implicit Euler is unstable, the core's impact sinks the foot), the
// core with k = 1e6 (eq. (1) pumps the 14 krad/s oscillation), MuJoCo with an undamped
// soft contact. Each ends `diverged`, before any fall, with no drift.
TEST(Health, BlowUpsEndDivergedNotAsFalls) {
  for (const std::string& engine : engines()) {
    // Not simbody: it integrates a 10 ms sample in 5 us steps (simbody.max_step_s), and
    // its slope30 landing slides, so the run falls at 0.37 s (as at 5 us: 0.364 s) before
    // the held spring force (omega*dt = 3.2) can blow up; a fall, correctly reported.
    if (engine == "simbody") continue;
    const RunResult r = run(engine, {"dt_s=1e-2", "duration_s=3"});
    EXPECT_EQ(r.status, RunStatus::diverged) << engine << ": " << r.status_reason;
    EXPECT_FALSE(r.metrics.fell) << engine;
    EXPECT_GT(r.status_sample, 0) << engine;
  }
  const RunResult stiff = run("core", {"spring_k_N_per_m=1e6", "duration_s=0.5"});
  EXPECT_EQ(stiff.status, RunStatus::diverged) << stiff.status_reason;
  EXPECT_NE(stiff.status_reason.find("energy"), std::string::npos) << stiff.status_reason;
  if (find_engine("mujoco") != nullptr) {
    const RunResult soft = run("mujoco", {"mujoco.solref_dampratio=1e-5", "duration_s=0.5"});
    EXPECT_EQ(soft.status, RunStatus::diverged) << soft.status_reason;
    EXPECT_FALSE(soft.metrics.fell);
  }
}

// Healthy runs are never flagged: every engine, through the first touchdown, stance and
// liftoff, with and without control, and off the default scenario. (The full sweep and
// its margins are in docs/results.md, "Numerical health".)
TEST(Health, HealthyRunsAreNotFlagged) {
  const std::vector<std::vector<std::string>> cases = {
      {"control=none"},
      {"control=both"},
      {"control=step1", "slope_deg=10"},
      {"control=both", "slope_deg=35", "mu_static=1"},
      {"control=both", "dt_s=5e-5"},
  };
  for (const std::string& engine : engines()) {
    for (const auto& c : cases) {
      std::vector<std::string> sets = c;
      sets.emplace_back("duration_s=0.6");
      sets.emplace_back("tilt_deg=0.006");
      const RunResult r = run(engine, sets);
      EXPECT_EQ(r.status, RunStatus::ok) << engine << " " << c.back() << ": " << r.status_reason;
      EXPECT_LT(r.max_energy_excess_J, 0.5 * r.energy_allowance_J) << engine << " " << c.back();
      EXPECT_LT(r.max_penetration_m, 0.5 * r.penetration_limit_m) << engine << " " << c.back();
    }
  }
}

// A non-finite command never reaches an engine through the runner; the monitor ends the
// run at that sample.
TEST(Health, NonFiniteCommandNeverReachesAnEngine) {
  Scenario sc = load_scenario("slope30");
  HealthMonitor health(make_model(sc), Observation{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(health.check_command(1, 0.0, Actuation{Vec3{1.0, 0.0, 0.0}}));
  EXPECT_FALSE(health.check_command(2, 5e-6, Actuation{Vec3{nan, 0.0, 0.0}}));
  EXPECT_EQ(health.status(), RunStatus::diverged);
  EXPECT_EQ(health.failed_sample(), 2);
}

// Each of the twelve state components and three command components, alone +inf, -inf or
// NaN, fails the finiteness tests; the largest finite values pass them.
TEST(Health, EveryNonFiniteComponentIsCaughtAndNoFiniteOne) {
  const Scenario sc = load_scenario("slope30");
  auto engine = create_engine("core", sc);
  const Observation start = engine->observe();
  // The start one sample on, with component c (0-11 the state's, 12-14 the command's) set to x.
  struct Input {
    Observation obs;
    Actuation act;
  };
  const auto with = [&](int c, double x) {
    Input in{start, Actuation{}};
    in.obs.time_s = 5e-6;
    Vec3* v[5] = {&in.obs.state.body_pos_m, &in.obs.state.body_vel_m_s, &in.obs.state.foot_pos_m,
                  &in.obs.state.foot_vel_m_s, &in.act.force_on_body_N};
    (*v[c / 3])[c % 3] = x;
    return in;
  };
  for (const double bad : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    for (int c = 0; c < 15; ++c) {
      const Input in = with(c, bad);
      HealthMonitor health(make_model(sc), start);
      if (c < 12) {
        EXPECT_FALSE(health.check(1, in.obs, engine->contact(), in.act, *engine)) << "component " << c << " = " << bad;
        EXPECT_EQ(health.reason(), "state is not finite") << "component " << c;
      } else {
        EXPECT_FALSE(health.check_command(1, in.obs.time_s, in.act)) << "component " << c << " = " << bad;
        EXPECT_EQ(health.reason(), "actuator command is not finite") << "component " << c;
      }
      EXPECT_EQ(health.status(), RunStatus::diverged);
    }
  }
  // Finite, however large: the finiteness tests pass (the energy check may fail, and says so).
  const double big = std::numeric_limits<double>::max();
  for (int c = 0; c < 15; ++c) {
    const Input in = with(c, c % 2 == 0 ? big : -big);
    HealthMonitor health(make_model(sc), start);
    EXPECT_TRUE(health.check_command(1, in.obs.time_s, in.act)) << "component " << c;
    health.check(1, in.obs, engine->contact(), in.act, *engine);
    EXPECT_NE(health.reason(), "state is not finite") << "component " << c;
    EXPECT_NE(health.reason(), "actuator command is not finite") << "component " << c;
  }
}

// Stepped directly with a non-finite command (as no run does), no engine crashes and the
// monitor ends the run: a non-finite state on core and Bullet; MuJoCo's own warning (bad
// qacc), which it would otherwise print on stdout and log to MUJOCO_LOG.TXT, as engine_error.
// (ODE fails an internal assertion here; that path is tested at construction below, where
// ODE can free what it made.)
TEST(Health, NonFiniteStateIsCaughtOnEveryEngine) {
  for (const std::string& name : engines()) {
    if (name == "ode") continue;
    Scenario sc = load_scenario("slope30");
    auto engine = create_engine(name, sc);
    HealthMonitor health(make_model(sc), engine->observe());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const Actuation bad{Vec3{nan, 0.0, nan}};
    bool healthy = true;
    for (long long n = 1; n <= 10 && healthy; ++n) {
      engine->step(bad);
      healthy = health.check(n, engine->observe(), engine->contact(), bad, *engine);
    }
    EXPECT_FALSE(healthy) << name;
    EXPECT_NE(health.status(), RunStatus::ok) << name;
    EXPECT_FALSE(health.reason().empty()) << name;
    if (name == "mujoco") {
      EXPECT_EQ(health.status(), RunStatus::engine_error) << health.reason();
      EXPECT_NE(engine->fault().find("MuJoCo warning"), std::string_view::npos) << engine->fault();
    }
  }
}

// ODE's internal checks abort the process by default. Created past validate() with a mass
// whose inertia overflows, ODE fails its mass check; the adapter's handler turns it into an
// exception naming ODE's message, and the process goes on.
TEST(Health, OdeInternalErrorIsAnExceptionNotAnAbort) {
  const EngineInfo* ode = find_engine("ode");
  if (ode == nullptr) GTEST_SKIP() << "ode not built";
  Scenario sc = load_scenario("slope30");
  sc.hopper.body_mass_kg = 1e308;  // refused by validate(); the factory is called directly
  try {
    ode->create(make_model_unvalidated_for_tests(sc));
    ADD_FAILURE() << "ODE accepted an infinite inertia";
  } catch (const ParamError& e) {
    ADD_FAILURE() << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ODE internal error"), std::string::npos) << e.what();
    std::printf("  %s\n", e.what());
  }
  // And ODE still works afterwards.
  EXPECT_EQ(run_scenario(load_scenario("slope30"), "ode", RunOptions{}).status, RunStatus::ok);
}

TEST(Health, StopFlagEndsTheRunInterrupted) {
  Scenario sc = load_scenario("slope30");
  std::atomic<int> stop{2};
  RunOptions opts;
  opts.stop = &stop;
  const RunResult r = run_scenario(sc, "core", opts);
  EXPECT_EQ(r.status, RunStatus::interrupted);
  EXPECT_EQ(r.metrics.steps, kStopCheckSamples);
}

TEST(Health, ForeignEngineSettingsAreRefused) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "bullet.erp", "0.5");
  EXPECT_THROW(check_engine_settings_in_run(sc, {"core"}), ParamError);
  EXPECT_NO_THROW(check_engine_settings_in_run(sc, {"core", "bullet"}));
  try {
    check_engine_settings_in_run(sc, {"core", "ode"});
    ADD_FAILURE() << "not refused";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "bullet.erp");
  }
}

TEST(Health, ZeroSampleRunIsRefused) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "duration_s", "2e-6");  // below dt_s = 5e-6: llround gives 0 samples
  try {
    validate(sc);
    ADD_FAILURE() << "not refused";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "duration_s");
  }
}

}  // namespace
}  // namespace hopslope

// The Controller interface through the run loop (controller.hpp, runner.hpp): the registry
// and ControllerSet, the paper controller bit for bit as the compensator it wraps, the
// rate/hold schedule of a controller with its own rate, a controller's option table, and
// a controller that throws (status controller_error, never a crash).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "hopslope/controllers/paper.hpp"
#include "hopslope/engine_options.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/sweep_core_lanes.hpp"
#include "scenario_helpers.hpp"

namespace hopslope {
namespace {

// Every metric a run reports, as bytes: two runs are "the same" when these are equal.
std::vector<double> metric_bits(const RunResult& r) {
  const RunMetrics& m = r.metrics;
  std::vector<double> v{m.drift_m,        m.com_drift_m,       m.foot_travel_m,   m.max_abs_drift_m, m.energy_initial_J,
                        m.energy_final_J, m.actuator_work_J,   m.peak_force_N,    m.peak_couple_N_m, m.sim_time_s,
                        m.foot_slip_path_m, m.peak_penetration_m, static_cast<double>(m.hops), static_cast<double>(m.steps)};
  v.insert(v.end(), m.stance_durations_s.begin(), m.stance_durations_s.end());
  return v;
}
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

Scenario short_slope30(const char* mode, double duration_s = 0.6) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "control", mode);
  sc.sim.duration_s = duration_s;
  return sc;
}

// ---- The registry. ----

TEST(ControllerRegistry, PaperIsBuiltInFirstAndNoControllerIsNamedLikeAnEngine) {
  ASSERT_FALSE(controller_registry().empty());
  EXPECT_STREQ(controller_registry().front().name, "paper");
  EXPECT_NE(ControllerSet::builtin().find("paper"), nullptr);
  EXPECT_EQ(ControllerSet::builtin().find("nosuch"), nullptr);
  EXPECT_NO_THROW(ControllerSet::builtin().check_disjoint(EngineSet::builtin()));
  for (const ControllerInfo& c : controller_registry()) {
    EXPECT_EQ(find_engine(c.name), nullptr) << c.name;
    EXPECT_NE(c.create, nullptr) << c.name;
    EXPECT_NE(std::string(c.description), "") << c.name;
  }
}

TEST(ControllerRegistry, UnknownControllerIsNamedWithTheKnownOnes) {
  Scenario sc = short_slope30("both");
  set_param(sc, "controller", "nosuch");
  try {
    run_scenario(sc, "core");
    FAIL() << "an unknown controller ran";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "controller");
    EXPECT_NE(std::string(e.what()).find("unknown controller 'nosuch' (known: paper"), std::string::npos) << e.what();
  }
  // The spelling is checked when it is set.
  EXPECT_THROW(set_param(sc, "controller", "Bad-Name"), ParamError);
  EXPECT_THROW(set_param(sc, "controller", ""), ParamError);
}

// A controller of this test's own: a constant force, with a gain row in its table.
constexpr OptionSpec kConstOptions[] = {
    {"force_N", 0.0, -10.0, 10.0, OptionType::number, "N", "constant x force on the body"},
    {"rate_hz", 0.0, 0.0, 1e6, OptionType::number, "Hz", "control rate (0 = every sample)"},
};
class ConstController : public Controller {
 public:
  explicit ConstController(ModelPtr model) : opts_("const", kConstOptions, *model), model_(std::move(model)) {}
  double rate_hz() const override { return opts_.number("rate_hz"); }
  Actuation command(const Observation&) override {
    ++calls_;
    Actuation a;
    a.force_on_body_N = Vec3::UnitX() * opts_.number("force_N");
    return a;
  }
  std::vector<ControllerValue> telemetry() const override { return {{"calls", static_cast<double>(calls_), true, "1"}}; }
  std::vector<EngineSetting> settings() const override { return opts_.settings(); }

 private:
  EngineOptions opts_;
  ModelPtr model_;
  long long calls_ = 0;
};
std::unique_ptr<Controller> make_const(ModelPtr m) { return std::make_unique<ConstController>(std::move(m)); }
const ControllerInfo kConstInfo{"const", "a constant force (test)", &make_const, kConstOptions};

ControllerSet with_const() {
  ControllerSet set(controller_registry());
  set.add(kConstInfo, "", "controller");
  return set;
}

TEST(ControllerRegistry, AddRefusesBadNamesClashesAndMissingFactories) {
  ControllerSet set = with_const();
  EXPECT_NE(set.find("const"), nullptr);
  EXPECT_EQ(set.names(), ControllerSet::builtin().names() + ", const");
  EXPECT_THROW(set.add(kConstInfo, "/x/libclash.so", "--plugin"), ParamError);  // taken
  EXPECT_THROW(set.add(ControllerInfo{"Const", "", &make_const, {}}, "", "--plugin"), ParamError);
  EXPECT_THROW(set.add(ControllerInfo{"nofactory", "", nullptr, {}}, "", "--plugin"), ParamError);
  // A name that is also an engine's: its "<name>.<key>" settings would be ambiguous.
  ControllerSet clash;
  clash.add(ControllerInfo{"ode", "", &make_const, {}}, "/x/libode_ctrl.so", "--plugin");
  EngineSet engines(engine_registry());
  if (engines.find("ode") != nullptr) {
    EXPECT_THROW(clash.check_disjoint(engines, "--plugin"), ParamError);
  }
  ControllerSet core_named;
  core_named.add(ControllerInfo{"core", "", &make_const, {}}, "", "controller");
  EXPECT_THROW(core_named.check_disjoint(EngineSet::builtin()), ParamError);
}

TEST(ControllerRegistry, SettingsAreCheckedAgainstTheRunsControllerAndItsTable) {
  const ControllerSet set = with_const();
  RunOptions opts;
  opts.controllers = &set;
  Scenario sc = short_slope30("none", 0.01);
  set_param(sc, "controller", "const");
  set_param(sc, "const.force_N", "1");
  EXPECT_NO_THROW(run_scenario(sc, "core", opts));
  auto message_of = [&](const Scenario& s) -> std::string {
    try {
      run_scenario(s, "core", opts);
    } catch (const ParamError& e) {
      return e.what();
    }
    return "";
  };
  Scenario unknown_key = sc;
  set_param(unknown_key, "const.nosuch", "1");
  EXPECT_NE(message_of(unknown_key).find("const.nosuch: unknown const setting (known: const.force_N, const.rate_hz)"),
            std::string::npos)
      << message_of(unknown_key);
  Scenario out_of_range = sc;
  set_param(out_of_range, "const.force_N", "11");
  EXPECT_NE(message_of(out_of_range).find("const.force_N: must be in [-10, 10] N"), std::string::npos)
      << message_of(out_of_range);
  Scenario not_in_run = short_slope30("none", 0.01);  // the paper controller runs
  set_param(not_in_run, "const.force_N", "1");
  EXPECT_NE(message_of(not_in_run).find("const.force_N: is a setting of controller 'const', which is not in this run"),
            std::string::npos)
      << message_of(not_in_run);
  Scenario nobody = sc;
  set_param(nobody, "nobody.x", "1");
  EXPECT_NE(message_of(nobody).find("nobody.x: no engine 'nobody' or controller of that name"), std::string::npos) << message_of(nobody);
  // An engine's setting still reaches its engine with a controller other than paper.
  Scenario engine_key = sc;
  set_param(engine_key, "ode.erp", "0.5");
  if (find_engine("ode") != nullptr) {
    EXPECT_NO_THROW(run_scenario(engine_key, "ode", opts));
    set_param(engine_key, "ode.nosuch", "1");
    EXPECT_THROW(run_scenario(engine_key, "ode", opts), ParamError);
  }
}

// ---- The paper controller: bit for bit the compensator. ----

TEST(PaperController, EveryPathIsTheCompensatorBitForBit) {
  for (const char* mode : {"none", "step1", "damping", "both"}) {
    Scenario sc = short_slope30(mode);
    const RunResult direct = run_scenario(sc, "core");
    EXPECT_EQ(direct.controller, "paper");
    Scenario named = sc;
    set_param(named, "controller", "paper");
    const RunResult by_name = run_scenario(named, "core");
    // The same compensator as an object the caller holds (RunOptions::controller).
    const ModelPtr model = make_model(sc);
    PaperController object(model);
    RunOptions opts;
    opts.controller = &object;
    opts.controller_name = "paper";
    const RunResult by_object = run_model(model, "core", opts);
    EXPECT_TRUE(same_bits(metric_bits(direct), metric_bits(by_name))) << mode;
    EXPECT_TRUE(same_bits(metric_bits(direct), metric_bits(by_object))) << mode;
    EXPECT_EQ(direct.control.flights, by_object.control.flights) << mode;
    EXPECT_EQ(direct.control.stance_ticks, by_object.control.stance_ticks) << mode;
  }
}

// The paper controller called through the virtual command(), in a loop of this test's:
// the same final state, bit for bit, as run_loop() with the Compensator (the golden path).
TEST(PaperController, VirtualCommandEqualsTheCompensatorsUpdate) {
  Scenario sc = short_slope30("both", 0.5);
  set_param(sc, "control_rate_hz", "1000");  // its own hold inside, as before
  const ModelPtr model = make_model(sc);
  auto e1 = create_engine("core", model);
  auto e2 = create_engine("core", model);
  Compensator comp(model);
  PaperController paper(model);
  Controller& as_controller = paper;
  EXPECT_EQ(as_controller.rate_hz(), 0.0);
  for (long long n = 0; n < model->samples(); ++n) {
    e1->step(comp.update(e1->observe()));
    e2->step(as_controller.command(e2->observe()));
  }
  const HopperState a = e1->observe().state, b = e2->observe().state;
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
  EXPECT_EQ(paper.telemetry().front().key, "flights");
  EXPECT_EQ(paper.telemetry().front().value, static_cast<double>(comp.telemetry().flights));
}

// The sweep's SIMD lanes are the compensator's arithmetic: only the paper controller's
// cases are lanes; another controller's are refused there (they run through run_model).
TEST(ControllerLoop, OnlyThePaperControllerRunsAsALane) {
  Scenario sc = short_slope30("both", 0.01);
  EXPECT_TRUE(core_lane_capable(sc));
  Scenario other = sc;
  set_param(other, "controller", "const");
  EXPECT_FALSE(core_lane_capable(other));
  EXPECT_THROW(run_core_lanes({make_model(sc), make_model(other)}), ParamError);
  EXPECT_EQ(run_core_lanes({make_model(sc)}).size(), 1u);
}

// ---- Another controller through the interface. ----

// A zero actuation every sample through the generic path equals mode none (which
// commands exactly zero) through the compensator's, bit for bit: the loop adds nothing.
TEST(ControllerLoop, AZeroControllerEqualsModeNoneBitForBit) {
  const ControllerSet set = with_const();
  RunOptions opts;
  opts.controllers = &set;
  Scenario sc = short_slope30("none", 0.6);
  const RunResult none = run_scenario(sc, "core");
  set_param(sc, "controller", "const");  // force_N 0
  const RunResult zero = run_scenario(sc, "core", opts);
  EXPECT_EQ(zero.status, RunStatus::ok);
  EXPECT_EQ(zero.controller, "const");
  EXPECT_TRUE(same_bits(metric_bits(none), metric_bits(zero)));
  ASSERT_EQ(zero.controller_settings.size(), 2u);
  EXPECT_EQ(zero.controller_settings[0].key, "const.force_N");
  ASSERT_EQ(zero.controller_telemetry.size(), 1u);
  EXPECT_EQ(zero.controller_telemetry[0].value, static_cast<double>(sample_count(sc)));  // every sample
}

// A controller at its own rate: command() at the first sample and then every 1/rate_hz,
// the actuation held in between, as the trajectory's force shows sample by sample.
TEST(ControllerLoop, ItsRateIsKeptAndTheActuationHeldBetweenTicks) {
  struct Stepper : Controller {
    double rate = 1000.0;
    std::vector<double> tick_times;
    double rate_hz() const override { return rate; }
    Actuation command(const Observation& obs) override {
      tick_times.push_back(obs.time_s);
      Actuation a;
      a.force_on_body_N = Vec3::UnitX() * (1e-6 * static_cast<double>(tick_times.size()));
      return a;
    }
  };
  Scenario sc = short_slope30("none", 0.05);  // dt 5e-6: 200 samples a tick at 1 kHz
  const ModelPtr model = make_model(sc);
  ASSERT_DOUBLE_EQ(model->dt_s(), 5e-6);
  Stepper c;
  RunOptions opts;
  opts.controller = &c;
  opts.controller_name = "stepper";
  opts.record_trajectory = true;
  Scenario every = sc;
  every.sim.trajectory_decimation = 1;
  const ModelPtr model1 = make_model(every);
  const RunResult r = run_model(model1, "core", opts);
  ASSERT_EQ(r.status, RunStatus::ok) << r.status_reason;
  const long long samples = model1->samples();
  ASSERT_EQ(static_cast<long long>(c.tick_times.size()), samples / 200);  // 10000 samples: 50 ticks
  for (std::size_t k = 0; k < c.tick_times.size(); ++k) EXPECT_NEAR(c.tick_times[k], 1e-3 * static_cast<double>(k), 1e-12) << k;
  // trajectory[i] (i >= 1) is the state after sample i, stepped with the command of sample
  // i - 1: tick floor((i - 1) / 200) + 1.
  ASSERT_EQ(static_cast<long long>(r.trajectory.size()), samples + 1);
  for (long long i = 1; i <= samples; ++i) {
    const double want = 1e-6 * static_cast<double>((i - 1) / 200 + 1);
    ASSERT_EQ(x_of(r.trajectory[static_cast<std::size_t>(i)].force_on_body_N), want) << "sample " << i;
  }
  // rate 0: every sample.
  Stepper every_sample;
  every_sample.rate = 0.0;
  opts.controller = &every_sample;
  opts.record_trajectory = false;
  run_model(model, "core", opts);
  EXPECT_EQ(static_cast<long long>(every_sample.tick_times.size()), model->samples());
}

// A controller that throws ends the run with controller_error and its message; the
// metrics stop at the last healthy sample; nothing crashes. The same for a throw of a
// non-exception, and for a rate that is not a number.
TEST(ControllerLoop, AThrowIsTheStatusControllerErrorNeverACrash) {
  struct Thrower : Controller {
    int kind = 0;  // 0: ControllerError, 1: std::runtime_error, 2: an int
    Actuation command(const Observation& obs) override {
      if (obs.time_s >= 0.1) {
        if (kind == 0) throw ControllerError("gave up at 0.1 s");
        if (kind == 1) throw std::runtime_error("out of ideas");
        throw 42;
      }
      return {};
    }
  };
  const Scenario sc = short_slope30("none", 0.3);
  const ModelPtr model = make_model(sc);
  const RunResult healthy = run_model(model, "core");
  for (int kind : {0, 1, 2}) {
    Thrower t;
    t.kind = kind;
    RunOptions opts;
    opts.controller = &t;
    opts.controller_name = "thrower";
    const RunResult r = run_model(model, "core", opts);
    EXPECT_EQ(r.status, RunStatus::controller_error) << kind;
    EXPECT_STREQ(to_string(r.status), "controller_error");
    EXPECT_EQ(r.controller, "thrower");
    const char* want[] = {"gave up at 0.1 s", "out of ideas", "not a std::exception"};
    EXPECT_NE(r.status_reason.find(want[kind]), std::string::npos) << r.status_reason;
    // The first sample at t >= 0.1 s is 20000 (dt 5e-6); it throws before its step.
    EXPECT_EQ(r.status_sample, 20001) << kind;
    EXPECT_NEAR(r.status_time_s, 0.1, 1e-9) << kind;
    EXPECT_EQ(r.metrics.steps, 20000) << kind;
    EXPECT_LT(r.metrics.sim_time_s, healthy.metrics.sim_time_s);
  }
  struct BadRate : Controller {
    double rate_hz() const override { return std::nan(""); }
    Actuation command(const Observation&) override { return {}; }
  };
  BadRate b;
  RunOptions opts;
  opts.controller = &b;
  const RunResult r = run_model(model, "core", opts);
  EXPECT_EQ(r.status, RunStatus::controller_error);
  EXPECT_NE(r.status_reason.find("rate_hz()"), std::string::npos) << r.status_reason;
}

// The loop through the interface allocates nothing either (a controller that does not,
// at its own rate, with the health checks run_model makes).
TEST(ControllerLoop, TheInterfacePathAllocatesNothing) {
  if (!testing::allocation_counting_enabled()) GTEST_SKIP() << "sanitizer build";
  Scenario sc = short_slope30("none", 0.45);  // through touchdown, stance and liftoff, as Allocation.*
  set_param(sc, "controller", "const");
  set_param(sc, "const.rate_hz", "1000");
  const ModelPtr model = make_model(sc);
  auto engine = create_engine("core", model);
  ConstController c(model);
  MetricsAccumulator metrics(model, engine->observe());
  HealthMonitor health(model, engine->observe());
  const long long before = testing::allocation_count();
  const long long steps = run_loop(*engine, c, metrics, model->samples(), {}, nullptr, 1, &health);
  EXPECT_EQ(testing::allocation_count() - before, 0);
  EXPECT_EQ(steps, model->samples());
}

}  // namespace
}  // namespace hopslope

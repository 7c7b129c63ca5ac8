// The Raibert-style baseline controller (run/include/hopslope/controllers/raibert.hpp,
// docs/controllers.md "The Raibert-style baseline"): the pieces of its law against their
// analytic values, the symmetry of its command, its settings, no allocation in command(),
// and that it hops on the core's slope30 without falling.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "alloc_counter.hpp"
#include "hopslope/controllers/raibert.hpp"
#include "hopslope/health.hpp"
#include "hopslope/metrics.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope {
namespace {

constexpr double kG = 9.81;
constexpr double kMb = 0.095, kK = 500.0, kD0 = 0.10;

// The run loop of a controller, as the product's runner calls one: command() at the first
// sample and whenever a tick is due, the last actuation held in between; the health checks
// and the metrics after every sample.
struct LoopResult {
  RunMetrics metrics;
  RunStatus status = RunStatus::ok;
  std::string reason;
  long long steps = 0;
};
// The engine gets the scenario without the controller's "raibert.*" settings: they are
// not its settings (an engine's factory refuses a key of a prefix it does not know).
ModelPtr engine_model(const Scenario& sc) {
  Scenario e = sc;
  std::erase_if(e.engine_options, [](const auto& kv) { return kv.first.rfind("raibert.", 0) == 0; });
  return make_model(e);
}
LoopResult run_controller(Controller& ctrl, const ModelPtr& model, const char* engine_name, long long steps) {
  auto engine = create_engine(engine_name, engine_model(model->scenario()));
  Observation obs = engine->observe();
  MetricsAccumulator metrics(model, obs);
  HealthMonitor health(model, obs);
  const double period = ctrl.rate_hz() > 0.0 ? 1.0 / ctrl.rate_hz() : 0.0;
  double next_tick = 0.0;
  bool started = false;
  Actuation act;
  LoopResult r;
  for (long long n = 0; n < steps; ++n) {
    if (!started || period == 0.0 || obs.time_s + 1e-12 >= next_tick) {
      act = ctrl.command(obs);
      next_tick = started ? next_tick + period : obs.time_s + period;
      started = true;
    }
    if (!health.check_command(n + 1, obs.time_s, act)) break;
    engine->step(act);
    obs = engine->observe();
    const ContactReport contact = engine->contact();
    if (!health.check(n + 1, obs, contact, act, *engine)) break;
    ++r.steps;
    if (!metrics.add(obs, contact, act)) break;
  }
  r.status = health.status();
  r.reason = health.reason();
  r.metrics = metrics.finish(r.status == RunStatus::ok ? engine->observe() : health.last_healthy());
  return r;
}

std::unique_ptr<Controller> make_raibert(const Scenario& sc) { return raibert_controller_info().create(make_model(sc)); }

double telemetry(const Controller& c, const std::string& key) {
  for (const ControllerValue& v : c.telemetry())
    if (v.key == key) return v.value;
  ADD_FAILURE() << "no telemetry value " << key;
  return std::nan("");
}

// ---- The pieces of the law, analytically. ----

TEST(Raibert, StanceTimeIsTheBodyOnThePinnedSpring) {
  const double w = std::sqrt(kK / kMb);
  // Without gravity's preload (V -> inf) half a period; from rest, the whole period of
  // the oscillation about the preloaded length.
  EXPECT_NEAR(raibert_stance_time_s(1e9, kMb, kK, kG), std::numbers::pi / w, 1e-9);
  EXPECT_NEAR(raibert_stance_time_s(0.0, kMb, kK, kG), 2.0 * std::numbers::pi / w, 1e-12);
  // Against the equation of motion m x'' = −k x + m g (compression x, from x = 0 at speed
  // V), integrated with RK4 until x returns to 0.
  for (const double v : {0.5, 3.43}) {
    double x = 0.0, xd = v, t = 0.0;
    const double h = 1e-7;
    const auto acc = [&](double xx) { return -kK / kMb * xx + kG; };
    while (true) {
      const double k1x = xd, k1v = acc(x);
      const double k2x = xd + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x);
      const double k3x = xd + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x);
      const double k4x = xd + h * k3v, k4v = acc(x + h * k3x);
      const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
      xd += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
      if (t > 1e-3 && xn < 0.0) {
        t += h * x / (x - xn);
        break;
      }
      x = xn;
      t += h;
    }
    EXPECT_NEAR(raibert_stance_time_s(v, kMb, kK, kG), t, 1e-6) << "V = " << v;
  }
}

TEST(Raibert, StanceMapTimesTheStanceAndHasRaibertsRigidLegLimit) {
  for (const double v : {0.5, 3.43}) {
    const StanceMap m = raibert_stance_map(v, kMb, kK, kD0, kG);
    EXPECT_NEAR(m.stance_s, raibert_stance_time_s(v, kMb, kK, kG), 1e-7) << v;
    // The stance is time-reversible about mid-stance: the map's diagonal is equal and its
    // determinant 1 (a Hamiltonian flow).
    EXPECT_NEAR(m.xx, m.uu, 1e-6 * m.uu) << v;
    EXPECT_NEAR(m.xx * m.uu - m.xu * m.ux, 1.0, 1e-6) << v;
    // A foot behind the body (x0 > 0) pushes it forward; a motion grows on the tilting leg.
    EXPECT_GT(m.ux, 0.0);
    EXPECT_GT(m.uu, 1.0);
  }
  // A stiff leg is Raibert's rigid one: without a foot mass the neutral point's coefficient
  // is T_s/2 and the deadbeat gain d0/(2V), the impulse 2V·m_b turned through x0/d0.
  const double v = 3.43;
  const StanceMap stiff = raibert_stance_map(v, kMb, 1e7, kD0, kG);
  const PlacementCoefficients pc = raibert_placement(stiff, kMb, 0.0);
  EXPECT_NEAR(pc.neutral_s, stiff.stance_s / 2.0, 0.02 * stiff.stance_s / 2.0);
  EXPECT_NEAR(pc.deadbeat_s, kD0 / (2.0 * v), 0.02 * kD0 / (2.0 * v));
  // The paper's soft leg (compressed to about half its length): the leg's lever shortens
  // as it loads and the motion grows on the tilted leg, so a foot offset acts several times
  // more strongly than on a rigid leg, and the neutral point lies nearer the body.
  const PlacementCoefficients soft = raibert_placement(raibert_stance_map(v, kMb, kK, kD0, kG), kMb, 0.005);
  EXPECT_LT(soft.deadbeat_s, 0.5 * kD0 / (2.0 * v));
  EXPECT_GT(soft.neutral_s, 0.0);
  EXPECT_LT(soft.neutral_s, soft.stance_s / 2.0);
}

TEST(Raibert, NeutralPointIsVerticalAtRestAndMirrorsTheVelocity) {
  const double ns = raibert_placement(raibert_stance_map(3.43, kMb, kK, kD0, kG), kMb, 0.005).neutral_s;
  EXPECT_EQ(raibert_neutral_angle_rad(0.0, ns, kD0), 0.0);
  // Moving uphill (+), the foot lands ahead uphill: the body downhill of it, alpha < 0.
  const double a = raibert_neutral_angle_rad(0.2, ns, kD0);
  EXPECT_LT(a, 0.0);
  EXPECT_NEAR(std::sin(-a) * kD0, 0.2 * ns, 1e-15);  // the foot neutral_s·v ahead
  EXPECT_EQ(raibert_neutral_angle_rad(-0.2, ns, kD0), -a);
}

TEST(Raibert, PlacementCorrectsTowardTheTargetVelocity) {
  const PlacementCoefficients pc = raibert_placement(raibert_stance_map(3.43, kMb, kK, kD0, kG), kMb, 0.005);
  const double ns = pc.neutral_s, kv = pc.deadbeat_s;
  const AngleBand wide{-1.0, 1.0};
  // At the target velocity the placement is the neutral point.
  EXPECT_NEAR(raibert_touchdown_angle_rad(0.2, 0.2, ns, kv, kD0, wide), raibert_neutral_angle_rad(0.2, ns, kD0), 1e-15);
  // Faster than the target: the foot further ahead (alpha below neutral), which brakes.
  EXPECT_LT(raibert_touchdown_angle_rad(0.2, 0.0, ns, kv, kD0, wide), raibert_neutral_angle_rad(0.2, ns, kD0));
  EXPECT_GT(raibert_touchdown_angle_rad(-0.2, 0.0, ns, kv, kD0, wide), raibert_neutral_angle_rad(-0.2, ns, kD0));
  // Symmetric in the velocity on level ground; at rest with a target of 0, vertical.
  EXPECT_EQ(raibert_touchdown_angle_rad(-0.1, 0.0, ns, kv, kD0, wide), -raibert_touchdown_angle_rad(0.1, 0.0, ns, kv, kD0, wide));
  EXPECT_EQ(raibert_touchdown_angle_rad(0.0, 0.0, ns, kv, kD0, wide), 0.0);
}

TEST(Raibert, FrictionBandIsCentredOnTheSlopeNormal) {
  const double c = 0.99 * 0.6;
  const double beta = std::atan(c);
  const AngleBand level = raibert_friction_band(0.0, c, deg_to_rad(40.0));
  EXPECT_EQ(level.lo_rad, -level.hi_rad);
  EXPECT_NEAR(level.hi_rad, beta, 1e-15);
  // On 30 deg the cone about the normal (alpha = −30 deg) leaves a vertical leg 0.7 deg of
  // margin toward the body uphill, and the max lean bounds the other side.
  const AngleBand b = raibert_friction_band(deg_to_rad(30.0), c, deg_to_rad(20.0));
  EXPECT_NEAR(b.hi_rad, beta - deg_to_rad(30.0), 1e-15);
  EXPECT_NEAR(rad_to_deg(b.hi_rad), 0.71, 0.005);
  EXPECT_EQ(b.lo_rad, -deg_to_rad(20.0));
  // Moving downhill fast asks for the foot downhill (alpha > 0): outside the cone, clipped.
  bool clipped = false;
  const double ts = 0.01;  // a neutral coefficient, s
  EXPECT_EQ(raibert_touchdown_angle_rad(-0.3, 0.0, ts, 0.0146, kD0, b, &clipped), b.hi_rad);
  EXPECT_TRUE(clipped);
  raibert_touchdown_angle_rad(0.0, 0.0, ts, 0.0146, kD0, b, &clipped);
  EXPECT_FALSE(clipped);
  // Steeper than the cone: a vertical leg slides; the band leans the leg toward the normal.
  const AngleBand steep = raibert_friction_band(deg_to_rad(40.0), c, deg_to_rad(20.0));
  EXPECT_LT(steep.hi_rad, 0.0);
  EXPECT_EQ(raibert_touchdown_angle_rad(0.0, 0.0, ts, 0.0146, kD0, steep), steep.hi_rad);
  // A band the max lean cannot reach: the reachable lean nearest to it.
  const AngleBand beyond = raibert_friction_band(deg_to_rad(60.0), c, deg_to_rad(20.0));
  EXPECT_EQ(beyond.lo_rad, -deg_to_rad(20.0));
  EXPECT_EQ(beyond.hi_rad, -deg_to_rad(20.0));
}

// ---- The controller. ----

TEST(Raibert, CommandIsZeroAtRestOnLevelGroundAndMirrorsAState) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "slope_deg", "0");
  set_param(sc, "tilt_deg", "0");
  const ModelPtr model = make_model(sc);
  auto c0 = raibert_controller_info().create(model);
  Observation obs;
  obs.state = model->start();
  EXPECT_EQ(c0->command(obs).force_on_body_N, Vec3::Zero());
  // A leaning, spinning, moving hopper and its mirror image in x.
  Observation a = obs, b = obs;
  a.state.body_pos_m = obs.state.foot_pos_m + Vec3{0.01, 0.0, 0.0995};
  a.state.body_vel_m_s = Vec3{0.15, 0.0, -1.0};
  a.state.foot_vel_m_s = Vec3{0.05, 0.0, -1.0};
  b.state = a.state;
  for (Vec3* v : {&b.state.body_pos_m, &b.state.foot_pos_m, &b.state.body_vel_m_s, &b.state.foot_vel_m_s}) (*v)[0] = -(*v)[0];
  auto ca = raibert_controller_info().create(model);
  auto cb = raibert_controller_info().create(model);
  const Vec3 fa = ca->command(a).force_on_body_N, fb = cb->command(b).force_on_body_N;
  EXPECT_NE(x_of(fa), 0.0);
  EXPECT_EQ(x_of(fa), -x_of(fb));
  EXPECT_EQ(z_of(fa), z_of(fb));
  EXPECT_EQ(y_of(fa), 0.0);
}

TEST(Raibert, SettingsAreOnePerRowAndBadOnesAreRefusedNamingTheKey) {
  Scenario sc = load_scenario("slope30");
  auto c = make_raibert(sc);
  ASSERT_EQ(c->settings().size(), raibert_options().size());
  EXPECT_EQ(c->settings()[0].key, "raibert.rate_hz");
  EXPECT_EQ(raibert_controller_info().options.size(), raibert_options().size());
  EXPECT_STREQ(raibert_controller_info().name, "raibert");
  for (const auto& [key, value] : {std::pair<const char*, const char*>{"raibert.velocity_gain", "3"},
                                   {"raibert.servo_bandwidth_rad_s", "0"},
                                   {"raibert.friction_use", "1.5"},
                                   {"raibert.rate_hz", "-1"},
                                   {"raibert.no_such_key", "1"}}) {
    Scenario bad = load_scenario("slope30");
    set_param(bad, key, value);
    try {
      make_raibert(bad);
      ADD_FAILURE() << key << " = " << value << " was accepted";
    } catch (const ParamError& e) {
      EXPECT_EQ(e.key(), key);
    }
  }
  set_param(sc, "raibert.rate_hz", "1000");
  EXPECT_EQ(make_raibert(sc)->rate_hz(), 1000.0);
}

TEST(Raibert, CommandAllocatesNothing) {
  if (!testing::allocation_counting_enabled()) GTEST_SKIP() << "sanitizer build";
  Scenario sc = load_scenario("slope30");
  set_param(sc, "raibert.apex_height_m", "0.7");  // the thrust path too
  const ModelPtr model = make_model(sc);
  auto ctrl = raibert_controller_info().create(model);
  auto engine = create_engine("core", engine_model(sc));
  Observation obs = engine->observe();
  long long allocated = 0;
  // Through the first touchdown, stance and liftoff: 0.45 s.
  for (int n = 0; n < 90000; ++n) {
    const long long before = testing::allocation_count();
    const Actuation act = ctrl->command(obs);
    allocated += testing::allocation_count() - before;
    engine->step(act);
    obs = engine->observe();
  }
  EXPECT_EQ(allocated, 0);
  EXPECT_GE(telemetry(*ctrl, "flights"), 2.0);
  EXPECT_GT(telemetry(*ctrl, "thrust_ticks"), 0.0);
}

// On the core's slope30, from the paper's lean and from 1 deg, the baseline hops for 2 s
// without falling (its full measurement over 3 s and 10 s on every engine is in
// docs/results.md).
TEST(Raibert, HopsOnSlope30WithoutFalling) {
  for (const char* tilt : {"0.006", "1"}) {
    Scenario sc = load_scenario("slope30");
    set_param(sc, "tilt_deg", tilt);
    set_param(sc, "duration_s", "2");
    const ModelPtr model = make_model(sc);
    auto ctrl = raibert_controller_info().create(model);
    const LoopResult r = run_controller(*ctrl, model, "core", model->samples());
    EXPECT_EQ(r.status, RunStatus::ok) << r.reason;
    EXPECT_FALSE(r.metrics.fell) << tilt << ": " << r.metrics.fall_reason;
    EXPECT_NEAR(r.metrics.sim_time_s, 2.0, 1e-9);
    EXPECT_GE(r.metrics.hops, 2) << tilt;
    // One plan at the start and one per liftoff.
    EXPECT_EQ(telemetry(*ctrl, "flights"), 1.0 + static_cast<double>(r.metrics.stance_durations_s.size())) << tilt;
  }
}

// The deadbeat gain of the stance map: on level ground, asked for 0.1 m/s from rest, the
// first hop leaves at 0.1 m/s. The linearisation's error is of second order in the lean
// (1.4 deg here), so 1 % is its bound, not a fit.
TEST(Raibert, DeadbeatPlacementReachesTheTargetVelocityInOneHop) {
  for (const char* v : {"0.1", "-0.1"}) {
    Scenario sc = load_scenario("slope30");
    set_param(sc, "slope_deg", "0");
    set_param(sc, "duration_s", "0.7");  // the first stance ends at 0.39 s
    set_param(sc, "raibert.target_velocity_m_s", v);
    const ModelPtr model = make_model(sc);
    auto ctrl = raibert_controller_info().create(model);
    const LoopResult r = run_controller(*ctrl, model, "core", model->samples());
    ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
    ASSERT_EQ(telemetry(*ctrl, "flights"), 2.0);
    EXPECT_NEAR(telemetry(*ctrl, "placement_velocity_m_s"), std::stod(v), 1e-3) << v;
  }
}

// On slope30 the friction band stops a request the cone cannot carry: asked to hop uphill
// at 0.1 m/s the placement is clipped (the stance would end with the body uphill of the
// foot, outside the cone) and the hopper goes on hopping, slower than asked, without a fall.
TEST(Raibert, OnSlope30AnUphillRequestIsLimitedByTheFrictionBand) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "duration_s", "2");
  set_param(sc, "raibert.target_velocity_m_s", "0.1");
  const ModelPtr model = make_model(sc);
  auto ctrl = raibert_controller_info().create(model);
  const LoopResult r = run_controller(*ctrl, model, "core", model->samples());
  EXPECT_EQ(r.status, RunStatus::ok) << r.reason;
  EXPECT_FALSE(r.metrics.fell) << r.metrics.fall_reason;
  EXPECT_GT(telemetry(*ctrl, "band_clipped_ticks"), 0.0);
  const double v = telemetry(*ctrl, "placement_velocity_m_s");
  EXPECT_GT(v, 0.0);
  EXPECT_LT(v, 0.08);
  // With the request off, the same robot on the same slope is never clipped.
  Scenario still = load_scenario("slope30");
  set_param(still, "duration_s", "2");
  const ModelPtr m2 = make_model(still);
  auto c2 = raibert_controller_info().create(m2);
  run_controller(*c2, m2, "core", m2->samples());
  EXPECT_EQ(telemetry(*c2, "band_clipped_ticks"), 0.0);
}

// In space (the lean at 45 deg to the fall line; the lean across it), the law in its two
// sections: the core's hopper hops for 2 s without falling and stays within a millimetre.
TEST(Raibert, HopsInSpaceWithoutFalling) {
  for (const char* name : {"slope30_3d", "cross_slope"}) {
    Scenario sc = load_scenario(name);
    set_param(sc, "duration_s", "2");
    const ModelPtr model = make_model(sc);
    ASSERT_TRUE(model->three_d()) << name;
    auto ctrl = raibert_controller_info().create(model);
    const LoopResult r = run_controller(*ctrl, model, "core", model->samples());
    EXPECT_EQ(r.status, RunStatus::ok) << name << ": " << r.reason;
    EXPECT_FALSE(r.metrics.fell) << name << ": " << r.metrics.fall_reason;
    EXPECT_GE(r.metrics.hops, 2) << name;
    EXPECT_LE(r.metrics.drift_xy_m, 1e-3) << name;
  }
}

TEST(Raibert, StanceFeasibleKeepsTheLiftoffInTheBand) {
  const StanceMap m = raibert_stance_map(3.43, kMb, kK, kD0, kG);
  const AngleBand b = raibert_friction_band(deg_to_rad(30.0), 0.594, deg_to_rad(20.0));
  // Moving uphill at 0.1 m/s with the foot 0.3 deg behind: the stance would end at
  // x_lo = xx·x0 + xu·v, beyond the band's upper end; the touchdown is pulled back so it
  // ends there.
  const double v = 0.1;
  bool clipped = false;
  const double a = raibert_stance_feasible_rad(deg_to_rad(0.3), v, m, kD0, b, &clipped);
  EXPECT_TRUE(clipped);
  EXPECT_NEAR(m.xx * kD0 * std::sin(a) + m.xu * v, kD0 * std::sin(b.hi_rad), 1e-15);
  // A touchdown whose stance stays inside is left alone.
  const double ok = raibert_stance_feasible_rad(deg_to_rad(-0.1), 0.0, m, kD0, b, &clipped);
  EXPECT_FALSE(clipped);
  EXPECT_EQ(ok, deg_to_rad(-0.1));
}

}  // namespace
}  // namespace hopslope

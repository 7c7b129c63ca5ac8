// The compensator's equations, each against its closed form, and its behaviour on
// the core model.
#include <gtest/gtest.h>

#include <cmath>

#include "hopslope/compensator.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "scenario_helpers.hpp"

namespace hopslope {
namespace {

TEST(Compensator, Eq11IsTheMinimiserOfItsQuadratic) {
  const ImpactCoefficients ab{2.0, 30.0};
  const double ad = 0.01, a0 = 0.2, T = 0.35;
  const double a = touchdown_angle_eq11(ad, a0, T, ab);
  EXPECT_NEAR(a, (ad * 30.0 - 2.0 + a0 / T) / (30.0 + 1.0 / T), 1e-15);
  // J(α) = (A + B(α − α_d))²/(2B) + (α − α0)²/(2T): derivative zero at α*.
  auto dj = [&](double x) { return ab.a_rad_s + ab.b_per_s * (x - ad) + (x - a0) / T; };
  EXPECT_NEAR(dj(a), 0.0, 1e-12);
  // B <= 0 has no minimum: fall back to alpha_d.
  EXPECT_EQ(touchdown_angle_eq11(ad, a0, T, {1.0, -1.0}), ad);
}

TEST(Compensator, StickingImpactCoefficientsAreTheLegCrossVelocity) {
  const Slope sl = Slope::from_degrees(30.0);
  const Vec2 v{0.2, -3.0};
  const double d0 = 0.1;
  const ImpactCoefficients ab = impact_coefficients(ImpactModel::sticking, 0.0, v, fall_line_normal(sl), 0.0, d0);
  // ΔL/I = (ê × v)/d0 = (cos α v_x − sin α v_z)/d0 at α = 0: v_x/d0.
  EXPECT_NEAR(ab.a_rad_s, 0.2 / d0, 1e-12);
  EXPECT_NEAR(ab.b_per_s, 3.0 / d0, 1e-12);
  // Zero impact spin when the leg is along the velocity: α = atan2(v_x, v_z) + π.
  const double along = std::atan2(-x_of(v), -z_of(v));
  EXPECT_NEAR(impact_coefficients(ImpactModel::sticking, along, v, fall_line_normal(sl), 0.0, d0).a_rad_s, 0.0, 1e-12);
}

TEST(Compensator, NormalImpactCoefficientsCarryTheSlope) {
  const Slope sl = Slope::from_degrees(30.0);
  const Vec2 v{0.0, -3.0};
  const double vn = fall_line_normal(sl).dot(v);
  const ImpactCoefficients ab = impact_coefficients(ImpactModel::normal, 0.0, v, fall_line_normal(sl), 0.0, 0.1);
  // ΔL/I = (1+e) v_n (ê × n)/d0, ê × n = −sin(α + φ).
  EXPECT_NEAR(ab.a_rad_s, -vn * std::sin(sl.phi_rad) / 0.1, 1e-12);
  EXPECT_NEAR(ab.b_per_s, -vn * std::cos(sl.phi_rad) / 0.1, 1e-12);
  EXPECT_GT(ab.b_per_s, 0.0);
}

TEST(Compensator, PredictedFlightTimeMatchesTheCoreFirstTouchdown) {
  Scenario sc = load_scenario("slope30");
  auto engine = create_engine("core", sc);
  const Observation o = engine->observe();
  const double predicted = predict_flight_time_s(o, sc.hopper, sc.sim.gravity_m_s2, Slope::from_degrees(30.0));
  // Free fall from rest: c0 = 0.6 cos φ − ρ, a = g cos φ: t = sqrt(2 c0 / (g cos φ)).
  const double phi = deg_to_rad(30.0);
  const double exact = std::sqrt(2.0 * (0.6 * std::cos(phi) - 0.005) / (9.81 * std::cos(phi)));
  EXPECT_NEAR(predicted, exact, 1e-12);
  while (engine->observe().phase == ContactPhase::flight) engine->step({});
  EXPECT_NEAR(engine->observe().time_s, exact, 1e-5);
}

TEST(Compensator, NoneCommandsNothing) {
  Scenario sc = load_scenario("slope30");
  Compensator c(make_model(sc));
  auto engine = create_engine("core", sc);
  for (int i = 0; i < 100000; ++i) {
    const Actuation a = c.update(engine->observe());
    ASSERT_EQ(a.force_on_body_N, Vec3::Zero());
    engine->step(a);
  }
}

TEST(Compensator, RespectsTheForceLimitAndTheFrictionCone) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "control", "both");
  set_param(sc, "tilt_deg", "1");
  set_param(sc, "max_force_N", "0.05");
  auto engine = create_engine("core", sc);
  Compensator c(make_model(sc));
  const Slope sl = Slope::from_degrees(30.0);
  int at_limit = 0, cone_checks = 0;
  for (int i = 0; i < 300000; ++i) {
    const Observation o = engine->observe();
    const Actuation a = c.update(o);
    ASSERT_LE(a.force_on_body_N.norm(), 0.05 * (1.0 + 1e-12));
    if (a.force_on_body_N.norm() > 0.05 * (1.0 - 1e-9)) ++at_limit;
    if (o.phase == ContactPhase::stance) {
      // The foot's force with the reaction −P stays inside 0.99 · 0.6 of the cone.
      const Vec3 f = sc.hopper.foot_mass_kg * Vec3{0.0, 0.0, -9.81} + internal_forces(sc.hopper, o.state, a).on_foot_N;
      const double n = -sl.normal.dot(f), t = std::abs(sl.tangent.dot(f));
      if (a.force_on_body_N.norm() > 0.0) {
        ++cone_checks;
        ASSERT_LE(t, 0.99 * 0.6 * n * (1.0 + 1e-9)) << "t = " << o.time_s;
      }
    }
    engine->step(a);
  }
  // Both limits must have been exercised, or the checks above asserted nothing.
  EXPECT_GT(at_limit, 0) << "the force limit never bound";
  EXPECT_GT(cone_checks, 1000) << "too few stance samples with a command";
}

TEST(Compensator, ControlRateHoldsTheCommandBetweenTicks) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "control", "step1");
  set_param(sc, "tilt_deg", "1");
  set_param(sc, "control_rate_hz", "1000");
  auto engine = create_engine("core", sc);
  Compensator c(make_model(sc));
  int changes = 0;
  Actuation last{};
  const int n = 40000;  // 0.2 s of flight
  for (int i = 0; i < n; ++i) {
    const Actuation a = c.update(engine->observe());
    if (!(a.force_on_body_N == last.force_on_body_N)) ++changes;
    last = a;
    engine->step(a);
  }
  EXPECT_LE(changes, 201);  // at most one change per 1 ms tick
  EXPECT_GE(changes, 150);
}

// Behaviour on the paper's scenario (core). Bounds, not fitted values: the measured
// numbers are in docs/results.md.
RunResult run_mode(const char* mode, const char* tilt) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "control", mode);
  set_param(sc, "tilt_deg", tilt);
  return run_scenario(sc, "core");
}

TEST(CompensatorOnCore, WithoutControlTheHopperFallsFromPointZeroZeroSixDegrees) {
  const RunResult r = run_mode("none", "0.006");
  EXPECT_TRUE(r.metrics.fell);  // docs/definition.md §4: the uncontrolled system is unstable
}

TEST(CompensatorOnCore, AlphaZeroIsExactlySymmetric) {
  const RunResult r = run_mode("none", "0");
  EXPECT_FALSE(r.metrics.fell);
  EXPECT_EQ(r.metrics.drift_m, 0.0);  // every x-force is exactly zero
}

TEST(CompensatorOnCore, StepOneAndBothKeepTheHopperUpAndNearlyInPlace) {
  const RunResult none = run_mode("none", "0.006");
  const RunResult step1 = run_mode("step1", "0.006");
  const RunResult both = run_mode("both", "0.006");
  EXPECT_FALSE(step1.metrics.fell);
  EXPECT_FALSE(both.metrics.fell);
  EXPECT_GE(step1.metrics.hops, 4);
  EXPECT_LE(std::abs(step1.metrics.drift_m), 0.03 * std::abs(none.metrics.drift_m));  // paper: −97 %
  EXPECT_LE(std::abs(both.metrics.drift_m), 1e-4);
  EXPECT_LE(both.metrics.peak_force_N, both.scenario.hopper.max_force_N);
}

TEST(CompensatorOnCore, SaysWhenTheFrictionConeLimitLeavesStepTwoNothingToDo) {
  // 35° with the world's mu_s = 0.8 (the foot holds) but the compensator's assumed 0.6:
  // tan 35° = 0.70 > 0.99 · 0.6, so its cone limit zeroes every stance command, `both`
  // is exactly `step1`, and the telemetry says so. At 30° it does not.
  Scenario sc = load_scenario("slope30");
  set_param(sc, "slope_deg", "35");
  set_param(sc, "mu_static", "0.8");
  set_param(sc, "control", "step1");
  const RunResult step1 = run_scenario(sc, "core");
  set_param(sc, "control", "both");
  const RunResult both = run_scenario(sc, "core");
  EXPECT_GT(both.control.stance_ticks, 1000);
  EXPECT_EQ(both.control.cone_zeroed_ticks, both.control.stance_ticks);
  EXPECT_EQ(both.metrics.drift_m, step1.metrics.drift_m);
  const std::string why = compensator_blocked_reason(both.control, both.scenario.control, 35.0);
  EXPECT_NE(why.find("zeroed every stance command"), std::string::npos) << why;
  EXPECT_EQ(compensator_blocked_reason(step1.control, step1.scenario.control, 35.0), "");  // step1 has no stance command

  const RunResult at30 = run_mode("both", "0.006");
  EXPECT_EQ(compensator_blocked_reason(at30.control, at30.scenario.control, 30.0), "");
  EXPECT_LT(at30.control.cone_zeroed_ticks, at30.control.stance_ticks / 100);
}

}  // namespace
}  // namespace hopslope

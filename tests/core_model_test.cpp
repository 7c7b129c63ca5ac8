// The core model against hand-computed values and the rules of docs/definition.md §3, one at a time.
#include <gtest/gtest.h>

#include <cmath>

#include "hopslope/core_model.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/scenario_io.hpp"
#include "scenario_helpers.hpp"

namespace hopslope {
namespace {

Scenario slope30() { return load_scenario("slope30"); }

TEST(CoreModel, OneFlightStepOfEquationOneByHand) {
  // Leg stretched by 1 cm, vertical, at rest, far above the slope: a = g + k·s/m.
  Scenario sc = slope30();
  set_param(sc, "tilt_deg", "0");
  set_param(sc, "leg_stretch_m", "0.01");
  const CoreModel m = make_core_model(sc);
  CoreState st = make_core_state(m, sc);
  const HopperState s0 = st.s;
  core_step(m, st, {});
  // Spring force on the body: −k(|d|−d0) d̂ = −500·0.01 = −5 N along +z.
  const double dt = 5e-6;
  const double ab = -9.81 - 5.0 / 0.095;
  const double af = -9.81 + 5.0 / 0.005;
  // |d| − d0 is 0.01 only to rounding (1e-15 relative), hence the tolerances.
  EXPECT_NEAR(z_of(st.s.body_vel_m_s), ab * dt, 1e-16);
  EXPECT_NEAR(z_of(st.s.foot_vel_m_s), af * dt, 1e-16);
  EXPECT_NEAR(z_of(st.s.body_pos_m), z_of(s0.body_pos_m) + 0.5 * ab * dt * dt, 1e-16);
  EXPECT_NEAR(z_of(st.s.foot_pos_m), z_of(s0.foot_pos_m) + 0.5 * af * dt * dt, 1e-16);
  EXPECT_EQ(x_of(st.s.body_pos_m), 0.0);
  EXPECT_EQ(st.phase, ContactPhase::flight);
  // Second step uses v[n−1] and a[n−1]: r += v·dt + ½·a·dt² with the new a.
  const HopperState s1 = st.s;
  const double stretch1 = (s1.body_pos_m - s1.foot_pos_m).norm() - 0.1;
  const double ab1 = -9.81 - 500.0 * stretch1 / 0.095;
  core_step(m, st, {});
  EXPECT_NEAR(z_of(st.s.body_pos_m), z_of(s1.body_pos_m) + z_of(s1.body_vel_m_s) * dt + 0.5 * ab1 * dt * dt, 1e-15);
}

TEST(CoreModel, TouchdownRemovesTheFootsMomentumEquationFour) {
  Scenario sc = slope30();
  set_param(sc, "tilt_deg", "0");
  const CoreModel m = make_core_model(sc);
  CoreState st = make_core_state(m, sc);
  // Place the foot 1 µm into the slope, falling; the body above, falling faster.
  const double phi = m.slope.phi_rad;
  st.s.foot_pos_m = Vec3{0.0, 0.0, 0.005 / std::cos(phi) - 1e-6};
  st.s.body_pos_m = st.s.foot_pos_m + Vec3{0.0, 0.0, 0.1};
  st.s.foot_vel_m_s = Vec3{0.1, 0.0, -3.0};
  st.s.body_vel_m_s = Vec3{0.1, 0.0, -3.0};
  const HopperState before = st.s;
  const CoreAccel a = core_accelerations(m, st, {});
  EXPECT_TRUE(a.touchdown);
  EXPECT_EQ(a.phase, ContactPhase::stance);
  EXPECT_DOUBLE_EQ(x_of(a.foot_m_s2), -0.1 / 5e-6);
  EXPECT_DOUBLE_EQ(z_of(a.foot_m_s2), 3.0 / 5e-6);
  core_step(m, st, {});
  EXPECT_EQ(st.s.foot_vel_m_s, (Vec3{0.0, 0.0, 0.0}));  // v = v + (−v/Δt)·Δt, exactly 0
  EXPECT_DOUBLE_EQ(x_of(st.s.foot_pos_m), x_of(before.foot_pos_m) + 0.5 * 0.1 * 5e-6);  // r + ½·v·Δt
  EXPECT_DOUBLE_EQ(z_of(st.s.foot_pos_m), z_of(before.foot_pos_m) - 0.5 * 3.0 * 5e-6);
  // The body is not touched by the impact: its step is the free one.
  EXPECT_DOUBLE_EQ(x_of(st.s.body_vel_m_s), 0.1);
  EXPECT_EQ(st.phase, ContactPhase::stance);
}

TEST(CoreModel, NoTouchdownWhileMovingAwayFromTheSurface) {
  Scenario sc = slope30();
  const CoreModel m = make_core_model(sc);
  CoreState st = make_core_state(m, sc);
  st.s.foot_pos_m = Vec3{0.0, 0.0, 0.0};  // deep in the slope but moving out along n
  st.s.body_pos_m = Vec3{0.0, 0.0, 0.1};
  st.s.foot_vel_m_s = 1.0 * m.slope.normal;
  EXPECT_FALSE(core_accelerations(m, st, {}).touchdown);
}

// A foot at rest in stance pushed by a force at angle theta from the normal, into
// the slope: it holds exactly when tan(theta) <= mu_s.
CoreAccel stance_with_force(double mu_s, double ratio) {
  Scenario sc = slope30();
  set_param(sc, "mu_static", format_double(mu_s));
  set_param(sc, "mu_kinetic", format_double(std::min(0.42, mu_s)));
  set_param(sc, "spring_k_N_per_m", "0");
  set_param(sc, "gravity_m_s2", "1e-12");  // only the actuator reaction acts on the foot
  const CoreModel m = make_core_model(sc);
  CoreState st = make_core_state(m, sc);
  st.phase = ContactPhase::stance;
  st.s.foot_pos_m = Vec3{0.0, 0.0, 0.005 / std::cos(m.slope.phi_rad)};
  st.s.body_pos_m = st.s.foot_pos_m + Vec3{0.0, 0.0, 0.1};
  // The foot gets −P. Want on the foot: N = 1 into the slope, F_t = −ratio (downhill).
  const Vec3 on_foot = -1.0 * m.slope.normal - ratio * m.slope.tangent;
  return core_accelerations(m, st, {-on_foot});
}

TEST(CoreModel, StickSlipThresholdAtMuEqualsTanPhi) {
  const double tan30 = std::tan(deg_to_rad(30.0));
  // Gravity alone on 30°: F_t/N = tan 30° = 0.5774. Holds at mu_s = tan30 + ε, slides below.
  EXPECT_FALSE(stance_with_force(0.6, tan30).sliding);
  EXPECT_FALSE(stance_with_force(tan30 + 1e-9, tan30).sliding);
  EXPECT_TRUE(stance_with_force(tan30 - 1e-9, tan30).sliding);
  // At the boundary |F_t| = mu_s·N it holds (definition §3: |F_t| <= mu_s N stays put).
  EXPECT_FALSE(stance_with_force(0.5, 0.5 * (1.0 - 1e-12)).sliding);
  EXPECT_TRUE(stance_with_force(0.5, 0.5 + 1e-9).sliding);
}

TEST(CoreModel, SlidingUsesKineticFrictionAndSticksWhenSlipWouldReverse) {
  Scenario sc = slope30();
  set_param(sc, "spring_k_N_per_m", "0");
  const CoreModel m = make_core_model(sc);
  CoreState st = make_core_state(m, sc);
  st.phase = ContactPhase::stance;
  st.s.foot_pos_m = Vec3{0.0, 0.0, 0.005 / std::cos(m.slope.phi_rad)};
  st.s.body_pos_m = st.s.foot_pos_m + Vec3{0.0, 0.0, 0.2};
  // Sliding uphill at 1 mm/s: gravity and kinetic friction both decelerate it,
  // a = −g(sin φ + μk cos φ) along t.
  st.s.foot_vel_m_s = 1e-3 * m.slope.tangent;
  const CoreAccel a = core_accelerations(m, st, {});
  const double phi = m.slope.phi_rad;
  EXPECT_TRUE(a.sliding);
  EXPECT_NEAR(a.foot_m_s2.dot(m.slope.tangent), -9.81 * (std::sin(phi) + 0.42 * std::cos(phi)), 1e-12);
  // 1 µm/s uphill stops within the sample: a = −v/Δt, and the foot rests.
  st.s.foot_vel_m_s = 1e-9 * m.slope.tangent;
  const CoreAccel b = core_accelerations(m, st, {});
  EXPECT_TRUE(b.foot_stops);
  core_step(m, st, {});
  EXPECT_EQ(st.s.foot_vel_m_s, (Vec3{0.0, 0.0, 0.0}));
}

TEST(CoreModel, LiftoffWhenTheGroundWouldHaveToPull) {
  Scenario sc = slope30();
  const CoreModel m = make_core_model(sc);
  CoreState st = make_core_state(m, sc);
  st.phase = ContactPhase::stance;
  st.s.foot_pos_m = Vec3{0.0, 0.0, 0.005 / std::cos(m.slope.phi_rad)};
  // Spring stretched so it pulls the foot up harder than its weight: N < 0.
  st.s.body_pos_m = st.s.foot_pos_m + Vec3{0.0, 0.0, 0.1 + 2e-4};  // k·s = 0.1 N > m_f g = 0.049 N
  EXPECT_EQ(core_accelerations(m, st, {}).phase, ContactPhase::flight);
  st.s.body_pos_m = st.s.foot_pos_m + Vec3{0.0, 0.0, 0.1 + 5e-5};  // 0.025 N < 0.049 N: stays
  EXPECT_EQ(core_accelerations(m, st, {}).phase, ContactPhase::stance);
}

// Eq. (1) on the leg's internal oscillation is the map x' = x + h v + ½h²a, v' = v + h a
// with a = −ω²x: its determinant is 1 + ½(ωh)², so the oscillation's energy grows by that
// factor every sample (semi-implicit Euler's determinant is 1: bounded). Checked against
// the closed form over 0.2 s of free flight.
double oscillation_energy_growth(const char* integrator) {
  Scenario sc = slope30();
  set_param(sc, "slope_deg", "0");
  set_param(sc, "drop_height_m", "50");
  set_param(sc, "tilt_deg", "0");
  set_param(sc, "leg_stretch_m", "0.001");
  set_param(sc, "integrator", integrator);
  const CoreModel m = make_core_model(sc);
  CoreState st = make_core_state(m, sc);
  const double mu = reduced_mass_kg(m.hopper);
  auto osc = [&](const HopperState& s) {
    const Vec3 d = s.body_pos_m - s.foot_pos_m;
    const double rel_v = (s.body_vel_m_s - s.foot_vel_m_s).dot(d / d.norm());
    const double x = d.norm() - m.hopper.rest_length_m;
    return 0.5 * mu * rel_v * rel_v + 0.5 * m.hopper.spring_k_N_per_m * x * x;
  };
  const double e0 = osc(st.s);
  for (int i = 0; i < 40000; ++i) core_step(m, st, {});
  return osc(st.s) / e0;
}

TEST(CoreModel, EquationOneGrowsTheLegOscillationEnergyAsItsDeterminant) {
  const HopperDef h;
  const double w = std::sqrt(h.spring_k_N_per_m * (h.body_mass_kg + h.foot_mass_kg) / (h.body_mass_kg * h.foot_mass_kg));
  const double wh = w * 5e-6;
  const double predicted = std::pow(1.0 + 0.5 * wh * wh, 40000);  // 1.054
  // The instantaneous energy also oscillates by O(ωh) within a period; 1e-3 covers it.
  EXPECT_NEAR(oscillation_energy_growth("paper_eq1"), predicted, 1e-3);
  EXPECT_NEAR(oscillation_energy_growth("semi_implicit_euler"), 1.0, 2e-3);
}

TEST(CoreModel, InitialStateIsSpecSectionFour) {
  Scenario sc = slope30();
  set_param(sc, "tilt_deg", "0.006");
  const HopperState s = initial_state(sc);
  EXPECT_DOUBLE_EQ(z_of(s.foot_pos_m) - x_of(s.foot_pos_m) * std::tan(deg_to_rad(30.0)), 0.60);
  EXPECT_NEAR((s.body_pos_m - s.foot_pos_m).norm(), 0.10, 1e-15);
  EXPECT_NEAR(rad_to_deg(leg_angle_rad(s)), 0.006, 1e-12);
  EXPECT_GT(x_of(s.body_pos_m), x_of(s.foot_pos_m));  // "against the slope": body uphill
}

TEST(CoreModel, RestitutionOtherThanZeroIsRejected) {
  Scenario sc = slope30();
  set_param(sc, "restitution", "0.5");
  EXPECT_THROW(make_core_model(sc), ParamError);
}

TEST(CoreModel, SemiImplicitEulerIsSelectable) {
  Scenario sc = slope30();
  set_param(sc, "integrator", "semi_implicit_euler");
  const CoreModel m = make_core_model(sc);
  CoreState st = make_core_state(m, sc);
  core_step(m, st, {});
  EXPECT_DOUBLE_EQ(z_of(st.s.body_pos_m), z_of(initial_state(sc).body_pos_m) - 9.81 * 5e-6 * 5e-6);
}

}  // namespace
}  // namespace hopslope

// The conformance suite (SPEC §7) on the MuJoCo adapter, with MuJoCo's tolerances.
// Measured values (this suite, default settings, 2.2.2) are given beside each; see
// ENGINE.md for how they were measured.
#include "conformance.hpp"

namespace {

hopslope::testing::ConformanceTolerances mujoco_tolerances() {
  hopslope::testing::ConformanceTolerances t;
  // MuJoCo's "Euler" is semi-implicit (v += a dt, then q += v_new dt): in uniform gravity
  // it runs ahead of the exact parabola by g*dt*T/2 = 4.9e-6 m after T = 0.2 s (measured
  // 4.905e-6). Not an adapter error; RK4 (mujoco.integrator = 1) would remove it.
  t.flight_com_m = 6e-6;
  // Measured 1.7e-6 relative: the default 1e-3 stands.
  t.spring_omega_rel = 1e-3;
  // Semi-implicit Euler loses m*g^2*dt*T/2 of energy in gravity (4.9e-6 * m g relative to
  // m g z0, i.e. ~5e-6 at z0 ~ 1 m; measured 4.5e-6 with a small leg oscillation), plus a
  // bounded O(omega*dt) oscillation of the spring energy. 5e-5 covers a drop height down
  // to ~0.1 m. Loosened from the default 1e-6 for the integrator, not for the contact.
  // The suite stretches the leg 1 cm: semi-implicit Euler's energy then also swings by
  // ±(ω·dt/2)·E_osc about its conserved modified energy (bounded), 9.3e-5 of the suite's
  // scale, the same as ODE and Bullet measure (1.149e-4 in all three). 2e-4 covers it.
  t.flight_energy_rel = 2e-4;
  // Measured +2.6e-6 s (within one sample: contact is found at the start of the sample in
  // which the foot first penetrates, and reported at its end). Default 2e-5 stands.
  t.touchdown_time_s = 2e-5;
  // Measured +1.8e-4 relative flat-ground stance. Default.
  t.stance_duration_rel = 0.02;
  // Measured +1.2e-6 relative, in stance every sample (the 0.3 um impedance skin, ENGINE.md
  // "Sliding contact"; without it the foot hops and the check fails). Default 1 % stands.
  t.slide_accel_rel = 0.01;
  // Measured 6.6e-7 m over 0.1 s: regularised friction creeps by (1-d)/d * g sin(phi)/b,
  // and the resting foot sits 0.2 um deep in the skin at d ~ 0.97 (3.3e-8 m at d = 0.99).
  // Default 1e-6 stands.
  t.hold_slip_m = 1e-6;
  // Semi-implicit Euler vs paper eq. (1): g*dt*t/2 = 8.5e-6 m at the first touchdown
  // (t = 0.348 s); measured 8.54e-6 m. Loosened from 1e-6 for the integrator only.
  t.pre_touchdown_vs_core_m = 1e-5;
  // MuJoCo's Euler is core's semi_implicit_euler: against that, the 1e-6 m.
  t.integrator = "semi_implicit_euler";
  return t;
}

}  // namespace

namespace hopslope::testing {
INSTANTIATE_TEST_SUITE_P(MuJoCo, Conformance, ::testing::Values(ConformanceCase{"mujoco", mujoco_tolerances()}),
                         CaseName);
}  // namespace hopslope::testing

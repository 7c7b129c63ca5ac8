// The SPEC §7 conformance suite against the Bullet adapter, with Bullet's tolerances.
// Where a tolerance differs from the suite's default, the reason is beside it and in
// engines/bullet/ENGINE.md ("Conformance"). The one cause is Bullet's integrator:
// btDiscreteDynamicsWorld integrates semi-implicit Euler (v += a·dt, then x += v_new·dt),
// not the paper's eq. (1). Under constant gravity it runs ahead of the exact parabola by
// g·dt·t/2 and loses m·g²·dt·t/2 of mechanical energy, both exactly linear in t. Before
// the first touchdown the adapter is bitwise identical to core with
// integrator=semi_implicit_euler (ENGINE.md), so these are Bullet's, not the adapter's.
#include "conformance.hpp"

namespace {

hopslope::testing::ConformanceTolerances bullet_tolerances() {
  hopslope::testing::ConformanceTolerances t;
  // Semi-implicit Euler: |com − parabola| = g·dt·t/2 = 4.905e-6 m at t = 0.2 s (measured
  // 4.90500e-6). Default 1e-9 is what an exact integrator reaches; 1e-5 = 2x the analytic value.
  t.flight_com_m = 1e-5;
  // Semi-implicit Euler with the spring force held over the step: the measured energy
  // swings by ω·dt/2 of the oscillation's energy (ω·dt = 1.62e-3, E_osc = 0.025 J for the
  // suite's 1 cm stretch: 2.03e-5 J) plus the m·g²·dt·t/2 = 4.8e-6 J lost to gravity over
  // 0.2 s: 2.51e-5 J of the suite's 0.2175 J scale = 1.155e-4 (measured 1.1486e-4).
  // 2e-4 ≈ 1.7x that. Bullet's integrator, not an adapter setting.
  t.flight_energy_rel = 2e-4;
  // The rest keep the suite's defaults; measured (scratch build of the suite):
  // spring frequency 1.10e-7 (≈ (ω·dt)²/24); touchdown −2.44e-6 s (half a sample early:
  // the speculative contact stops the foot exactly at the surface, and the integrator
  // leads by g·dt·t/2); stance duration 1.80e-4; hold slip 0 m; slide accel 2.0e-13. The
  // contact is rigid and non-penetrating, its normal and friction impulses are solved
  // exactly (one isolated contact per sphere), and Coulomb's mu = foot mu × ground 1.
  t.spring_omega_rel = 1e-3;
  t.touchdown_time_s = 2e-5;
  t.stance_duration_rel = 0.02;
  t.slide_accel_rel = 0.01;
  t.hold_slip_m = 1e-6;
  // Before the first touchdown both engines are in free flight; Bullet leads core's exact
  // eq. (1) by g·dt·t/2 = 8.54e-6 m at t = 0.348 s (measured 8.536e-6; against core with
  // integrator=semi_implicit_euler the difference is exactly 0). 1.5e-5 = that plus ~75 %,
  // not a loosening of anything the adapter controls.
  t.pre_touchdown_vs_core_m = 1.5e-5;
  // Bullet's step is core's semi_implicit_euler: against that, the 1e-6 m.
  t.integrator = "semi_implicit_euler";
  // save()/restore() copies the contact manifolds too: the repeat is bitwise.
  t.restore_repeat_m = 0.0;
  return t;
}

}  // namespace

namespace hopslope::testing {
INSTANTIATE_TEST_SUITE_P(Bullet, Conformance, ::testing::Values(ConformanceCase{"bullet", bullet_tolerances()}),
                         CaseName);
}  // namespace hopslope::testing

// The SPEC §7 conformance suite against the ODE adapter, with ODE's tolerances.
// Where a tolerance differs from the suite's default, the reason is beside it and in
// engines/ode/ENGINE.md ("Conformance"). The common cause is ODE's integrator: it is
// semi-implicit Euler (v += a·dt, then x += v_new·dt), not the paper's eq. (1), so under
// constant gravity it runs ahead of the exact parabola by g·dt·t/2 and loses
// m·g²·dt·t/2 of energy, both exactly linear in t. These are ODE's, not the adapter's.
#include "conformance.hpp"

namespace {

hopslope::testing::ConformanceTolerances ode_tolerances() {
  hopslope::testing::ConformanceTolerances t;
  // Semi-implicit Euler: |com − parabola| = g·dt·t/2 = 4.9e-6 m at t = 0.2 s (measured
  // 4.905e-6). Default 1e-9 is what an exact integrator reaches; 1e-5 = 2x the analytic value.
  t.flight_com_m = 1e-5;
  // Energy lost to semi-implicit Euler in gravity: m·g²·dt·t/2 = 4.8e-6 J over 0.2 s, i.e.
  // 7.1e-6 of slope30's 0.68 J (2.3e-6 measured from a 2 m drop). 2e-5 ≈ 3x the larger.
  t.flight_energy_rel = 2e-5;
  // The rest keep the suite's defaults (measured in ENGINE.md): spring frequency error
  // ~(ω·dt)²/24 ≈ 1e-7; touchdown within one or two samples; the stance is an exact
  // LCP with a rigid contact; sliding and holding are exact Coulomb (dContactApprox1).
  t.spring_omega_rel = 1e-3;
  t.touchdown_time_s = 2e-5;
  t.stance_duration_rel = 0.02;
  t.slide_accel_rel = 0.01;
  t.hold_slip_m = 1e-6;
  // Before the first touchdown both engines are in free flight; ODE leads core's exact
  // eq. (1) by g·dt·t/2 = 8.54e-6 m at t = 0.348 s (measured 8.536e-6). 1.5e-5 = that
  // plus ~75 %, not a loosening of anything the adapter controls.
  t.pre_touchdown_vs_core_m = 1.5e-5;
  return t;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Ode, Conformance,
                         ::testing::Values(hopslope::testing::ConformanceCase{"ode", ode_tolerances()}),
                         hopslope::testing::CaseName);

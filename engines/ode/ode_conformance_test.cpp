// The SPEC §7 conformance suite against the ODE adapter, with ODE's tolerances.
// Where a tolerance differs from the suite's default, the reason is beside it and in
// engines/ode/ENGINE.md ("Conformance"). The common cause is ODE's integrator: it is
// semi-implicit Euler (v += a·dt, then x += v_new·dt), not the paper's eq. (1), so under
// constant gravity it runs ahead of the exact parabola by g·dt·t/2 and loses
// m·g²·dt·t/2 of energy (both exactly linear in t), and its energy on an oscillation
// swings by ±(ω·dt/2) of that oscillation's energy. These are ODE's, not the adapter's.
#include "conformance.hpp"

namespace hopslope::testing {
namespace {

ConformanceTolerances ode_tolerances() {
  ConformanceTolerances t;
  // Semi-implicit Euler: |com − parabola| = g·dt·t/2 = 4.9e-6 m at t = 0.2 s (measured
  // 4.905e-6). Default 1e-9 is what an exact integrator reaches; 1e-5 = 2x the analytic value.
  t.flight_com_m = 1e-5;
  // Semi-implicit Euler does not conserve energy exactly: (a) in gravity it loses
  // m·g²·dt·t/2 = 4.8e-6 J over 0.2 s; (b) on the leg oscillation (the suite stretches the
  // leg 1 cm, E_osc = 0.025 J) the true energy swings by ±(ω·dt/2)·E_osc = 2.0e-5 J about
  // the conserved modified energy (bounded, no growth). Over the suite's scale of
  // 0.217 J that is 2.2e-5 + 9.3e-5 = 1.15e-4 (measured 1.149e-4). 2e-4 = that plus ~75 %.
  t.flight_energy_rel = 2e-4;
  // The rest keep the suite's defaults; measured: spring frequency 1.1e-7 rel; touchdown
  // +2.6e-6 s; stance duration 7.0e-5 rel (the contact is an exact LCP, no softness);
  // sliding 2.2e-13 rel and holding 2.4e-13 m (exact Coulomb with dContactApprox1).
  t.spring_omega_rel = 1e-3;
  t.touchdown_time_s = 2e-5;
  t.stance_duration_rel = 0.02;
  t.slide_accel_rel = 0.01;
  t.hold_slip_m = 1e-6;
  // Before the first touchdown both engines are in free flight; ODE leads core's exact
  // eq. (1) by g·dt·t/2 = 8.54e-6 m at t = 0.348 s (measured 8.536e-6). 1.5e-5 = that
  // plus ~75 %, not a loosening of anything the adapter controls.
  t.pre_touchdown_vs_core_m = 1.5e-5;
  // ODE's step is core's semi_implicit_euler: against that, the 1e-6 m.
  t.integrator = "semi_implicit_euler";
  // Bitwise: the snapshot holds the full 3-D body state and the QuickStep seed, and
  // nothing else carries over between ODE steps (ode_engine.cpp, save()).
  t.restore_repeat_m = 0.0;
  return t;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Ode, Conformance, ::testing::Values(ConformanceCase{"ode", ode_tolerances()}), CaseName);

}  // namespace hopslope::testing

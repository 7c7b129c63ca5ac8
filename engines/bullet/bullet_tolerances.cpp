// The tolerances this adapter declares for the conformance suite (docs/definition.md §7),
// held by the ctest tests and by `hopslope conformance --engine bullet` alike.
// Bullet integrates semi-implicit Euler, so the integrator's analytic tolerances come from
// semi_implicit_euler_tolerances() (conformance_tolerances.hpp); before the first touchdown the
// adapter is bitwise identical to core with integrator=semi_implicit_euler. Measured
// values are in engines/bullet/ENGINE.md ("Conformance") and docs/results.md.
#include "hopslope/conformance_tolerances.hpp"

namespace hopslope {

ConformanceTolerances bullet_conformance_tolerances() {
  ConformanceTolerances t = semi_implicit_euler_tolerances();
  // The rest keep the suite's defaults; measured: spring frequency 1.10e-7 (≈ (ω·dt)²/24);
  // touchdown −2.44e-6 s (half a sample early: the speculative contact stops the foot
  // exactly at the surface, and the integrator leads by g·dt·t/2); stance duration
  // 1.80e-4; hold slip 0 m; slide accel 2.0e-13. The contact is rigid and non-penetrating,
  // its normal and friction impulses are solved exactly (one isolated contact per sphere),
  // and Coulomb's mu = foot mu × ground 1.
  // save()/restore() copies the contact manifolds too: the repeat is bitwise.
  t.restore_repeat_m = 0.0;
  // Landing inside the cone: the defaults (1e-9 m, rounding) stand; measured 0 and 0. The
  // speculative contact stops the foot within its touchdown sample, and the arrival friction
  // cap (bullet_solver.hpp) makes it stop where its path meets the slope, whatever mu.
  t.landing_stop_m = 1e-9;
  t.landing_mu_shift_m = 1e-9;
  // In space. Sticking in 16 directions at 0.8 mu N: measured 9.5e-23 m (default 1e-6 stands;
  // the two friction rows are each bounded by mu N, a box around the cone, so inside the
  // cone they always hold).
  // Sliding: Bullet's first friction direction is the slip of the step's velocity (forces
  // and gravity already added), the second across it has nothing to remove, so the friction
  // is -mu N v_hat at the end-of-sample velocity: Coulomb's, half a sample's turn of v_hat
  // after the check's mid-sample reference, g sin(phi) dt / (2 |v|) <= 0.0018 deg at 0.4 m/s
  // (measured 0.0014 deg at 90 deg, the same with friction_directions 1); the deceleration
  // by mu g cos(phi) times that over g (sin phi - mu cos phi): 3.3e-5 (measured 1.3e-5).
  t.slide_direction_deg = 0.002;
  t.slide_decel_rel = 5e-5;
  return t;
}

}  // namespace hopslope

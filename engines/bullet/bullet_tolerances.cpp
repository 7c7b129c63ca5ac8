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
  return t;
}

}  // namespace hopslope

// The SPEC §7 conformance suite against the Bullet adapter, with Bullet's tolerances.
// Bullet integrates semi-implicit Euler, so the integrator's analytic tolerances come from
// semi_implicit_euler_tolerances() (conformance.hpp); before the first touchdown the
// adapter is bitwise identical to core with integrator=semi_implicit_euler. Measured
// values are in engines/bullet/ENGINE.md ("Conformance") and docs/results.md.
#include "conformance.hpp"

namespace hopslope::testing {
namespace {

ConformanceTolerances bullet_tolerances() {
  ConformanceTolerances t = semi_implicit_euler_tolerances();
  // The rest keep the suite's defaults; measured: spring frequency 1.10e-7 (≈ (ω·dt)²/24);
  // touchdown −2.44e-6 s (half a sample early: the speculative contact stops the foot
  // exactly at the surface, and the integrator leads by g·dt·t/2); stance duration
  // 1.80e-4; hold slip 0 m; slide accel 2.0e-13. The contact is rigid and non-penetrating,
  // its normal and friction impulses are solved exactly (one isolated contact per sphere),
  // and Coulomb's mu = foot mu × ground 1.
  // save()/restore() copies the contact manifolds too: the repeat is bitwise.
  t.restore_repeat_m = 0.0;
  return t;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Bullet, Conformance, ::testing::Values(ConformanceCase{"bullet", bullet_tolerances()}),
                         CaseName);

}  // namespace hopslope::testing

// The SPEC §7 conformance suite against the ODE adapter, with ODE's tolerances.
// ODE integrates semi-implicit Euler, so the integrator's analytic tolerances come from
// semi_implicit_euler_tolerances() (conformance.hpp). Measured values are in
// engines/ode/ENGINE.md ("Conformance") and docs/results.md.
#include "conformance.hpp"

namespace hopslope::testing {
namespace {

ConformanceTolerances ode_tolerances() {
  ConformanceTolerances t = semi_implicit_euler_tolerances();
  // The rest keep the suite's defaults; measured: spring frequency 1.1e-7 rel; touchdown
  // +2.6e-6 s; stance duration 7.0e-5 rel (the contact is an exact LCP, no softness);
  // sliding 2.2e-13 rel and holding 2.4e-13 m (exact Coulomb with dContactApprox1).
  // Bitwise: the snapshot holds the full 3-D body state and the QuickStep seed, and
  // nothing else carries over between ODE steps (ode_engine.cpp, save()).
  t.restore_repeat_m = 0.0;
  return t;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Ode, Conformance, ::testing::Values(ConformanceCase{"ode", ode_tolerances()}), CaseName);

}  // namespace hopslope::testing

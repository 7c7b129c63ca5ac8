// The tolerances this adapter declares for the conformance suite (docs/definition.md §7),
// held by the ctest tests and by `hopslope conformance --engine ode` alike.
// ODE integrates semi-implicit Euler, so the integrator's analytic tolerances come from
// semi_implicit_euler_tolerances() (conformance_tolerances.hpp). Measured values are in
// engines/ode/ENGINE.md ("Conformance") and docs/results.md.
#include "hopslope/conformance_tolerances.hpp"

namespace hopslope {

ConformanceTolerances ode_conformance_tolerances() {
  ConformanceTolerances t = semi_implicit_euler_tolerances();
  // The rest keep the suite's defaults; measured: spring frequency 1.1e-7 rel; touchdown
  // +2.6e-6 s; stance duration 7.0e-5 rel (the contact is an exact LCP, no softness);
  // sliding 2.2e-13 rel and holding 2.4e-13 m (exact Coulomb with dContactApprox1).
  // Landing inside the cone: the defaults (1e-9 m) stand; measured 1.2e-13 m of motion after
  // the touchdown sample (the contact's CFM creep) and 0 between mu = 0.6 and 0.8 (the LCP
  // stops the foot in the sample after it crossed the surface, with an impulse inside the cone).
  // Bitwise: the snapshot holds the full 3-D body state and the QuickStep seed, and
  // nothing else carries over between ODE steps (ode_engine.cpp, save()).
  t.restore_repeat_m = 0.0;
  return t;
}

}  // namespace hopslope

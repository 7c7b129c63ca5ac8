// The tolerances this adapter declares for the conformance suite (docs/definition.md §7),
// held by the ctest tests and by `hopslope conformance --engine siconos` alike. Siconos
// integrates with Moreau-Jean theta = 0.5, which for the constant forces of a sample is the
// paper's eq. (1): the suite's defaults (the eq. (1) tolerances) apply. Measured values
// are in engines/siconos/ENGINE.md ("Conformance").
#include "hopslope/conformance_tolerances.hpp"

namespace hopslope {

ConformanceTolerances siconos_conformance_tolerances() {
  ConformanceTolerances t;
  // Not bitwise, by Siconos' clock: a step's h is Simulation::timeStep() = t(k+1) - t(k), the
  // difference of two times each rounded to a double from Siconos' GMP clock (t(k) = t0 +
  // k h), so it departs from dt by up to ulp(t)/dt (1.1e-11 relative at t = 0.3 s). The
  // restore rebuilds the simulation from the saved state (q, v, impulses), whose clock starts
  // at 0 again: the same samples then run with other roundings of h. The positions still sum
  // to the exact time (the steps telescope), and two instances are bitwise equal
  // (DeterministicAcrossInstances, 0). Measured 2.5e-16 m (body) and 1.0e-23 m (foot) after
  // 5000 samples: ~|v| x 5000 dt x 1e-11. Bound: 1e-12 m (ENGINE.md, "save and restore").
  t.restore_repeat_m = 1e-12;
  return t;
}

}  // namespace hopslope

// The tolerances this adapter declares for the conformance suite (docs/definition.md §7),
// held by the ctest tests and by `hopslope conformance --engine siconos` alike. Siconos
// integrates with Moreau-Jean theta = 0.5, which for the constant forces of a sample is the
// paper's eq. (1): the suite's defaults (the eq. (1) tolerances) apply. Measured values
// are in engines/siconos/ENGINE.md ("Conformance").
#include "hopslope/conformance_tolerances.hpp"

namespace hopslope {

ConformanceTolerances siconos_conformance_tolerances() {
  ConformanceTolerances t;
  // Eq. (1) grows the leg oscillation's energy by ½(ωΔt)² per sample (its map's determinant,
  // 1 + ½(ωΔt)², with the spring force held over the sample): 5.4 % of the suite's 0.025 J
  // oscillation in 0.2 s = 0.63 % of the energy scale. Core, on the same scheme, declares
  // 7e-3 for the same reason (core_tolerances.cpp). Measured 6.25e-3.
  t.flight_energy_rel = 7e-3;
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

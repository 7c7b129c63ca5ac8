// The tolerances this adapter declares for the conformance suite (docs/definition.md §7),
// held by the ctest tests and by `hopslope conformance --engine siconos` alike. Siconos
// integrates with Moreau-Jean theta = 0.5, which for the constant forces of a sample is the
// paper's eq. (1): the suite's defaults (the eq. (1) tolerances) apply, but for the four
// below, each with its reason. Measured values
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
  // In space (the 3-D scene: FrictionContact(3), NSGS to 1e-12) the free flight and the cone
  // hold keep the suite's defaults (measured 6.3e-15 m and 1.1e-22 m). Sliding: the
  // friction-contact problem is solved at the step's end velocity (Moreau-Jean's impulse
  // makes the friction -mu N v_hat of v+), half a sample's turn of v_hat after the check's
  // mid-sample reference: gravity across the slip turns it by at most
  // g sin(phi) dt / (2 |v|) = 3.07e-5 rad = 0.0018 deg at the 0.4 m/s the check accepts
  // (measured 0.0014 deg at 90 deg, as core's and Bullet's, whose friction lags or leads by
  // the same half sample). The deceleration differs by mu g cos(phi) times that angle, over
  // the smallest |a| = g (sin phi - mu cos phi): 3.3e-5 (measured 1.3e-5, at 60 deg). The
  // friction's magnitude is mu N to 9e-10 rel (the cone is circular and solved exactly).
  // Core and Bullet declare the same bounds for the same reason.
  t.slide_direction_deg = 0.002;
  t.slide_decel_rel = 5e-5;
  return t;
}

}  // namespace hopslope

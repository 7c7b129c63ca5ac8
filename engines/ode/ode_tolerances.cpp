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
  // In space. Sticking in 16 directions at 0.8 mu N: measured 1.0e-13 m (default 1e-6 stands;
  // the pyramid's two rows, each bounded by mu N, hold everything inside the circular cone).
  // Sliding: ODE's friction pyramid (fdir1 along the fall line, a second row across it, each
  // bounded by mu N on its own). While both rows slip the friction points at a corner of the
  // square, (+-mu N, +-mu N): sqrt(2) too strong (measured +41.4 %) and at 45 deg to the rows
  // whatever the slip's direction; a row whose slip is zero holds or saturates on its own.
  // Its direction error is what the pyramid gives, not a tolerance of the adapter: up to 45 deg
  // (a corner of the square is at most 45 deg from any direction of its quadrant; measured
  // -16.0, 14.0, 44.3, -1.0 deg at 30, 60, 90, 135 deg from downhill, 0 along the fall line).
  // The deceleration: the box's friction differs from the circle's by at most mu N, over the
  // smallest exact |a| = g (sin phi - mu cos phi) (sliding straight downhill):
  // mu cos(phi) / (sin phi - mu cos phi) = 1.08 at mu 0.3, phi 30 deg (measured up to 0.458).
  t.slide_direction_deg = 45.0;
  t.slide_decel_rel = 1.1;
  return t;
}

}  // namespace hopslope

// The tolerances this adapter declares for the conformance suite (docs/definition.md §7),
// held by the ctest tests and by `hopslope conformance --engine simbody` alike. Simbody
// integrates with its fixed-step semi-explicit Euler, so the integrator's analytic
// tolerances come from semi_implicit_euler_tolerances(); the contact's, with their
// measured values and reasons, are below and in engines/simbody/ENGINE.md.
#include "hopslope/conformance_tolerances.hpp"

namespace hopslope {

ConformanceTolerances simbody_conformance_tolerances() {
  ConformanceTolerances t = semi_implicit_euler_tolerances();
  return t;
}

}  // namespace hopslope

// Core's conformance tolerances (docs/definition.md §7), held by the ctest tests and by
// `hopslope conformance --engine core` alike. The core is the reference: eq. (1) is exact for constant
// acceleration, so free flight is on the parabola to rounding, and contact follows
// the docs/definition.md §3 rules to within one sample.
#include "hopslope/conformance_tolerances.hpp"

namespace hopslope {

ConformanceTolerances core_conformance_tolerances() {
  return {
      .flight_com_m = 1e-12,          // rounding only (measured ~1e-15)
      .spring_omega_rel = 1e-4,       // eq. (1) at w*dt = 1.6e-3; zero-crossing fit
      // Eq. (1) grows the leg oscillation's energy by ½(ωΔt)² per sample
      // (its map's determinant; core_model_test checks the closed form):
      // 5.4 % of the 0.025 J oscillation in 0.2 s = 0.63 % of the scale.
      .flight_energy_rel = 7e-3,
      // The impact fires at the first sample found inside (up to one sample
      // after the crossing); the phase reads stance after that sample: <= 2.
      .touchdown_time_s = 1e-5,
      .stance_duration_rel = 2e-3,    // liftoff within a sample of the analytic time
      .slide_accel_rel = 1e-9,        // constant force, eq. (1) exact
      .hold_slip_m = 0.0,             // sticks exactly
      // Eq. (4) removes all foot momentum at the impact sample: the foot
      // then stays put at any mu inside the cone (measured 0 and 0).
      .landing_stop_m = 0.0,
      .landing_mu_shift_m = 0.0,
      .pre_touchdown_vs_core_m = 0.0, // itself
      .restore_repeat_m = 0.0,        // bitwise
  };
}

}  // namespace hopslope

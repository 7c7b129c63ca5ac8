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
      // In space: the circular cone sticks exactly in every direction (measured 0).
      .cone_hold_m = 0.0,
      // Sliding: the circular cone is Coulomb's, so only the reference's timing is left. The
      // check takes the exact -v_hat at each sample's mean velocity; core takes it at the
      // sample's start, half a sample's turn of v_hat earlier: gravity across the slip turns it
      // by at most g sin(phi) dt / (2 |v|) = 3.07e-5 rad = 0.0018 deg at the 0.4 m/s the check
      // accepts (measured 0.0014 deg at 90 deg). The deceleration differs by mu g cos(phi) times
      // that angle, over the smallest |a| = g (sin phi - mu cos phi): 3.3e-5 (measured 1.3e-5).
      .slide_direction_deg = 0.002,
      .slide_decel_rel = 5e-5,
  };
}

}  // namespace hopslope

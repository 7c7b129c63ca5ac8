// The tolerances this adapter declares for the conformance suite (docs/definition.md §7),
// held by the ctest tests and by `hopslope conformance --engine mujoco` alike.
// MuJoCo's "Euler" is semi-implicit (v += a dt, then q += v_new dt), so the integrator's
// analytic tolerances come from semi_implicit_euler_tolerances() (conformance_tolerances.hpp); RK4
// (mujoco.integrator = 1) would remove them. Measured values (this suite, default
// settings, 2.2.2) are beside each; ENGINE.md says how they were measured.
#include "hopslope/conformance_tolerances.hpp"

namespace hopslope {

ConformanceTolerances mujoco_conformance_tolerances() {
  ConformanceTolerances t = semi_implicit_euler_tolerances();
  // The rest keep the suite's defaults. Measured: spring ω 1.1e-7 rel; touchdown +2.6e-6 s
  // (within one sample: contact is found at the start of the sample in which the foot first
  // penetrates, and reported at its end); flat-ground stance +1.8e-4 rel; sliding +1.2e-6
  // rel, in stance every sample (the 0.3 µm impedance skin, ENGINE.md "Sliding contact";
  // without it the foot hops and the check fails).
  // Hold slip: measured 6.6e-7 m over 0.1 s, two thirds of the default 1e-6 — regularised
  // friction creeps by (1-d)/d · g sin φ / b, and the resting foot sits 0.2 µm deep in the
  // skin at d ≈ 0.97 (3.3e-8 m at d = 0.99). The default stands.
  // Landing inside the cone: the soft contact builds its force over a few samples (solref
  // time constant 4·dt, overdamped), so the foot still moves measured 1.24e-6 m along the slope
  // after its touchdown sample: half a sample of its tangential speed at impact (falling 5 cm,
  // |v_t| dt = 0.495 m/s × 5 µs = 2.48e-6 m). The tolerance is that one sample's travel:
  // a foot that slid would move that far every sample. The rest point does not depend on mu
  // (measured 0 between mu = 0.6 and 0.8): the default stands.
  t.landing_stop_m = 2.5e-6;
  // save()/restore() restores qpos, qvel, time and qacc_warmstart: bitwise.
  t.restore_repeat_m = 0.0;
  // In space, with the default elliptic cone (circular for isotropic mu). Sticking in 16
  // directions at 0.8 mu N: measured 3.0e-7 m over 0.02 s, the regularised friction's creep
  // (as for the hold slip above): the default 1e-6 stands. With the pyramidal cone
  // (mujoco.elliptic_cone = 0) the foot does NOT hold everywhere: MuJoCo's pyramid has its
  // edges on the circle, so between them it holds only cos(45 deg) = 0.71 mu N, and at
  // 0.8 mu N the foot slid 0.88 mm (docs/engines.md).
  // Sliding: the direction is Coulomb's to the soft contact's regularisation: measured up to
  // 0.0042 deg (at 90 deg; half a sample's turn of v_hat is 0.0014 deg), and the deceleration
  // within 1.8e-3 rel (at 0 deg: the friction 0.16 % below mu N, the regularised friction
  // slightly inside the cone while it slips). Tolerances: those measured values with 2.4x and
  // 2.8x margin, for the soft contact's dependence on the set-up.
  t.slide_direction_deg = 0.01;
  t.slide_decel_rel = 5e-3;
  return t;
}

}  // namespace hopslope

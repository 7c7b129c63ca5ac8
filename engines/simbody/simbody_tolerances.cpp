// The tolerances this adapter declares for the conformance suite (docs/definition.md §7),
// held by the ctest tests and by `hopslope conformance --engine simbody` alike. Simbody
// steps with its fixed-step semi-explicit Euler, so the integrator's analytic tolerances
// come from semi_implicit_euler_tolerances(). The others are the compliant contact's: its
// friction is Hollars' Stribeck law, continuous in the slip speed v with transition
// velocity vt (default 1e-3 m/s), so a held foot creeps; and its impact is a Hunt-Crossley
// force that builds up over a finite contact time, so a landing foot slides before it
// holds. Each value below gives its measured value (defaults) and its reason; the tables
// are in engines/simbody/ENGINE.md ("Conformance").
#include "hopslope/conformance_tolerances.hpp"

namespace hopslope {

ConformanceTolerances simbody_conformance_tolerances() {
  ConformanceTolerances t = semi_implicit_euler_tolerances();
  // Measured and kept at the defaults: flight 4.905e-6 m (= g dt t/2), spring 1.1e-7 rel,
  // energy 1.15e-4 rel, touchdown +2.6e-6 s, stance 3.5e-3 rel, Coulomb slide -5.0e-5 rel,
  // pre-touchdown vs core (same integrator) 2.7e-13 m, vs eq. (1) 8.54e-6 m; restore bitwise.
  //
  // Holding at mu = 0.7 (mu_static = mu_kinetic): below vt the friction is mu N v/vt, so the
  // foot creeps at v = vt tan(phi)/mu = 8.25e-4 m/s, 8.25e-5 m in the check's 0.1 s (the
  // analytic value, +21 %). Measured -6.9e-5 m.
  t.hold_slip_m = 1e-4;
  // Sticking in space at 0.8 mu N: the same creep at v = 0.8 vt, 1.6e-5 m in 0.02 s
  // (analytic, +25 %). Measured 1.36e-5 m.
  t.cone_hold_m = 2e-5;
  // Landing inside the cone (mu 0.6 and 0.8, the foot dropped onto the slope): the
  // Hunt-Crossley force rises from 0 over the first millisecond of contact, and until the
  // normal force has taken the impact the friction (mu times that force) cannot stop the
  // tangential motion; then the foot creeps as above. Not analytic: measured 9.87e-5 m of
  // motion after the touchdown sample and a rest point 3.38e-5 m further at mu 0.8 than at
  // 0.6 (the larger friction stops it sooner); the bounds are those plus 50 %.
  t.landing_stop_m = 1.5e-4;
  t.landing_mu_shift_m = 5e-5;
  // Sliding in space: the friction is along the slip velocity of the step's start, and
  // gravity turns the slip within the step by g sin(phi) sin(theta) dt / v: on average half
  // of that, 1.405e-3 deg at theta = 90 deg, v = 0.5 m/s (analytic). Measured 1.42e-3 deg at
  // 90 deg (the slip slows from 0.5 m/s over the 2 ms). The deceleration: measured at most
  // 1.28e-5 rel (at 60 deg), the same lag; bound 5e-5.
  t.slide_direction_deg = 2e-3;
  t.slide_decel_rel = 5e-5;
  return t;
}

}  // namespace hopslope

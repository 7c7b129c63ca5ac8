#pragma once
// The tolerances an engine declares for the conformance suite (docs/definition.md §7;
// conformance/include/hopslope/conformance.hpp runs it). Every adapter returns its own
// from <name>_conformance_tolerances() (a plugin: in its EngineInfo), so that the ctest
// tests and `hopslope conformance` hold it to the same numbers.
//
// Every tolerance is absolute in the unit named by its field, or relative where it says
// "_rel". Write down, beside each value, why the engine needs it.

namespace hopslope {

struct ConformanceTolerances {
  // Free flight (no contact): centre of mass against the exact parabola over 0.2 s.
  double flight_com_m = 1e-9;
  // Internal spring oscillation frequency vs omega = sqrt(k (m_b+m_f)/(m_b m_f)).
  double spring_omega_rel = 1e-3;
  // Free-flight mechanical energy drift, relative, over 0.2 s.
  double flight_energy_rel = 1e-6;
  // Flat ground (phi = 0) drop: first touchdown time against sqrt(2 (h - rho)/g).
  double touchdown_time_s = 2e-5;
  // Flat ground: body stance duration (touchdown to liftoff) against the analytic value.
  double stance_duration_rel = 0.02;
  // Foot alone on the slope, mu below tan(phi): sliding acceleration g (sin phi - mu cos phi).
  double slide_accel_rel = 0.01;
  // Foot alone on the slope, mu above tan(phi): slip over 0.1 s of holding.
  double hold_slip_m = 1e-6;
  // The foot alone lands on the slope inside the friction cone (mu = 0.6 and 0.8 > tan 30°):
  // the distance it moves along the slope after its touchdown sample (the first in stance),
  double landing_stop_m = 1e-9;
  // and how far its rest point at mu = 0.8 is from the one at mu = 0.6 (it must not depend
  // on mu inside the cone).
  double landing_mu_shift_m = 1e-9;
  // slope30: every engine matches core before the first touchdown.
  double pre_touchdown_vs_core_m = 1e-6;
  // slope30: the same, against core run with the integrator this engine uses (below),
  // so that only the rebuilt scene and the contact detection are compared: the 1e-6 m target.
  // (The integrator is the engine's declared EngineCapabilities::integrator.)
  double pre_touchdown_same_integrator_m = 1e-6;
  // save(), 5000 steps, restore(), the same 5000 steps: max position difference.
  // 0 means bitwise: the snapshot holds everything the step reads.
  double restore_repeat_m = 0.0;

  // ---- In space (engines with EngineCapabilities::three_d; the free flight in space is
  // held to flight_com_m on each of x, y and z). ----
  // The foot alone resting on a slope whose fall line is at a heading, a constant pull
  // making the net tangential load 0.8 mu N in each of 16 directions of the slope plane:
  // its worst displacement in the slope plane over 0.02 s of pull (inside the cone it sticks).
  double cone_hold_m = 1e-6;
  // The foot sliding at an angle to the fall line: the angle between the friction force and
  // the exact Coulomb direction −v̂ (degrees), and the deceleration's error against
  // a = −g sin(phi) t + ... − mu g cos(phi) v̂, relative to |a|. A friction model that is no
  // circular cone (a pyramid, two independent directions) shows up here: an engine's values
  // are its friction model's, written down with why, never a tuned bound.
  double slide_direction_deg = 1e-6;
  double slide_decel_rel = 1e-6;
};

// Tolerances for an engine that integrates with semi-implicit Euler (v += a·dt, then
// x += v_new·dt: Bullet, ODE and MuJoCo), not the paper's eq. (1). Its departures from
// eq. (1) are exact and analytic, not the adapter's: under constant gravity it runs ahead
// of the exact parabola by g·dt·t/2, and its energy loses m·g²·dt·t/2 in gravity and swings
// by ±(ω·dt/2) of the leg oscillation's energy. Each value is that analytic size plus a
// margin; an engine overrides what its contact needs, with the reason beside it.
inline ConformanceTolerances semi_implicit_euler_tolerances() {
  ConformanceTolerances t;
  // g·dt·t/2 = 9.81 × 5e-6 × 0.2 / 2 = 4.905e-6 m after the suite's 0.2 s (+22 %).
  t.flight_com_m = 6e-6;
  // The suite stretches the leg 1 cm (E_osc = 0.025 J, ω·dt = 1.62e-3): ±2.03e-5 J swing,
  // plus m·g²·dt·t/2 = 4.8e-6 J to gravity over 0.2 s = 1.155e-4 of the 0.2175 J scale (+73 %).
  t.flight_energy_rel = 2e-4;
  // g·dt·t/2 = 8.54e-6 m at slope30's first touchdown, t = 0.348 s (+17 %).
  t.pre_touchdown_vs_core_m = 1e-5;
  // Against core run with the same integrator the scene alone is compared: 1e-6 m.
  return t;
}

}  // namespace hopslope

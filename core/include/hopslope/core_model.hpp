#pragma once
// The paper's own discrete-time two-mass model, as a const model and a mutable state:
// core_step(model, state, actuation). It allocates nothing. The physics of a sample is
// written once, in core/src/core_kernel.hpp, and shared by core_step(),
// core_accelerations(), core_run() and CoreBatch (core_batch.hpp).
#include "hopslope/hopper.hpp"
#include "hopslope/params.hpp"

namespace hopslope {

struct CoreModel {
  HopperDef hopper;
  Slope slope;
  double dt_s = 5e-6;
  double gravity_m_s2 = 9.81;
  double mu_static = 0.6;
  double mu_kinetic = 0.42;
  Integrator integrator = Integrator::paper_eq1;
};

// Built from a validated scenario. Throws ParamError for settings the core cannot
// represent (restitution other than 0: eq. (4) is a perfectly plastic impact).
CoreModel make_core_model(const Scenario& sc);

struct CoreState {
  HopperState s;
  ContactPhase phase = ContactPhase::flight;
  double time_s = 0.0;
  long long sample = 0;
  // Diagnostics of the last sample, written by the contact stage.
  double normal_force_N = 0.0;  // N = −n·F while in stance (0 in flight)
  bool touchdown = false;       // the last sample was an eq. (4) impact
  bool sliding = false;         // the foot slid during the last sample
};

CoreState make_core_state(const CoreModel& m, const Scenario& sc);

// Accelerations of both masses at one sample, with what the contact stage decided.
struct CoreAccel {
  Vec2 body_m_s2;
  Vec2 foot_m_s2;
  ContactPhase phase = ContactPhase::flight;
  double normal_force_N = 0.0;
  bool touchdown = false;
  bool foot_stops = false;  // the foot ends this sample at rest (eq. 4 impact or sticking)
  bool sliding = false;
};

// Stages 1–2 (forces, then contact) at the state `st`, as core_step() computes them;
// reads only. For inspection and tests: core_step() does not call it.
CoreAccel core_accelerations(const CoreModel& m, const CoreState& st, const Actuation& act);

// One sample: stages 1–2, then stage 3 (integration, paper eq. 1 by default): the
// shared kernel on one `double` lane.
void core_step(const CoreModel& m, CoreState& st, const Actuation& act);

}  // namespace hopslope

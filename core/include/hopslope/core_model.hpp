#pragma once
// The paper's own discrete-time two-mass model, as a const model and a mutable state:
// core_step(model, state, actuation). It allocates nothing. The physics of a sample is
// written once, in core/src/core_kernel.hpp, and shared by core_step(),
// core_accelerations(), core_run(), CoreBatch (core_batch.hpp) and, in space, core3_step()
// and core3_run() (core3d.hpp).
#include "hopslope/hopper.hpp"
#include "hopslope/model.hpp"
#include "hopslope/params.hpp"

namespace hopslope {

// The core's compiled constants, read off the Model (no defaults of its own: every field
// is the model's value). A plain copy, so that the step reads them from one place.
struct CoreModel {
  HopperDef hopper;
  Slope slope;
  double dt_s;
  double gravity_m_s2;
  double mu_static;
  double mu_kinetic;
  Integrator integrator;
};

// Why the core refuses a restitution other than 0 (its one message, also the registry's).
inline constexpr const char* kCoreNoRestitution =
    "the core impact (paper eq. 4) is perfectly plastic; only 0 is supported";

// From the compiled model. Throws ParamError for settings the core cannot represent
// (restitution other than 0: eq. (4) is a perfectly plastic impact).
CoreModel make_core_model(const Model& m);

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

// The start of a run: the model's initial state, in flight.
CoreState make_core_state(const Model& m);

// Accelerations of both masses at one sample, with what the contact stage decided.
struct CoreAccel {
  Vec3 body_m_s2 = Vec3::Zero();
  Vec3 foot_m_s2 = Vec3::Zero();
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

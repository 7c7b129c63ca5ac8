#pragma once
// The paper's discrete-time two-mass model in three dimensions (docs/model.md, "The core in
// 3-D"): the same two point masses and leg spring, eqs. (1)–(4) with vectors in space, the
// slope a plane through the origin given by its angle phi and the heading h of its fall
// line, Coulomb friction with a circular cone. x, y horizontal, z up; with h = 0 and a lean
// at azimuth 0 nothing leaves the x–z plane and every sample is bitwise the planar core's
// (core_model.hpp; tests/core3d_test.cpp runs the two side by side).
//
// It allocates nothing. It is a library entry point for now: the Observation the engines
// and the compensator share is planar, so no engine runs a 3-D scenario yet
// (EngineCapabilities::three_d, three_d_parameter() in params.hpp).
#include "hopslope/core_model.hpp"
#include "hopslope/hopper.hpp"
#include "hopslope/model.hpp"
#include "hopslope/vec.hpp"

namespace hopslope {

// The slope plane through the origin, rising at phi along the horizontal heading h.
struct Slope3 {
  double phi_rad = 0.0;
  double heading_rad = 0.0;
  Vec3 normal = Vec3::Zero();  // n  = (−sin phi cos h, −sin phi sin h, cos phi)
  Vec3 uphill = Vec3::Zero();  // t1 = ( cos phi cos h,  cos phi sin h, sin phi): the fall line, uphill
  Vec3 across = Vec3::Zero();  // t2 = (−sin h, cos h, 0): horizontal, in the plane, left of uphill

  static Slope3 from_degrees(double slope_deg, double heading_deg);
  double height(const Vec3& p) const { return normal.dot(p); }
};

struct HopperState3 {
  Vec3 body_pos_m = Vec3::Zero();
  Vec3 body_vel_m_s = Vec3::Zero();
  Vec3 foot_pos_m = Vec3::Zero();
  Vec3 foot_vel_m_s = Vec3::Zero();
};

// A planar state in space: (x, z) -> (x, 0, z).
HopperState3 lift_to_3d(const HopperState& s);

// docs/definition.md §4 in space: at rest, the foot centre drop_height_m vertically above the
// surface point beneath (foot_x_m, 0), the body at rest length + leg_stretch_m along
// (sin a0 cos az, sin a0 sin az, cos a0), a0 = tilt_deg, az = tilt_azimuth_deg.
HopperState3 initial_state3(const Scenario& sc);

// The compiled constants of the 3-D core (every field is the model's value).
struct Core3Model {
  HopperDef hopper;
  Slope3 slope;
  double dt_s;
  double gravity_m_s2;
  double mu_static;
  double mu_kinetic;
  Integrator integrator;
};

// From the compiled model; throws ParamError for a restitution other than 0, as the
// planar core does.
Core3Model make_core3_model(const Model& m);

struct Core3State {
  HopperState3 s;
  ContactPhase phase = ContactPhase::flight;
  double time_s = 0.0;
  long long sample = 0;
  double normal_force_N = 0.0;  // N = −n·F in stance, the impact's at touchdown, 0 in flight
  bool touchdown = false;       // the last sample was an eq. (4) impact
  bool sliding = false;         // the foot slid during the last sample
};

Core3State make_core3_state(const Model& m);

// One sample with the actuator pair +force_on_body_N on the body, its opposite on the foot.
void core3_step(const Core3Model& m, Core3State& st, const Vec3& force_on_body_N);
// `samples` samples with a constant actuator force (what core_run() is for the planar core).
void core3_run(const Core3Model& m, Core3State& st, const Vec3& force_on_body_N, long long samples);

}  // namespace hopslope

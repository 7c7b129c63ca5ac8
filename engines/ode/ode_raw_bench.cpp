// Adapter overhead, ODE: the slope30 scene built and stepped straight against ODE's API,
// the same scene as engines/ode/ode_engine.cpp with its default settings (dWorldStep,
// ERP 0.2, CFM 1e-10, max correcting velocity 0, surface layer 0, a Plane2D joint with a
// locked angle motor per sphere, one dContactApprox1 contact per touching sphere with one
// friction row along the slope tangent, the same world threading object and the same
// priming steps), so the final state must equal the adapter's bit for bit (counter
// same_state_as_adapter).
// The raw loop does what any user of ODE must do for this hopper each sample: read the two
// states, compute the leg spring (hopslope::internal_forces), apply the two forces, empty
// the contact group, collide and step. What the adapter adds: the virtual call, the
// contact feedback (stance force on the foot, body touch flags) and the time bookkeeping.
#include <ode/ode.h>

#include <stdexcept>

#include "bench_common.hpp"

namespace hopslope::bench {
namespace {

constexpr unsigned long kSphereCategory = 1UL;
constexpr unsigned long kSlopeCategory = 2UL;

// What the near callback needs; one per run, on the stack.
struct Scene {
  dWorldID world = nullptr;
  dJointGroupID contacts = nullptr;
  dGeomID plane = nullptr;
  dBodyID body[2] = {nullptr, nullptr};
  dGeomID geom[2] = {nullptr, nullptr};
  dContact contact[2] = {};
};

void near_callback(void* data, dGeomID o1, dGeomID o2) {
  auto* sc = static_cast<Scene*>(data);
  const dGeomID sphere = o1 == sc->plane ? o2 : o1;
  const int i = sphere == sc->geom[0] ? 0 : 1;
  dContact& c = sc->contact[i];
  if (dCollide(sphere, sc->plane, 1, &c.geom, sizeof(dContact)) == 0) return;
  dJointAttach(dJointCreateContact(sc->world, sc->contacts, &c), sc->body[i], nullptr);
}

void make_sphere(Scene& sc, dSpaceID space, int i, double mass_kg, double radius_m, Vec2 pos) {
  sc.body[i] = dBodyCreate(sc.world);
  dMass m;
  dMassSetSphereTotal(&m, mass_kg, radius_m);
  dBodySetMass(sc.body[i], &m);
  dBodySetPosition(sc.body[i], pos.x, pos.z, 0.0);
  sc.geom[i] = dCreateSphere(space, radius_m);
  dGeomSetBody(sc.geom[i], sc.body[i]);
  dGeomSetCategoryBits(sc.geom[i], kSphereCategory);
  dGeomSetCollideBits(sc.geom[i], kSlopeCategory);
  const dJointID j = dJointCreatePlane2D(sc.world, nullptr);
  dJointAttach(j, sc.body[i], nullptr);
  dJointSetPlane2DAngleParam(j, dParamVel, 0.0);
  dJointSetPlane2DAngleParam(j, dParamFMax, dInfinity);
}

HopperState read_state(const Scene& sc) {
  const dReal* bp = dBodyGetPosition(sc.body[0]);
  const dReal* bv = dBodyGetLinearVel(sc.body[0]);
  const dReal* fp = dBodyGetPosition(sc.body[1]);
  const dReal* fv = dBodyGetLinearVel(sc.body[1]);
  return {{bp[0], bp[1]}, {bv[0], bv[1]}, {fp[0], fp[1]}, {fv[0], fv[1]}};
}

HopperState raw_run(long long steps) {
  const Scenario scen = slope30("none");
  const HopperDef& h = scen.hopper;
  const Slope slope = Slope::from_degrees(scen.ground.slope_deg);
  const double dt = scen.sim.dt_s;
  const double erp = 0.2, cfm = 1e-10;  // the adapter's defaults (ode.erp, ode.cfm)
  if (dInitODE2(0) == 0 || dAllocateODEDataForThread(dAllocateMaskAll) == 0)
    throw std::runtime_error("raw ode: dInitODE2 / dAllocateODEDataForThread failed");

  Scene sc;
  sc.world = dWorldCreate();
  dThreadingImplementationID threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(sc.world, dThreadingImplementationGetFunctions(threading), threading);
  dWorldSetGravity(sc.world, 0.0, -scen.sim.gravity_m_s2, 0.0);
  dWorldSetERP(sc.world, erp);
  dWorldSetCFM(sc.world, cfm);
  dWorldSetContactMaxCorrectingVel(sc.world, 0.0);
  dWorldSetContactSurfaceLayer(sc.world, 0.0);
  dWorldSetQuickStepNumIterations(sc.world, 50);
  dWorldSetAutoDisableFlag(sc.world, 0);
  dWorldSetLinearDamping(sc.world, 0.0);
  dWorldSetAngularDamping(sc.world, 0.0);
  const dSpaceID space = dSimpleSpaceCreate(nullptr);
  sc.plane = dCreatePlane(space, slope.normal.x, slope.normal.z, 0.0, 0.0);
  dGeomSetCategoryBits(sc.plane, kSlopeCategory);
  dGeomSetCollideBits(sc.plane, kSphereCategory);
  sc.contacts = dJointGroupCreate(0);
  const HopperState s0 = initial_state(scen);
  make_sphere(sc, space, 0, h.body_mass_kg, h.body_radius_m, s0.body_pos_m);
  make_sphere(sc, space, 1, h.foot_mass_kg, h.foot_radius_m, s0.foot_pos_m);
  for (dContact& c : sc.contact) {
    c = dContact{};
    c.surface.mode = dContactApprox1 | dContactMu2 | dContactFDir1 | dContactSoftERP | dContactSoftCFM;
    c.surface.mu = scen.ground.mu_static;
    c.surface.mu2 = 0.0;
    c.surface.soft_erp = erp;
    c.surface.soft_cfm = cfm;
    if (scen.ground.restitution > 0.0) {
      c.surface.mode |= dContactBounce;
      c.surface.bounce = scen.ground.restitution;
      c.surface.bounce_vel = 0.0;
    }
    c.fdir1[0] = slope.tangent.x;
    c.fdir1[1] = slope.tangent.z;
    c.fdir1[2] = 0.0;
  }

  // The adapter's priming (memory only): one contact per sphere, one dWorldStep and one
  // dWorldQuickStep, each followed by putting the start state back.
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < 2; ++i) {
      dContact c = sc.contact[i];
      c.geom.pos[0] = c.geom.pos[1] = c.geom.pos[2] = 0.0;
      c.geom.normal[0] = slope.normal.x;
      c.geom.normal[1] = slope.normal.z;
      c.geom.normal[2] = 0.0;
      c.geom.depth = 0.0;
      c.geom.g1 = sc.geom[i];
      c.geom.g2 = sc.plane;
      dJointAttach(dJointCreateContact(sc.world, sc.contacts, &c), sc.body[i], nullptr);
    }
    if (pass == 0)
      dWorldStep(sc.world, dt);
    else
      dWorldQuickStep(sc.world, dt);
    dJointGroupEmpty(sc.contacts);
    const dQuaternion q{1.0, 0.0, 0.0, 0.0};
    for (int i = 0; i < 2; ++i) {
      const Vec2 p = i == 0 ? s0.body_pos_m : s0.foot_pos_m;
      dBodySetPosition(sc.body[i], p.x, p.z, 0.0);
      dBodySetQuaternion(sc.body[i], q);
      dBodySetLinearVel(sc.body[i], 0.0, 0.0, 0.0);
      dBodySetAngularVel(sc.body[i], 0.0, 0.0, 0.0);
    }
  }

  for (long long n = 0; n < steps; ++n) {
    const InternalForces f = internal_forces(h, read_state(sc), Actuation{});
    dBodyAddForce(sc.body[0], f.on_body_N.x, f.on_body_N.z, 0.0);
    dBodyAddForce(sc.body[1], f.on_foot_N.x, f.on_foot_N.z, 0.0);
    dJointGroupEmpty(sc.contacts);
    dSpaceCollide(space, &sc, &near_callback);
    dWorldStep(sc.world, dt);
  }
  const HopperState out = read_state(sc);

  dJointGroupDestroy(sc.contacts);
  dSpaceDestroy(space);
  dWorldSetStepThreadingImplementation(sc.world, nullptr, nullptr);
  dWorldDestroy(sc.world);
  dThreadingFreeImplementation(threading);
  dCloseODE();
  return out;
}

void raw_bench(benchmark::State& state, long long steps) {
  HopperState last{};
  for (auto _ : state) last = raw_run(steps);
  set_rate_counters(state, static_cast<double>(steps) * static_cast<double>(state.iterations()), 5e-6);
  check_same_state(state, "ode", steps, last);
}

}  // namespace

void register_raw_ode() {
  benchmark::RegisterBenchmark("overhead/ode/raw/flight", raw_bench, kFlightSteps)->Unit(benchmark::kMillisecond)->MinTime(0.3);
  benchmark::RegisterBenchmark("overhead/ode/raw/mixed", raw_bench, kMixedSteps)->Unit(benchmark::kMillisecond)->MinTime(0.3);
  register_interface_overhead("ode");
}

}  // namespace hopslope::bench

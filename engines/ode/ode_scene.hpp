#pragma once
// The hopper's scene in ODE, built once here for the adapter (ode_engine.cpp) and its raw
// benchmark loop (ode_raw_bench.cpp): the option table, the world, the two spheres with
// their Plane2D joints, the slope plane, the contact template, the priming steps and one
// sample's step. Private to engines/ode/. ENGINE.md documents every setting.
//
// Frame: hopslope's (x, y, z) is ODE's (X, Z, Y) with Z = −y (right-handed), gravity along
// -Y. A planar run: ODE's Plane2D joint keeps a body in ODE's Z = 0 plane (y = 0); it
// removes rotation about X and Y, and its angular motor (target 0, unbounded force) rotation
// about Z: the spheres cannot roll. A run in space (Model::three_d()): no Plane2D joint; an
// angular motor per body (dAMotorUser, three world axes, target 0, unbounded force) holds
// its rotation, and the contact has two friction rows (mu and mu2 = mu, fdir1 along the fall
// line, the second across it), each bounded by mu·N on its own: ODE's friction pyramid. Contact: the slope is a static dCreatePlane geom; each step a simple space is
// collided, the near callback makes one dContact joint per sphere touching the plane in a
// joint group emptied before the next collision; one friction row along the slope's
// tangent, mu as a Coulomb coefficient (dContactApprox1).
#include <ode/ode.h>

#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>

#include "hopslope/rigid_engine.hpp"

static_assert(sizeof(dReal) == sizeof(double), "hopslope needs ODE built for double precision (dDOUBLE)");

namespace hopslope::ode {

// ODE's step memory arena through allocation functions that report a failure. ODE's own
// (dAlloc) returns nullptr when the memory is exhausted and its island stepper then writes
// through it: a segfault under an address-space limit. std::bad_alloc instead ends the
// engine's construction (its first step) or the run as the out-of-memory error it is.
inline void* ode_arena_alloc(dsizeint n) {
  void* p = std::malloc(n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
inline void* ode_arena_shrink(void* p, dsizeint, dsizeint n) {
  void* q = std::realloc(p, n);
  return q != nullptr ? q : p;  // a shrink that fails keeps the larger block
}
inline void ode_arena_free(void* p, dsizeint) { std::free(p); }


inline constexpr OptionSpec kOptions[] = {
    kUseKineticMu,
    {"erp", 0.2, 0, 1, OptionType::number, "", "world ERP and contact soft_erp"},
    {"cfm", 1e-10, 0, 1, OptionType::number, "", "world CFM and contact soft_cfm: contact creep cfm*N m/s"},
    {"max_correcting_vel", 0, 0, std::numeric_limits<double>::infinity(), OptionType::number, "m/s",
     "m/s, cap on the ERP push-out of a contact (0: penetration is never pushed out)"},
    {"surface_layer", 0, 0, 0.01, OptionType::number, "m", "m, penetration left uncorrected"},
    {"quickstep", 0, 0, 1, OptionType::flag, "", "0: dWorldStep, 1: dWorldQuickStep"},
    {"iterations", 50, 1, 100000, OptionType::integer, "", "QuickStep sweeps (unused by dWorldStep)"},
};

constexpr int kBody = 0, kFoot = 1;
// The spheres collide with the slope only, never with each other (the leg is a spring).
constexpr unsigned long kSphereCategory = 1UL, kSlopeCategory = 2UL;
constexpr std::size_t kBodyStateSize = 13;  // position 3, quaternion 4, linear 3, angular 3

struct Scene {
  dWorldID world = nullptr;
  dThreadingImplementationID threading = nullptr;
  dSpaceID space = nullptr;
  dGeomID plane = nullptr;
  dJointGroupID contacts = nullptr;
  dBodyID body[2] = {nullptr, nullptr};
  dGeomID geom[2] = {nullptr, nullptr};
  dContact contact[2] = {};
  dJointFeedback feedback[2] = {};
  bool touching[2] = {false, false};
  Slope slope;
  double dt_s = 0.0;
  bool quickstep = false;
  bool three_d = false;

  // hopslope's (x, y, z) in ODE's frame, and back; planar: ODE's Z and hopslope's y are 0.
  struct Xyz {
    dReal v[3];
  };
  Xyz to_ode(const Vec3& p) const { return {{x_of(p), z_of(p), three_d ? -y_of(p) : 0.0}}; }
  Vec3 from_ode(const dReal* p) const { return Vec3{p[0], three_d ? -p[2] : 0.0, p[1]}; }

  // The Coulomb coefficient of every contact made from now on (ODE keeps no friction
  // outside the dContact the near callback hands dJointCreateContact).
  void set_mu(double mu) {
    for (dContact& c : contact) {
      c.surface.mu = mu;
      if (three_d) c.surface.mu2 = mu;
    }
  }

  // Everything ODE-side; the adapter runs it as one guarded call. Then prime().
  void build(const Model& m, const EngineOptions& o, double mu) {
    slope = m.slope();
    dt_s = m.dt_s();
    three_d = m.three_d();
    quickstep = o.flag("quickstep");
    world = dWorldCreate();
    static constexpr dWorldStepMemoryFunctionsInfo kArena{sizeof(dWorldStepMemoryFunctionsInfo), &ode_arena_alloc,
                                                          &ode_arena_shrink, &ode_arena_free};
    if (dWorldSetStepMemoryManager(world, &kArena) == 0) throw std::runtime_error("ode: dWorldSetStepMemoryManager failed");
    // A threading object of its own (ODE's default one is shared by all worlds and "likely
    // to crash" when two worlds step in parallel). Self-threaded: runs in the caller.
    threading = dThreadingAllocateSelfThreadedImplementation();
    if (threading == nullptr) throw std::runtime_error("ode: dThreadingAllocateSelfThreadedImplementation failed");
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
    dWorldSetGravity(world, 0.0, -m.gravity_m_s2(), 0.0);
    // Set before any joint is made: joint motors copy the world CFM when created.
    dWorldSetERP(world, o.number("erp"));
    dWorldSetCFM(world, o.number("cfm"));
    dWorldSetContactMaxCorrectingVel(world, o.number("max_correcting_vel"));
    dWorldSetContactSurfaceLayer(world, o.number("surface_layer"));
    dWorldSetQuickStepNumIterations(world, o.integer("iterations"));
    dWorldSetAutoDisableFlag(world, 0);
    dWorldSetLinearDamping(world, 0.0);
    dWorldSetAngularDamping(world, 0.0);
    space = dSimpleSpaceCreate(nullptr);
    const Xyz n = to_ode(slope.normal);
    plane = dCreatePlane(space, n.v[0], n.v[1], n.v[2], 0.0);
    dGeomSetCategoryBits(plane, kSlopeCategory);
    dGeomSetCollideBits(plane, kSphereCategory);
    contacts = dJointGroupCreate(0);
    const HopperDef& h = m.hopper();
    make_sphere(kBody, h.body_mass_kg, h.body_radius_m, m.start().body_pos_m);
    make_sphere(kFoot, h.foot_mass_kg, h.foot_radius_m, m.start().foot_pos_m);
    // The contact template: everything but the geometry is fixed for the whole run.
    for (dContact& c : contact) {
      c = dContact{};
      c.surface.mode = dContactApprox1 | dContactMu2 | dContactFDir1 | dContactSoftERP | dContactSoftCFM;
      c.surface.mu = mu;
      // Planar: no friction row out of the motion plane (Plane2D holds it); in space the
      // second row, across the fall line, with the same coefficient.
      c.surface.mu2 = three_d ? mu : 0.0;
      c.surface.soft_erp = o.number("erp");
      c.surface.soft_cfm = o.number("cfm");
      if (m.ground().restitution > 0.0) {
        c.surface.mode |= dContactBounce;
        c.surface.bounce = m.ground().restitution;
        c.surface.bounce_vel = 0.0;
      }
      const Xyz t = to_ode(slope.tangent);
      c.fdir1[0] = t.v[0];
      c.fdir1[1] = t.v[1];
      c.fdir1[2] = t.v[2];
    }
  }

  // One contact joint per body, made with the body deep in the slope, and one step of each
  // stepper: allocates the joint group's arena and both steppers' working memory for the
  // largest system this model has (ENGINE.md, "allocation"); then the state is put back.
  void prime() {
    dReal saved[2][kBodyStateSize];
    for (int i = 0; i < 2; ++i) save_body(i, saved[i]);
    const Xyz n = to_ode(slope.normal);
    for (int pass = 0; pass < 2; ++pass) {
      for (int i = 0; i < 2; ++i) {
        dContact c = contact[i];
        c.geom.pos[0] = c.geom.pos[1] = c.geom.pos[2] = 0.0;
        c.geom.normal[0] = n.v[0];
        c.geom.normal[1] = n.v[1];
        c.geom.normal[2] = n.v[2];
        c.geom.depth = 0.0;
        c.geom.g1 = geom[i];
        c.geom.g2 = plane;
        const dJointID j = dJointCreateContact(world, contacts, &c);
        dJointAttach(j, body[i], nullptr);
        dJointSetFeedback(j, &feedback[i]);
      }
      if (pass == 0) dWorldStep(world, dt_s);
      else dWorldQuickStep(world, dt_s);
      dJointGroupEmpty(contacts);
      for (int i = 0; i < 2; ++i) restore_body(i, saved[i]);
    }
    feedback[kBody] = feedback[kFoot] = dJointFeedback{};
  }

  // One sample under the leg's forces. With QuickStep, `seed` is this run's own seed of
  // ODE's one global generator (the caller holds the lock that makes the swap atomic).
  void step(const InternalForces& f, unsigned long* seed) {
    const Xyz fb = to_ode(f.on_body_N), ff = to_ode(f.on_foot_N);
    dBodyAddForce(body[kBody], fb.v[0], fb.v[1], fb.v[2]);
    dBodyAddForce(body[kFoot], ff.v[0], ff.v[1], ff.v[2]);
    dJointGroupEmpty(contacts);
    touching[kBody] = touching[kFoot] = false;
    feedback[kBody] = feedback[kFoot] = dJointFeedback{};
    dSpaceCollide(space, this, &Scene::near_callback);
    if (quickstep) {
      dRandSetSeed(*seed);
      dWorldQuickStep(world, dt_s);
      *seed = dRandGetSeed();
    } else {
      dWorldStep(world, dt_s);
    }
  }

  // The ground's force on the foot along n over the last step (0 without a contact).
  double foot_normal_N() const {
    const dJointFeedback& fb = feedback[kFoot];
    if (!touching[kFoot]) return 0.0;
    if (!three_d) return fb.f1[0] * x_of(slope.normal) + fb.f1[1] * z_of(slope.normal);
    const Xyz n = to_ode(slope.normal);
    return fb.f1[0] * n.v[0] + fb.f1[1] * n.v[1] + fb.f1[2] * n.v[2];
  }

  HopperState state() const {
    const dReal* bp = dBodyGetPosition(body[kBody]);
    const dReal* bv = dBodyGetLinearVel(body[kBody]);
    const dReal* fp = dBodyGetPosition(body[kFoot]);
    const dReal* fv = dBodyGetLinearVel(body[kFoot]);
    return {from_ode(bp), from_ode(bv), from_ode(fp), from_ode(fv)};
  }

  void save_body(int i, dReal* d) const {
    const dReal* p = dBodyGetPosition(body[i]);
    const dReal* q = dBodyGetQuaternion(body[i]);
    const dReal* v = dBodyGetLinearVel(body[i]);
    const dReal* w = dBodyGetAngularVel(body[i]);
    const dReal all[kBodyStateSize] = {p[0], p[1], p[2], q[0], q[1], q[2], q[3], v[0], v[1], v[2], w[0], w[1], w[2]};
    for (std::size_t k = 0; k < kBodyStateSize; ++k) d[k] = all[k];
  }
  void restore_body(int i, const dReal* d) {
    dBodySetPosition(body[i], d[0], d[1], d[2]);
    const dQuaternion q{d[3], d[4], d[5], d[6]};
    dBodySetQuaternion(body[i], q);
    dBodySetLinearVel(body[i], d[7], d[8], d[9]);
    dBodySetAngularVel(body[i], d[10], d[11], d[12]);
  }

  // Destroys what exists, each call through `guard` (the adapter's: after an ODE error,
  // ODE's teardown may fail a check; what cannot be freed then is left).
  template <class Guard>
  void destroy(Guard&& guard) {
    if (contacts != nullptr) guard([&] { dJointGroupDestroy(contacts); });
    if (space != nullptr) guard([&] { dSpaceDestroy(space); });  // and its geoms
    if (world != nullptr) {
      guard([&] { dWorldSetStepThreadingImplementation(world, nullptr, nullptr); });
      guard([&] { dWorldDestroy(world); });  // and the bodies and Plane2D joints
    }
    if (threading != nullptr) guard([&] { dThreadingFreeImplementation(threading); });
  }

 private:
  void make_sphere(int i, double mass_kg, double radius_m, const Vec3& pos) {
    body[i] = dBodyCreate(world);
    dMass m;
    dMassSetSphereTotal(&m, mass_kg, radius_m);
    dBodySetMass(body[i], &m);
    const Xyz p = to_ode(pos);
    dBodySetPosition(body[i], p.v[0], p.v[1], p.v[2]);
    geom[i] = dCreateSphere(space, radius_m);
    dGeomSetBody(geom[i], body[i]);
    dGeomSetCategoryBits(geom[i], kSphereCategory);
    dGeomSetCollideBits(geom[i], kSlopeCategory);
    if (!three_d) {
      const dJointID j = dJointCreatePlane2D(world, nullptr);
      dJointAttach(j, body[i], nullptr);
      dJointSetPlane2DAngleParam(j, dParamVel, 0.0);
      dJointSetPlane2DAngleParam(j, dParamFMax, dInfinity);
      return;
    }
    // In space: the rotation held by an angular motor about the three world axes.
    const dJointID j = dJointCreateAMotor(world, nullptr);
    dJointAttach(j, body[i], nullptr);
    dJointSetAMotorMode(j, dAMotorUser);
    dJointSetAMotorNumAxes(j, 3);
    dJointSetAMotorAxis(j, 0, 0, 1.0, 0.0, 0.0);
    dJointSetAMotorAxis(j, 1, 0, 0.0, 1.0, 0.0);
    dJointSetAMotorAxis(j, 2, 0, 0.0, 0.0, 1.0);
    for (int param : {dParamVel, dParamVel2, dParamVel3}) dJointSetAMotorParam(j, param, 0.0);
    for (int param : {dParamFMax, dParamFMax2, dParamFMax3}) dJointSetAMotorParam(j, param, dInfinity);
  }

  static void near_callback(void* data, dGeomID o1, dGeomID o2) {
    auto* self = static_cast<Scene*>(data);
    const dGeomID sphere = o1 == self->plane ? o2 : o1;
    const int i = sphere == self->geom[kBody] ? kBody : kFoot;
    dContact& c = self->contact[i];
    // Always (sphere, plane): the normal then points out of the slope, into the sphere.
    if (dCollide(sphere, self->plane, 1, &c.geom, sizeof(dContact)) == 0) return;
    const dJointID j = dJointCreateContact(self->world, self->contacts, &c);
    dJointAttach(j, self->body[i], nullptr);
    dJointSetFeedback(j, &self->feedback[i]);
    self->touching[i] = true;
  }
};

}  // namespace hopslope::ode

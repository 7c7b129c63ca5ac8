// The hopper in the Open Dynamics Engine (ODE 0.16, double precision). ENGINE.md in this
// folder documents every setting below, why it has its value, and what changes with it.
//
// Frame: ODE's Plane2D joint keeps a body in ODE's z = 0 plane, so hopslope's (x, z) is
// mapped onto ODE's (X, Y) with gravity along −Y, and ODE's Z is hopslope's y (always 0).
// Rotation: the same Plane2D joint removes rotation about X and Y; its angular motor, with
// target velocity 0 and unbounded force, removes rotation about Z. The spheres therefore
// cannot roll: friction at the foot acts on translation only (docs/definition.md §2: it slides).
// Contact: the slope is a static dCreatePlane geom; each step a simple space is collided,
// the near callback makes one dContact joint per sphere touching the plane (ODE's
// sphere–plane test makes one point) in a joint group emptied before the next collision.
// One friction row along the slope's tangent, mu as a Coulomb coefficient (dContactApprox1).
#include <ode/ode.h>

#include <csetjmp>
#include <utility>
#include <cstdarg>
#include <cstdio>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "hopslope/engine.hpp"
#include "hopslope/engine_fault.hpp"

static_assert(sizeof(dReal) == sizeof(double), "hopslope needs ODE built for double precision (dDOUBLE)");

namespace hopslope {
namespace {

constexpr const char* kPrefix = "ode";
constexpr int kBody = 0;
constexpr int kFoot = 1;
// Collision categories: the spheres collide with the slope only, never with each other
// (the leg is a spring computed outside ODE, not a collision pair).
constexpr unsigned long kSphereCategory = 1UL;
constexpr unsigned long kSlopeCategory = 2UL;
constexpr std::size_t kBodyStateSize = 13;  // position 3, quaternion 4, linear 3, angular 3

// ODE keeps process-wide state that is not thread-safe: the dInitODE2/dCloseODE
// reference count and what it initialises, object creation and destruction, and the
// random generator dWorldQuickStep uses to reorder its rows. The tools run engines on
// several threads at once, so every use of that state takes this one lock (the only
// mutable static of the adapter, and it guards a C library's globals, not ours).
// dWorldStep itself runs unlocked: each engine gives its world its own threading object.
std::mutex& ode_global_mutex() {
  static std::mutex m;
  return m;
}

// ODE reports errors (dError), failed internal checks (dDebug) and warnings (dMessage)
// through three process-wide handlers that take no context; by default it prints them and,
// for the first two, aborts the process. hopslope installs its own handlers once (under
// the lock above): they write the message into the fault record of the engine whose ODE
// call is running on this thread, and after an error jump back out of that call, so the
// run ends with status engine_error instead of the process aborting. The record is found
// through a thread-local pointer, set only for the duration of a guarded call: an engine is
// stepped on the thread that created it (see OdeLibrary).
// A message, a failed check or an error reported by ODE.
using OdeFault = EngineFault;
struct OdeFaults {};
OdeFault*& current_fault() { return current_engine_fault<OdeFaults>(); }

void record_fault(OdeFault& f, const char* kind, int num, const char* msg, va_list ap) {
  if (f.raised) return;  // keep the first
  const int n = std::snprintf(f.message, sizeof f.message, "ODE %s %d: ", kind, num);
  if (n > 0 && static_cast<std::size_t>(n) < sizeof f.message) {
    std::vsnprintf(f.message + n, sizeof f.message - static_cast<std::size_t>(n), msg, ap);
  }
  f.raised = true;
}

[[noreturn]] void fatal_outside_engine(const char* kind, int num, const char* msg, va_list ap) {
  std::fprintf(stderr, "hopslope: ODE %s %d outside an engine call: ", kind, num);
  std::vfprintf(stderr, msg, ap);
  std::fputc('\n', stderr);
  std::abort();
}

void on_ode_error(int num, const char* msg, va_list ap) {
  OdeFault* f = current_fault();
  if (f == nullptr || f->jump == nullptr) fatal_outside_engine("error", num, msg, ap);
  record_fault(*f, "error", num, msg, ap);
  std::longjmp(*f->jump, 1);
}

void on_ode_debug(int num, const char* msg, va_list ap) {
  OdeFault* f = current_fault();
  if (f == nullptr || f->jump == nullptr) fatal_outside_engine("internal error", num, msg, ap);
  record_fault(*f, "internal error", num, msg, ap);
  std::longjmp(*f->jump, 1);
}

void on_ode_message(int num, const char* msg, va_list ap) {
  OdeFault* f = current_fault();
  if (f == nullptr) {
    std::fprintf(stderr, "hopslope: ODE message %d: ", num);
    std::vfprintf(stderr, msg, ap);
    std::fputc('\n', stderr);
    return;
  }
  record_fault(*f, "message", num, msg, ap);  // ODE goes on; the runner stops the run
}

// Runs `call` with `fault` as this thread's fault record; false if ODE raised an error
// (the call was left by a jump: ODE's objects touched by it must not be used again).
template <class Call>
bool guarded(OdeFault& fault, Call&& call) {
  return guarded_call<OdeFaults>(fault, std::forward<Call>(call));
}

// Holds one reference to the ODE library (dInitODE2 / dCloseODE are reference counted
// inside ODE). Collision data is allocated for the constructing thread: an engine must
// be stepped on the thread that created it.
class OdeLibrary {
 public:
  OdeLibrary() {
    const std::lock_guard<std::mutex> lock(ode_global_mutex());
    dSetErrorHandler(&on_ode_error);
    dSetDebugHandler(&on_ode_debug);
    dSetMessageHandler(&on_ode_message);
    if (dInitODE2(0) == 0) throw std::runtime_error("ode: dInitODE2 failed");
    if (dAllocateODEDataForThread(dAllocateMaskAll) == 0) {
      dCloseODE();
      throw std::runtime_error("ode: dAllocateODEDataForThread failed");
    }
    if (dCheckConfiguration("ODE_double_precision") == 0) {
      dCloseODE();
      throw std::runtime_error("ode: the ODE library is not the double-precision build");
    }
  }
  ~OdeLibrary() {
    const std::lock_guard<std::mutex> lock(ode_global_mutex());
    dCloseODE();
  }
  OdeLibrary(const OdeLibrary&) = delete;
  OdeLibrary& operator=(const OdeLibrary&) = delete;
};

struct OdeOptions {
  bool use_kinetic_mu = false;
  double erp = 0.2;
  double cfm = 1e-10;
  double max_correcting_vel = 0.0;
  double surface_layer = 0.0;
  bool quickstep = false;
  int iterations = 50;
};

bool read_flag(const Model& sc, std::string_view key, bool fallback) {
  const double v = engine_option(sc, kPrefix, key, fallback ? 1.0 : 0.0);
  if (v != 0.0 && v != 1.0) throw ParamError("ode." + std::string(key), "must be 0 or 1");
  return v == 1.0;
}

double read_range(const Model& sc, std::string_view key, double fallback, double lo, double hi) {
  const double v = engine_option(sc, kPrefix, key, fallback);
  if (!(v >= lo && v <= hi))
    throw ParamError("ode." + std::string(key), "must be in [" + format_double(lo) + ", " + format_double(hi) + "]");
  return v;
}

OdeOptions read_options(const Model& sc) {
  check_engine_options(sc, kPrefix,
                       {"use_kinetic_mu", "erp", "cfm", "max_correcting_vel", "surface_layer", "quickstep", "iterations"});
  OdeOptions o;
  o.use_kinetic_mu = read_flag(sc, "use_kinetic_mu", o.use_kinetic_mu);
  o.erp = read_range(sc, "erp", o.erp, 0.0, 1.0);
  o.cfm = read_range(sc, "cfm", o.cfm, 0.0, 1.0);
  o.max_correcting_vel = read_range(sc, "max_correcting_vel", o.max_correcting_vel, 0.0, dInfinity);
  o.surface_layer = read_range(sc, "surface_layer", o.surface_layer, 0.0, 0.01);
  o.quickstep = read_flag(sc, "quickstep", o.quickstep);
  const double it = read_range(sc, "iterations", o.iterations, 1.0, 100000.0);
  if (it != std::floor(it)) throw ParamError("ode.iterations", "must be a whole number");
  o.iterations = static_cast<int>(it);
  return o;
}

class OdeEngine final : public Engine {
 public:
  explicit OdeEngine(ModelPtr model)
      : model_(std::move(model)),
        hopper_(model_->hopper()),
        slope_(model_->slope()),
        dt_s_(model_->dt_s()),
        opt_(read_options(*model_)),
        mu_(opt_.use_kinetic_mu ? model_->ground().mu_kinetic : model_->ground().mu_static),
        restitution_(model_->ground().restitution) {
    const std::lock_guard<std::mutex> lock(ode_global_mutex());
    // A guarded call jumps over the frames between it and ODE's report: no object with a
    // destructor may live in them (the snapshot for prime_memory() is made outside).
    bool built = false;
    try {
      built = guarded(fault_, [&] { build(); });
      if (built) {
        const EngineSnapshot start = save();
        built = guarded(fault_, [&] { prime_memory(start); });
      }
    } catch (...) {
      teardown();
      throw;
    }
    if (!built) {
      teardown();
      throw std::runtime_error(std::string("ode: cannot build the scene: ") + fault_.message);
    }
  }

  ~OdeEngine() override {
    // Guarded too: after an ODE error its objects may be inconsistent; should ODE complain
    // while they are destroyed, the rest is left rather than the process aborted.
    const std::lock_guard<std::mutex> lock(ode_global_mutex());
    teardown();
  }
  OdeEngine(const OdeEngine&) = delete;
  OdeEngine& operator=(const OdeEngine&) = delete;

  // Destroys what exists, each call guarded: after an ODE error inside a step, ODE's own
  // teardown may fail a check (a step's pending threading jobs: "m_job_list == NULL"); what
  // cannot be freed then is left (tens of kB, once per failed engine) rather than the
  // process aborted. The caller holds the lock.
  void teardown() {
    OdeFault ignored;  // the run is over; reports here change nothing
    if (contacts_ != nullptr) guarded(ignored, [&] { dJointGroupDestroy(contacts_); });
    if (space_ != nullptr) guarded(ignored, [&] { dSpaceDestroy(space_); });  // and its geoms
    if (world_ != nullptr) {
      guarded(ignored, [&] { dWorldSetStepThreadingImplementation(world_, nullptr, nullptr); });
      guarded(ignored, [&] { dWorldDestroy(world_); });  // and the bodies and Plane2D joints
    }
    if (threading_ != nullptr) guarded(ignored, [&] { dThreadingFreeImplementation(threading_); });
  }

  std::string_view name() const override { return kPrefix; }

  std::string_view fault() const override { return fault_.raised ? std::string_view(fault_.message) : std::string_view(); }

  void step(const Actuation& act) override {
    if (fault_.raised) return;  // ODE's state is undefined after an error: never step again
    const InternalForces f = internal_forces(hopper_, state(), act);
    if (opt_.quickstep) {
      // QuickStep swaps ODE's global random seed (quick_step()): the lock is taken here,
      // outside the guarded call, so that a jump out of ODE cannot leave it held.
      const std::lock_guard<std::mutex> lock(ode_global_mutex());
      guarded(fault_, [&] { step_world(f); });
    } else {
      guarded(fault_, [&] { step_world(f); });
    }
  }

 private:
  // Everything ODE-side of the constructor, run as one guarded call.
  void build() {
    world_ = dWorldCreate();
    // A threading object of its own (ODE's default one is shared by all worlds and
    // "likely to crash" when two worlds step in parallel, objects.h). Self-threaded:
    // the step runs in the calling thread.
    threading_ = dThreadingAllocateSelfThreadedImplementation();
    if (threading_ == nullptr) throw std::runtime_error("ode: dThreadingAllocateSelfThreadedImplementation failed");
    dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_), threading_);
    dWorldSetGravity(world_, 0.0, -model_->gravity_m_s2(), 0.0);
    // Set before any joint is made: joint motors copy the world CFM when created.
    dWorldSetERP(world_, opt_.erp);
    dWorldSetCFM(world_, opt_.cfm);
    dWorldSetContactMaxCorrectingVel(world_, opt_.max_correcting_vel);
    dWorldSetContactSurfaceLayer(world_, opt_.surface_layer);
    dWorldSetQuickStepNumIterations(world_, opt_.iterations);
    dWorldSetAutoDisableFlag(world_, 0);
    dWorldSetLinearDamping(world_, 0.0);
    dWorldSetAngularDamping(world_, 0.0);

    space_ = dSimpleSpaceCreate(nullptr);
    plane_ = dCreatePlane(space_, slope_.normal.x, slope_.normal.z, 0.0, 0.0);
    dGeomSetCategoryBits(plane_, kSlopeCategory);
    dGeomSetCollideBits(plane_, kSphereCategory);
    contacts_ = dJointGroupCreate(0);

    const HopperState& s0 = model_->start();
    make_sphere(kBody, hopper_.body_mass_kg, hopper_.body_radius_m, s0.body_pos_m);
    make_sphere(kFoot, hopper_.foot_mass_kg, hopper_.foot_radius_m, s0.foot_pos_m);

    // The contact template: everything but the geometry is fixed for the whole run.
    for (dContact& c : contact_) {
      c = dContact{};
      c.surface.mode = dContactApprox1 | dContactMu2 | dContactFDir1 | dContactSoftERP | dContactSoftCFM;
      c.surface.mu = mu_;
      c.surface.mu2 = 0.0;  // no friction row out of the motion plane (Plane2D holds it)
      c.surface.soft_erp = opt_.erp;
      c.surface.soft_cfm = opt_.cfm;
      if (restitution_ > 0.0) {
        c.surface.mode |= dContactBounce;
        c.surface.bounce = restitution_;
        c.surface.bounce_vel = 0.0;
      }
      c.fdir1[0] = slope_.tangent.x;
      c.fdir1[1] = slope_.tangent.z;
      c.fdir1[2] = 0.0;
    }
    // Then the constructor touches the joint group's arena and the stepper's memory once
    // (prime_memory()), so the first step() does not allocate them (ENGINE.md, "allocation").
  }

  void step_world(const InternalForces& f) {
    dBodyAddForce(body_[kBody], f.on_body_N.x, f.on_body_N.z, 0.0);
    dBodyAddForce(body_[kFoot], f.on_foot_N.x, f.on_foot_N.z, 0.0);

    dJointGroupEmpty(contacts_);
    touching_[kBody] = touching_[kFoot] = false;
    feedback_[kBody] = feedback_[kFoot] = dJointFeedback{};
    dSpaceCollide(space_, this, &OdeEngine::near_callback);

    if (opt_.quickstep)
      quick_step();
    else
      dWorldStep(world_, dt_s_);

    foot_normal_N_ = touching_[kFoot] ? normal_component(feedback_[kFoot]) : 0.0;
    body_touched_ = touching_[kBody];
    ++sample_;
    time_s_ = static_cast<double>(sample_) * dt_s_;
  }

 public:
  Observation observe() const override {
    return {time_s_, state(), foot_normal_N_ > 0.0 ? ContactPhase::stance : ContactPhase::flight};
  }

  ContactReport contact() const override {
    ContactReport r;
    r.normal_force_N = foot_normal_N_;
    const double c = slope_.clearance(foot_pos(), hopper_.foot_radius_m);
    r.penetration_m = c < 0.0 ? -c : 0.0;
    r.body_touched_ground = body_touched_;
    return r;
  }

  // Saves the full 3-D state of both bodies (position, orientation, linear and angular
  // velocity), the last step's contact results (so observe() and contact() after a
  // restore equal those at the save) and this engine's QuickStep random seed. Nothing
  // else carries over between ODE steps here: contact joints are rebuilt every step from
  // the geometry, dWorldStep (Dantzig LCP) starts each solve from zero, QuickStep has no
  // warm start in ODE 0.16 (WARM_STARTING is off) but reorders its rows at random, and
  // the force accumulators are empty between steps. A restored run repeats bit for bit.
  EngineSnapshot save() const override {
    EngineSnapshot snap;
    snap.time_s = time_s_;
    snap.data.reserve(2 * kBodyStateSize + 4);
    for (dBodyID b : body_) {
      const dReal* p = dBodyGetPosition(b);
      const dReal* q = dBodyGetQuaternion(b);
      const dReal* v = dBodyGetLinearVel(b);
      const dReal* w = dBodyGetAngularVel(b);
      snap.data.insert(snap.data.end(), {p[0], p[1], p[2], q[0], q[1], q[2], q[3], v[0], v[1], v[2], w[0], w[1], w[2]});
    }
    snap.data.insert(snap.data.end(),
                     {foot_normal_N_, body_touched_ ? 1.0 : 0.0, static_cast<double>(sample_),
                      static_cast<double>(quickstep_seed_)});
    return snap;
  }

  void restore(const EngineSnapshot& snap) override {
    if (snap.data.size() != 2 * kBodyStateSize + 4) throw std::invalid_argument("ode: snapshot of the wrong size");
    const double* d = snap.data.data();
    for (dBodyID b : body_) {
      dBodySetPosition(b, d[0], d[1], d[2]);
      const dQuaternion q{d[3], d[4], d[5], d[6]};
      dBodySetQuaternion(b, q);
      dBodySetLinearVel(b, d[7], d[8], d[9]);
      dBodySetAngularVel(b, d[10], d[11], d[12]);
      d += kBodyStateSize;
    }
    foot_normal_N_ = d[0];
    body_touched_ = d[1] != 0.0;
    sample_ = static_cast<long long>(d[2]);
    quickstep_seed_ = static_cast<unsigned long>(d[3]);
    time_s_ = snap.time_s;
  }

  std::vector<EngineSetting> settings() const override {
    const std::string f = format_double(opt_.erp);
    const std::string c = format_double(opt_.cfm);
    return {
        {"ode.stepper", opt_.quickstep ? "dWorldQuickStep" : "dWorldStep",
         opt_.quickstep ? "projected Gauss-Seidel (SOR 1.3), ode.iterations sweeps, rows reordered at random (own seed, from 0)"
                        : "Dantzig LCP, exact per step"},
        {"ode.quickstep", opt_.quickstep ? "1" : "0", "0: dWorldStep, 1: dWorldQuickStep"},
        {"ode.iterations", std::to_string(opt_.iterations), "QuickStep sweeps (unused by dWorldStep)"},
        {"ode.erp", f, "world ERP and contact soft_erp"},
        {"ode.cfm", c, "world CFM and contact soft_cfm: contact creep cfm*N m/s"},
        {"ode.max_correcting_vel", format_double(opt_.max_correcting_vel),
         "m/s, cap on the ERP push-out of a contact (0: penetration is never pushed out)"},
        {"ode.surface_layer", format_double(opt_.surface_layer), "m, penetration left uncorrected"},
        {"ode.use_kinetic_mu", opt_.use_kinetic_mu ? "1" : "0", "0: mu_static, 1: mu_kinetic"},
        {"ode.mu", format_double(mu_), "Coulomb coefficient of the one friction row"},
        {"ode.contact_mode", "dContactApprox1|dContactMu2(mu2=0)|dContactFDir1(slope tangent)|SoftERP|SoftCFM",
         "friction bound mu*N; one friction row in the motion plane"},
        {"ode.restitution", format_double(restitution_), restitution_ > 0.0 ? "dContactBounce, bounce_vel 0" : "no bounce"},
        {"ode.geometry", "body and foot dSphere, slope dPlane (static), simple space",
         "spheres do not collide with each other"},
        {"ode.constraint", "dJointPlane2D per body, angle motor vel 0 fmax inf",
         "hopslope (x,z) = ODE (X,Y), gravity -Y; no rotation"},
        {"ode.integrator", "semi-implicit Euler (ODE): v += a dt, x += v_new dt", "differs from paper eq. (1)"},
        {"ode.stance", "contact feedback normal force on the foot > 0", ""},
        {"ode.version", dGetConfiguration(), "dGetConfiguration()"},
    };
  }

 private:
  void make_sphere(int i, double mass_kg, double radius_m, Vec2 pos) {
    body_[i] = dBodyCreate(world_);
    dMass m;
    dMassSetSphereTotal(&m, mass_kg, radius_m);
    dBodySetMass(body_[i], &m);
    dBodySetPosition(body_[i], pos.x, pos.z, 0.0);
    geom_[i] = dCreateSphere(space_, radius_m);
    dGeomSetBody(geom_[i], body_[i]);
    dGeomSetCategoryBits(geom_[i], kSphereCategory);
    dGeomSetCollideBits(geom_[i], kSlopeCategory);
    plane2d_[i] = dJointCreatePlane2D(world_, nullptr);
    dJointAttach(plane2d_[i], body_[i], nullptr);
    dJointSetPlane2DAngleParam(plane2d_[i], dParamVel, 0.0);
    dJointSetPlane2DAngleParam(plane2d_[i], dParamFMax, dInfinity);
  }

  // One contact joint per body, made once with the body deep in the slope, and one step
  // of both steppers: allocates the joint group's arena and the working memory of both
  // steppers for the largest system this model has (2 bodies, 2 Plane2D, 2 contacts);
  // then the state is put back exactly.
  void prime_memory(const EngineSnapshot& s) {
    for (int pass = 0; pass < 2; ++pass) {
      for (int i = 0; i < 2; ++i) {
        dContact c = contact_[i];
        c.geom.pos[0] = c.geom.pos[1] = c.geom.pos[2] = 0.0;
        c.geom.normal[0] = slope_.normal.x;
        c.geom.normal[1] = slope_.normal.z;
        c.geom.normal[2] = 0.0;
        c.geom.depth = 0.0;
        c.geom.g1 = geom_[i];
        c.geom.g2 = plane_;
        const dJointID j = dJointCreateContact(world_, contacts_, &c);
        dJointAttach(j, body_[i], nullptr);
        dJointSetFeedback(j, &feedback_[i]);
      }
      if (pass == 0)
        dWorldStep(world_, dt_s_);
      else
        dWorldQuickStep(world_, dt_s_);
      dJointGroupEmpty(contacts_);
      restore(s);
    }
    feedback_[kBody] = feedback_[kFoot] = dJointFeedback{};
  }

  // dWorldQuickStep reorders its constraint rows with ODE's one global random generator
  // (CONSTRAINTS_REORDERING_METHOD = RANDOMLY in ODE 0.16). Each engine keeps its own
  // seed, so a QuickStep run does not depend on what other engines did, and save() /
  // restore() can carry it; the caller holds the lock, which makes the seed swap atomic
  // across threads.
  void quick_step() {
    dRandSetSeed(quickstep_seed_);
    dWorldQuickStep(world_, dt_s_);
    quickstep_seed_ = dRandGetSeed();
  }

  static void near_callback(void* data, dGeomID o1, dGeomID o2) {
    auto* self = static_cast<OdeEngine*>(data);
    const dGeomID sphere = o1 == self->plane_ ? o2 : o1;
    const int i = sphere == self->geom_[kBody] ? kBody : kFoot;
    dContact& c = self->contact_[i];
    // Always (sphere, plane): the normal then points out of the slope, into the sphere.
    if (dCollide(sphere, self->plane_, 1, &c.geom, sizeof(dContact)) == 0) return;
    const dJointID j = dJointCreateContact(self->world_, self->contacts_, &c);
    dJointAttach(j, self->body_[i], nullptr);
    dJointSetFeedback(j, &self->feedback_[i]);
    self->touching_[i] = true;
  }

  double normal_component(const dJointFeedback& fb) const {
    return fb.f1[0] * slope_.normal.x + fb.f1[1] * slope_.normal.z;
  }

  Vec2 foot_pos() const {
    const dReal* p = dBodyGetPosition(body_[kFoot]);
    return {p[0], p[1]};
  }

  HopperState state() const {
    const dReal* bp = dBodyGetPosition(body_[kBody]);
    const dReal* bv = dBodyGetLinearVel(body_[kBody]);
    const dReal* fp = dBodyGetPosition(body_[kFoot]);
    const dReal* fv = dBodyGetLinearVel(body_[kFoot]);
    return {{bp[0], bp[1]}, {bv[0], bv[1]}, {fp[0], fp[1]}, {fv[0], fv[1]}};
  }

  OdeLibrary library_;  // first member: ODE is initialised before and closed after the rest
  OdeFault fault_;
  ModelPtr model_;
  const HopperDef& hopper_;
  const Slope& slope_;
  double dt_s_;
  OdeOptions opt_;
  double mu_;
  double restitution_;

  dWorldID world_ = nullptr;
  dThreadingImplementationID threading_ = nullptr;
  dSpaceID space_ = nullptr;
  dGeomID plane_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dBodyID body_[2] = {nullptr, nullptr};
  dGeomID geom_[2] = {nullptr, nullptr};
  dJointID plane2d_[2] = {nullptr, nullptr};
  dContact contact_[2] = {};
  dJointFeedback feedback_[2] = {};
  bool touching_[2] = {false, false};

  double foot_normal_N_ = 0.0;  // ground on foot along n, over the last step
  bool body_touched_ = false;
  long long sample_ = 0;
  double time_s_ = 0.0;
  unsigned long quickstep_seed_ = 0;  // ODE's generator is 32-bit: exact in a double
};

}  // namespace

EngineCapabilities ode_engine_capabilities() {
  // Restitution: dContactBounce with bounce_vel 0.
  return {Integrator::semi_implicit_euler, FrictionModel::single_coulomb, true, ""};
}

std::unique_ptr<Engine> make_ode_engine(ModelPtr model) { return std::make_unique<OdeEngine>(std::move(model)); }

}  // namespace hopslope

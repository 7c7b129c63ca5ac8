#pragma once
// The hopper's scene in Bullet, built once here for the adapter (bullet_engine.cpp) and its
// raw benchmark loop (bullet_raw_bench.cpp): the option table, the world with its solver
// settings, the two spheres and the plane, the priming step. Private to engines/bullet/.
//
// Two rigid spheres, rotation locked (setAngularFactor(0)), on a static plane
// (btStaticPlaneShape, normal n of the slope, constant 0). A planar run locks y
// (setLinearFactor(1,0,1)); a run in space (Model::three_d()) does not, and friction acts
// in the slope's plane along Bullet's two lateral friction directions. The leg is not a Bullet joint: its forces are
// applied with applyCentralForce() before each step (Bullet adds gravity in applyGravity()
// and clears all forces after every stepSimulation(), in clearForces()). One sample =
// stepSimulation(dt, 0): exactly one internal step of dt, no sub-stepping, no
// interpolation; Bullet integrates semi-implicit Euler. ENGINE.md documents every setting.
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <new>

#include "bullet_solver.hpp"
#include "hopslope/rigid_engine.hpp"

namespace hopslope::bullet {

static_assert(sizeof(btScalar) == sizeof(double), "the bullet adapter needs Bullet's double-precision build");

// Every engine option (ENGINE.md says why each default).
inline constexpr OptionSpec kOptions[] = {
    kUseKineticMu,
    {"solver_iterations", 10, 1, 1000, OptionType::integer, "", "sequential impulse iterations"},
    {"erp", 0.2, 0, 1, OptionType::number, "", "m_erp and m_erp2 (contact position correction per step)"},
    {"split_impulse", 1, 0, 1, OptionType::flag, "", "position correction without added velocity"},
    {"split_threshold_m", 0, -1, 0, OptionType::number, "m",
     "penetrations deeper than this use split impulse, shallower use Baumgarte"},
    {"warmstart_factor", 0.85, 0, 1, OptionType::number, "",
     "m_warmstartingFactor: share of last step's impulse applied first (0 = no warm start)"},
    {"friction_directions", 2, 1, 2, OptionType::integer, "",
     "2: SOLVER_USE_2_FRICTION_DIRECTIONS (friction along the slope even at zero slip)"},
    {"margin_m", 0, 0, 0.04, OptionType::number, "m", "shape margins (no effect on sphere-plane; spheres use radius)"},
    {"breaking_threshold_m", 1e-4, 0, 0.1, OptionType::number, "m",
     "contact breaking threshold: contacts within this gap are kept (speculative)"},
    {"processing_threshold_m", 1e-4, 0, 0.1, OptionType::number, "m", "contacts with gap above this are not solved"},
    {"arrival_friction_cap", 1, 0, 1, OptionType::flag, "",
     "1: a speculative point arriving from flight (gap > 0, no impulse last step) gets friction "
     "min(mu, |v_t|/|v_n|) for that step, so a landing inside the cone stops where its path meets "
     "the slope; 0: mu (Bullet's)"},
};

// Bullet allocates through process-wide function pointers and uses the result unchecked.
// They are pointed, once, at malloc and free with a failed allocation thrown as
// std::bad_alloc: the tools report it and exit 1.
inline void* checked_alloc(size_t size) {
  void* p = std::malloc(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
inline void checked_free(void* p) { std::free(p); }
struct CheckedAllocation {
  CheckedAllocation() {
    static std::once_flag once;
    std::call_once(once, [] { btAlignedAllocSetCustom(&checked_alloc, &checked_free); });
  }
};

// Sets the contact thresholds on every manifold it creates, instead of Bullet's
// process-wide gContactBreakingThreshold (0.02 m by default).
class ThresholdDispatcher final : public btCollisionDispatcher {
 public:
  ThresholdDispatcher(btCollisionConfiguration* c, btScalar breaking_m, btScalar processing_m)
      : btCollisionDispatcher(c), breaking_m_(breaking_m), processing_m_(processing_m) {}
  btPersistentManifold* getNewManifold(const btCollisionObject* b0, const btCollisionObject* b1) override {
    btPersistentManifold* m = btCollisionDispatcher::getNewManifold(b0, b1);
    m->setContactBreakingThreshold(breaking_m_);
    m->setContactProcessingThreshold(processing_m_);
    return m;
  }

 private:
  btScalar breaking_m_;
  btScalar processing_m_;
};

inline btVector3 inertia(const btCollisionShape& shape, double mass) {
  btVector3 i(0.0, 0.0, 0.0);
  shape.calculateLocalInertia(mass, i);
  return i;
}

// Filter groups: body and foot collide with the ground only (the leg is not a contact).
constexpr int kGroupGround = 1, kGroupBody = 2, kGroupFoot = 4;

class Scene {
 public:
  Scene(const Model& m, const EngineOptions& o, double mu)
      : hopper_(m.hopper()),
        slope_(m.slope()),
        dt_s_(m.dt_s()),
        three_d_(m.three_d()),
        processing_m_(o.number("processing_threshold_m")),
        dispatcher(&config_, o.number("breaking_threshold_m"), processing_m_),
        solver_(o.flag("arrival_friction_cap")),
        plane_shape_(btVector3(x_of(slope_.normal), three_d_ ? y_of(slope_.normal) : 0.0, z_of(slope_.normal)), 0.0),
        body_shape_(hopper_.body_radius_m),
        foot_shape_(hopper_.foot_radius_m),
        ground_(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &plane_shape_)),
        body(btRigidBody::btRigidBodyConstructionInfo(hopper_.body_mass_kg, nullptr, &body_shape_,
                                                      inertia(body_shape_, hopper_.body_mass_kg))),
        foot(btRigidBody::btRigidBodyConstructionInfo(hopper_.foot_mass_kg, nullptr, &foot_shape_,
                                                      inertia(foot_shape_, hopper_.foot_mass_kg))),
        world(&dispatcher, &broadphase_, &solver_, &config_) {
    world.setGravity(btVector3(0.0, 0.0, -m.gravity_m_s2()));
    btContactSolverInfo& info = world.getSolverInfo();
    info.m_numIterations = o.integer("solver_iterations");
    info.m_erp = info.m_erp2 = o.number("erp");
    info.m_splitImpulse = o.flag("split_impulse") ? 1 : 0;
    info.m_splitImpulsePenetrationThreshold = o.number("split_threshold_m");
    info.m_warmstartingFactor = o.number("warmstart_factor");
    // SOLVER_USE_WARMSTARTING stays on: without it Bullet does not write the solved impulses
    // back to the manifold points, and stance detection reads them.
    info.m_solverMode = SOLVER_SIMD | SOLVER_USE_WARMSTARTING |
                        (o.integer("friction_directions") == 2 ? SOLVER_USE_2_FRICTION_DIRECTIONS : 0);
    info.m_globalCfm = 0.0;
    info.m_linearSlop = 0.0;
    // The plane's margin is not used by the convex-plane algorithm, and a btSphereShape
    // always reports its radius as its margin; margin_m is applied anyway (ENGINE.md).
    for (btCollisionShape* s : {static_cast<btCollisionShape*>(&plane_shape_), static_cast<btCollisionShape*>(&body_shape_),
                                static_cast<btCollisionShape*>(&foot_shape_)})
      s->setMargin(o.number("margin_m"));
    // Friction and restitution combine as products (btManifoldResult): ground 1 x foot mu.
    ground_.setFriction(1.0);
    ground_.setRestitution(0.0);
    ground_.setContactProcessingThreshold(processing_m_);
    for (btRigidBody* rb : {&body, &foot}) {
      rb->setFriction(mu);
      rb->setRestitution(0.0);
      rb->setRollingFriction(0.0);
      rb->setSpinningFriction(0.0);
      rb->setDamping(0.0, 0.0);
      rb->setAngularFactor(0.0);
      rb->setLinearFactor(btVector3(1.0, three_d_ ? 1.0 : 0.0, 1.0));
      rb->setActivationState(DISABLE_DEACTIVATION);
      rb->setContactProcessingThreshold(processing_m_);
    }
    world.addRigidBody(&ground_, kGroupGround, kGroupBody | kGroupFoot);
    world.addRigidBody(&body, kGroupBody, kGroupGround);
    world.addRigidBody(&foot, kGroupFoot, kGroupGround);
    // One step with both spheres resting on the plane, so that Bullet creates the pairs and
    // manifolds and grows its arrays here, not in a step; then the manifolds are cleared.
    const Vec3 normal = three_d_ ? slope_.normal : Vec3{x_of(slope_.normal), 0.0, z_of(slope_.normal)};
    place(body, (hopper_.body_radius_m * 0.999) * normal + slope_.from_h(1.0, 0.0, std::tan(slope_.phi_rad)), Vec3::Zero());
    place(foot, (hopper_.foot_radius_m * 0.999) * normal, Vec3::Zero());
    world.stepSimulation(dt_s_, 0);
    for (int i = 0; i < dispatcher.getNumManifolds(); ++i) dispatcher.getManifoldByIndexInternal(i)->clearManifold();
    set_state(m.start());
  }
  ~Scene() {
    world.removeRigidBody(&foot);
    world.removeRigidBody(&body);
    world.removeRigidBody(&ground_);
  }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // One sample: the leg's forces (added to gravity inside stepSimulation), one step of dt.
  void step(const InternalForces& f) {
    body.applyCentralForce(btVector3(x_of(f.on_body_N), three_d_ ? y_of(f.on_body_N) : 0.0, z_of(f.on_body_N)));
    foot.applyCentralForce(btVector3(x_of(f.on_foot_N), three_d_ ? y_of(f.on_foot_N) : 0.0, z_of(f.on_foot_N)));
    world.stepSimulation(dt_s_, 0);
  }

  HopperState state() const {
    const btVector3& pb = body.getWorldTransform().getOrigin();
    const btVector3& vb = body.getLinearVelocity();
    const btVector3& pf = foot.getWorldTransform().getOrigin();
    const btVector3& vf = foot.getLinearVelocity();
    return {Vec3{pb.x(), pb.y(), pb.z()}, Vec3{vb.x(), vb.y(), vb.z()}, Vec3{pf.x(), pf.y(), pf.z()}, Vec3{vf.x(), vf.y(), vf.z()}};
  }

  void set_state(const HopperState& s) {
    place(body, s.body_pos_m, s.body_vel_m_s);
    place(foot, s.foot_pos_m, s.foot_vel_m_s);
  }

  // The Coulomb coefficient from the next step on: each sphere's friction (the product
  // rule with the ground's 1 makes it the combined one), and the points already in the
  // manifolds (btManifoldResult would recompute them on their next refresh anyway).
  void set_mu(double mu) {
    for (btRigidBody* rb : {&body, &foot}) {
      rb->setFriction(mu);
      btPersistentManifold* m = manifold_of(rb);
      for (int i = 0; m != nullptr && i < m->getNumContacts(); ++i) m->getContactPoint(i).m_combinedFriction = mu;
    }
  }

  // The contact manifold of `rb` with the ground (its only partner), or nullptr.
  btPersistentManifold* manifold_of(const btRigidBody* rb) const {
    for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
      btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
      if (m->getBody0() == rb || m->getBody1() == rb) return m;
    }
    return nullptr;
  }

  // Normal impulse of the ground on `rb` in the last step: the sum over the points of its
  // manifold that the solver processed (gap <= processing threshold).
  double contact_impulse(const btRigidBody* rb) const {
    const btPersistentManifold* m = manifold_of(rb);
    double sum = 0.0;
    for (int i = 0; m != nullptr && i < m->getNumContacts(); ++i) {
      const btManifoldPoint& p = m->getContactPoint(i);
      if (p.getDistance() <= m->getContactProcessingThreshold()) sum += p.getAppliedImpulse();
    }
    return sum;
  }

 private:
  static void place(btRigidBody& rb, const Vec3& p, const Vec3& v) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(x_of(p), y_of(p), z_of(p)));
    rb.setWorldTransform(t);
    rb.setInterpolationWorldTransform(t);
    rb.setLinearVelocity(btVector3(x_of(v), y_of(v), z_of(v)));
    rb.setInterpolationLinearVelocity(btVector3(x_of(v), y_of(v), z_of(v)));
    rb.setAngularVelocity(btVector3(0.0, 0.0, 0.0));
    rb.setInterpolationAngularVelocity(btVector3(0.0, 0.0, 0.0));
    rb.clearForces();
  }

  CheckedAllocation checked_allocation_;  // first: before any Bullet object
  const HopperDef& hopper_;
  Slope slope_;
  double dt_s_;
  bool three_d_;  // y free, the plane's normal in space
  double processing_m_;
  // Bullet objects; the world is declared last so that it is destroyed first.
  btDefaultCollisionConfiguration config_;

 public:
  mutable ThresholdDispatcher dispatcher;  // mutable: its manifold accessors are not const

 private:
  btDbvtBroadphase broadphase_;
  HopperSolver solver_;
  btStaticPlaneShape plane_shape_;
  btSphereShape body_shape_;
  btSphereShape foot_shape_;
  btRigidBody ground_;

 public:
  btRigidBody body;
  btRigidBody foot;
  btDiscreteDynamicsWorld world;
};

}  // namespace hopslope::bullet

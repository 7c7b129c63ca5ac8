#pragma once
// The sequential-impulse solver the Bullet adapter (bullet_engine.cpp) and its raw
// benchmark (bullet_raw_bench.cpp) both step with, so that the two build the same scene.
// Private to engines/bullet/: it includes Bullet's headers.
//
// Two additions to btSequentialImpulseConstraintSolver:
//
// 1. Its scratch pools are reserved up front, so that step() never grows them.
//
// 2. Arrival friction on a speculative contact (ENGINE.md, "Landing"). A contact point
//    whose gap d is still positive at the start of the step is solved so that the sphere
//    closes exactly d in this step: the normal row removes only |v_n| - d/dt of the
//    approach speed, applied for the whole step, though the sphere is in flight for the
//    first d/(|v_n| dt) of it. Bullet bounds the friction row by mu times that impulse,
//    so a landing inside the friction cone (|v_t| <= mu |v_n|) loses up to mu/tan(angle)
//    times more tangential than normal speed in that step: it stops uphill of where its
//    path meets the surface, by up to |v_t| dt (1 - |v_t|/(mu |v_n|)), an amount that
//    grows with mu. With the cap on, such a point's friction coefficient for this one
//    solve is min(mu, |v_t|/|v_n|): inside the cone the tangential and normal speeds are
//    then cut by the same factor, the sphere moves along its free-flight line to the
//    surface, and the next step (the point in contact, mu as set) removes the rest with
//    the same ratio, <= mu, so it sticks where it landed. Outside the cone the bound
//    stays mu. A point counts as arriving when its gap is > 0 and it had no normal
//    impulse in the last step; every other point keeps mu.
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>

namespace hopslope::bullet {

class HopperSolver final : public btSequentialImpulseConstraintSolver {
 public:
  explicit HopperSolver(bool cap_arrival_friction) : cap_arrival_friction_(cap_arrival_friction) {
    constexpr int kContacts = 2 * MANIFOLD_CACHE_SIZE;  // two manifolds of at most 4 points
    m_tmpSolverBodyPool.reserve(8);
    m_tmpSolverContactConstraintPool.reserve(kContacts);
    m_tmpSolverContactFrictionConstraintPool.reserve(2 * kContacts);
    m_tmpSolverContactRollingFrictionConstraintPool.reserve(3 * kContacts);
    m_tmpSolverNonContactConstraintPool.reserve(4);
    m_orderTmpConstraintPool.reserve(kContacts);
    m_orderNonContactConstraintPool.reserve(4);
    m_orderFrictionConstraintPool.reserve(2 * kContacts);
    m_tmpConstraintSizesPool.reserve(4);
  }

 protected:
  // Bullet's convertContacts() is this loop without the cap. convertContact() copies each
  // point's m_combinedFriction into its friction rows; the point gets its own value back
  // afterwards, so the manifold (and a snapshot of it) is as Bullet left it.
  void convertContacts(btPersistentManifold** manifolds, int count, const btContactSolverInfo& info) override {
    for (int i = 0; i < count; ++i) {
      btPersistentManifold* m = manifolds[i];
      std::array<btScalar, MANIFOLD_CACHE_SIZE> mu{};
      const int points = m->getNumContacts();
      for (int j = 0; j < points; ++j) {
        btManifoldPoint& cp = m->getContactPoint(j);
        mu[static_cast<std::size_t>(j)] = cp.m_combinedFriction;
        if (cap_arrival_friction_) cp.m_combinedFriction = arrival_friction(*m, cp);
      }
      convertContact(m, info);
      for (int j = 0; j < points; ++j) m->getContactPoint(j).m_combinedFriction = mu[static_cast<std::size_t>(j)];
    }
  }

 private:
  // The velocity the solver starts from at world point p of `o`: its solver body's
  // velocity plus this step's force impulse (btSolverBody::getVelocityInLocalPointNoDelta,
  // the same the contact rows use); 0 for the static plane.
  btVector3 start_velocity(const btCollisionObject* o, const btVector3& p) const {
    const btRigidBody* rb = btRigidBody::upcast(o);
    btVector3 v(0.0, 0.0, 0.0);
    if (rb == nullptr || rb->getInvMass() == btScalar(0) || rb->getCompanionId() < 0) return v;
    m_tmpSolverBodyPool[rb->getCompanionId()].getVelocityInLocalPointNoDelta(p - o->getWorldTransform().getOrigin(), v);
    return v;
  }

  btScalar arrival_friction(const btPersistentManifold& m, const btManifoldPoint& cp) const {
    const btScalar mu = cp.m_combinedFriction;
    if (!(cp.getDistance() > btScalar(0)) || cp.getAppliedImpulse() != btScalar(0)) return mu;
    const btVector3 v = start_velocity(m.getBody0(), cp.getPositionWorldOnA()) -
                        start_velocity(m.getBody1(), cp.getPositionWorldOnB());
    const btScalar vn = cp.m_normalWorldOnB.dot(v);  // < 0: approaching
    if (!(vn < btScalar(0))) return mu;
    const btScalar vt = (v - vn * cp.m_normalWorldOnB).length();
    return std::min(mu, vt / -vn);
  }

  bool cap_arrival_friction_;
};

}  // namespace hopslope::bullet

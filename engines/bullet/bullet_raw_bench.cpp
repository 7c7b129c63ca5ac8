// Adapter overhead, Bullet: the slope30 scene built and stepped straight against
// Bullet's API, the same scene as engines/bullet/bullet_engine.cpp with its default
// settings (same shapes, masses, filters, solver info, thresholds and priming step), so
// the final state must equal the adapter's bit for bit (counter same_state_as_adapter).
// The raw loop does what any user of Bullet must do for this hopper each sample: read
// the two positions, compute the leg spring (hopslope::internal_forces), apply the two
// forces and step, with the adapter's solver (bullet_solver.hpp: pools reserved up front,
// the arrival friction cap), which any user needs for the same results. What the adapter
// adds: the virtual call, the manifold scan for the
// stance impulse (foot and body) and the time bookkeeping.
#include <btBulletDynamicsCommon.h>

#include <cmath>

#include "bench_common.hpp"
#include "bullet_solver.hpp"

namespace hopslope::bench {
namespace {

class Dispatcher final : public btCollisionDispatcher {
 public:
  explicit Dispatcher(btCollisionConfiguration* c) : btCollisionDispatcher(c) {}
  btPersistentManifold* getNewManifold(const btCollisionObject* b0, const btCollisionObject* b1) override {
    btPersistentManifold* m = btCollisionDispatcher::getNewManifold(b0, b1);
    m->setContactBreakingThreshold(1e-4);
    m->setContactProcessingThreshold(1e-4);
    return m;
  }
};

btVector3 inertia(const btCollisionShape& s, double mass) {
  btVector3 i(0, 0, 0);
  s.calculateLocalInertia(mass, i);
  return i;
}

void place(btRigidBody& rb, Vec2 p) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(p.x, 0.0, p.z));
  rb.setWorldTransform(t);
  rb.setInterpolationWorldTransform(t);
  rb.setLinearVelocity(btVector3(0, 0, 0));
  rb.setInterpolationLinearVelocity(btVector3(0, 0, 0));
  rb.setAngularVelocity(btVector3(0, 0, 0));
  rb.setInterpolationAngularVelocity(btVector3(0, 0, 0));
  rb.clearForces();
}

HopperState raw_run(long long steps) {
  const Scenario sc = slope30("none");
  const HopperDef& h = sc.hopper;
  const Slope slope = Slope::from_degrees(sc.ground.slope_deg);
  const double dt = sc.sim.dt_s;
  btDefaultCollisionConfiguration config;
  Dispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  bullet::HopperSolver solver(/*cap_arrival_friction=*/true);  // the adapter's solver (bullet_solver.hpp)
  btStaticPlaneShape plane(btVector3(slope.normal.x, 0.0, slope.normal.z), 0.0);
  btSphereShape body_shape(h.body_radius_m), foot_shape(h.foot_radius_m);
  btRigidBody ground(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &plane));
  btRigidBody body(btRigidBody::btRigidBodyConstructionInfo(h.body_mass_kg, nullptr, &body_shape,
                                                            inertia(body_shape, h.body_mass_kg)));
  btRigidBody foot(btRigidBody::btRigidBodyConstructionInfo(h.foot_mass_kg, nullptr, &foot_shape,
                                                            inertia(foot_shape, h.foot_mass_kg)));
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -sc.sim.gravity_m_s2));
  btContactSolverInfo& info = world.getSolverInfo();
  info.m_numIterations = 10;
  info.m_erp = 0.2;
  info.m_erp2 = 0.2;
  info.m_splitImpulse = 1;
  info.m_splitImpulsePenetrationThreshold = 0.0;
  info.m_warmstartingFactor = 0.85;
  info.m_solverMode = SOLVER_SIMD | SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS;
  info.m_globalCfm = 0.0;
  info.m_linearSlop = 0.0;
  plane.setMargin(0.0);
  body_shape.setMargin(0.0);
  foot_shape.setMargin(0.0);
  ground.setFriction(1.0);
  ground.setRestitution(0.0);
  ground.setContactProcessingThreshold(1e-4);
  for (btRigidBody* rb : {&body, &foot}) {
    rb->setFriction(sc.ground.mu_static);
    rb->setRestitution(0.0);
    rb->setRollingFriction(0.0);
    rb->setSpinningFriction(0.0);
    rb->setDamping(0.0, 0.0);
    rb->setAngularFactor(0.0);
    rb->setLinearFactor(btVector3(1, 0, 1));
    rb->setActivationState(DISABLE_DEACTIVATION);
    rb->setContactProcessingThreshold(1e-4);
  }
  world.addRigidBody(&ground, 1, 2 | 4);
  world.addRigidBody(&body, 2, 1);
  world.addRigidBody(&foot, 4, 1);
  // The adapter's priming step (both spheres resting on the plane), then the start.
  place(body, (h.body_radius_m * 0.999) * slope.normal + Vec2{1.0, std::tan(slope.phi_rad)});
  place(foot, (h.foot_radius_m * 0.999) * slope.normal);
  world.stepSimulation(dt, 0);
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) dispatcher.getManifoldByIndexInternal(i)->clearManifold();
  const HopperState s0 = initial_state(sc);
  place(body, s0.body_pos_m);
  place(foot, s0.foot_pos_m);

  HopperState s{};
  for (long long n = 0; n < steps; ++n) {
    const btVector3& pb = body.getWorldTransform().getOrigin();
    const btVector3& pf = foot.getWorldTransform().getOrigin();
    s.body_pos_m = {pb.x(), pb.z()};
    s.foot_pos_m = {pf.x(), pf.z()};
    const InternalForces f = internal_forces(h, s, Actuation{});
    body.applyCentralForce(btVector3(f.on_body_N.x, 0.0, f.on_body_N.z));
    foot.applyCentralForce(btVector3(f.on_foot_N.x, 0.0, f.on_foot_N.z));
    world.stepSimulation(dt, 0);
  }
  const btVector3& pb = body.getWorldTransform().getOrigin();
  const btVector3& vb = body.getLinearVelocity();
  const btVector3& pf = foot.getWorldTransform().getOrigin();
  const btVector3& vf = foot.getLinearVelocity();
  HopperState out{{pb.x(), pb.z()}, {vb.x(), vb.z()}, {pf.x(), pf.z()}, {vf.x(), vf.z()}};
  world.removeRigidBody(&foot);
  world.removeRigidBody(&body);
  world.removeRigidBody(&ground);
  return out;
}

void raw_bench(benchmark::State& state, long long steps) {
  HopperState last{};
  for (auto _ : state) last = raw_run(steps);
  set_rate_counters(state, static_cast<double>(steps) * static_cast<double>(state.iterations()), 5e-6);
  check_same_state(state, "bullet", steps, last);
}

}  // namespace

void register_raw_bullet() {
  benchmark::RegisterBenchmark("overhead/bullet/raw/flight", raw_bench, kFlightSteps)->Unit(benchmark::kMillisecond)->MinTime(0.3);
  benchmark::RegisterBenchmark("overhead/bullet/raw/mixed", raw_bench, kMixedSteps)->Unit(benchmark::kMillisecond)->MinTime(0.3);
  register_interface_overhead("bullet");
}

}  // namespace hopslope::bench

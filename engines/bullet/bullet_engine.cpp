// The hopper in Bullet Physics 3 (double precision), behind the Engine interface.
//
// Two rigid spheres (body r = 0.01 m, foot r = 0.005 m), rotation locked
// (setAngularFactor(0)) and y locked (setLinearFactor(1,0,1)), on a static plane
// (btStaticPlaneShape, normal n = (-sin phi, 0, cos phi), constant 0). The leg is not a
// Bullet joint: spring and actuator come from hopslope::internal_forces() on the state at
// the start of the sample and are applied with applyCentralForce() before each step
// (Bullet adds gravity in applyGravity() and clears all forces after every
// stepSimulation() call, in clearForces()). One sample = stepSimulation(dt, 0):
// maxSubSteps = 0 makes Bullet take exactly one internal step of dt, with no fixed
// 1/60 s sub-stepping and no interpolation. Bullet integrates with semi-implicit
// (symplectic) Euler: v += a dt, then r += v_new dt. The solver is HopperSolver
// (bullet_solver.hpp): Bullet's sequential impulse with its pools reserved and the arrival
// friction cap on speculative landings. ENGINE.md documents every setting.
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <type_traits>
#include <utility>

#include "bullet_solver.hpp"
#include "hopslope/engine.hpp"

namespace hopslope {
namespace {

static_assert(sizeof(btScalar) == sizeof(double), "the bullet adapter needs Bullet's double-precision build");

constexpr std::string_view kPrefix = "bullet";

// Every engine option, with its default. See ENGINE.md for why each value.
struct BulletSettings {
  bool use_kinetic_mu = false;
  int solver_iterations = 10;          // btContactSolverInfo::m_numIterations
  double erp = 0.2;                    // m_erp and m_erp2 (contacts use m_erp2)
  bool split_impulse = true;           // m_splitImpulse
  double split_threshold_m = 0.0;      // m_splitImpulsePenetrationThreshold: split below this
  double warmstart_factor = 0.85;      // m_warmstartingFactor (0: no warm start)
  int friction_directions = 2;         // 2: SOLVER_USE_2_FRICTION_DIRECTIONS
  double margin_m = 0.0;               // collision margin of the plane and the spheres
  double breaking_threshold_m = 1e-4;  // manifold contact breaking threshold
  double processing_threshold_m = 1e-4;  // manifold/body contact processing threshold
  bool arrival_friction_cap = true;    // HopperSolver: friction of an arriving speculative point
};

BulletSettings read_settings(const Model& sc) {
  check_engine_options(sc, kPrefix,
                       {"use_kinetic_mu", "solver_iterations", "erp", "split_impulse", "split_threshold_m",
                        "warmstart_factor", "friction_directions", "margin_m",
                        "breaking_threshold_m", "processing_threshold_m", "arrival_friction_cap"});
  BulletSettings s;
  auto flag = [&](std::string_view key, bool fallback) {
    const double v = engine_option(sc, kPrefix, key, fallback ? 1.0 : 0.0);
    if (v != 0.0 && v != 1.0) throw ParamError("bullet." + std::string(key), "must be 0 or 1");
    return v != 0.0;
  };
  auto number = [&](std::string_view key, double fallback, double lo, double hi) {
    const double v = engine_option(sc, kPrefix, key, fallback);
    if (!(v >= lo && v <= hi)) {
      throw ParamError("bullet." + std::string(key),
                       "must be in [" + format_double(lo) + ", " + format_double(hi) + "]");
    }
    return v;
  };
  auto integer = [&](std::string_view key, int fallback, int lo, int hi) {
    const double v = number(key, fallback, lo, hi);
    if (v != std::floor(v)) throw ParamError("bullet." + std::string(key), "must be an integer");
    return static_cast<int>(v);
  };
  s.use_kinetic_mu = flag("use_kinetic_mu", s.use_kinetic_mu);
  s.solver_iterations = integer("solver_iterations", s.solver_iterations, 1, 1000);
  s.erp = number("erp", s.erp, 0.0, 1.0);
  s.split_impulse = flag("split_impulse", s.split_impulse);
  s.split_threshold_m = number("split_threshold_m", s.split_threshold_m, -1.0, 0.0);
  s.warmstart_factor = number("warmstart_factor", s.warmstart_factor, 0.0, 1.0);
  s.friction_directions = integer("friction_directions", s.friction_directions, 1, 2);
  s.margin_m = number("margin_m", s.margin_m, 0.0, 0.04);
  s.breaking_threshold_m = number("breaking_threshold_m", s.breaking_threshold_m, 0.0, 0.1);
  s.processing_threshold_m = number("processing_threshold_m", s.processing_threshold_m, 0.0, 0.1);
  s.arrival_friction_cap = flag("arrival_friction_cap", s.arrival_friction_cap);
  return s;
}

// Sets our contact breaking/processing thresholds on every manifold it creates, instead
// of Bullet's process-wide global gContactBreakingThreshold (0.02 m by default).
class ThresholdDispatcher final : public btCollisionDispatcher {
 public:
  ThresholdDispatcher(btCollisionConfiguration* config, btScalar breaking_m, btScalar processing_m)
      : btCollisionDispatcher(config), breaking_m_(breaking_m), processing_m_(processing_m) {}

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

// Filter groups: body and foot collide with the ground only (the leg is not a contact).
constexpr int kGroupGround = 1;
constexpr int kGroupBody = 2;
constexpr int kGroupFoot = 4;

// Manifold points are plain data (vectors, scalars, ints and a null user pointer), so a
// snapshot copies them bytewise into doubles.
static_assert(std::is_trivially_copyable_v<btManifoldPoint>);
constexpr std::size_t kPointDoubles = (sizeof(btManifoldPoint) + sizeof(double) - 1) / sizeof(double);
constexpr std::size_t kStateDoubles = 11;  // 8 kinematics, 2 impulses, sample count

// Bullet allocates through process-wide function pointers and uses the result unchecked
// (out of memory, a null pointer crashes it). They are pointed, once, at malloc and free
// with a failed allocation thrown as std::bad_alloc: the tools report it and exit 1.
void* bullet_alloc(size_t size) {
  void* p = std::malloc(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void bullet_free(void* p) { std::free(p); }
struct CheckedBulletAllocation {
  CheckedBulletAllocation() {
    static std::once_flag once;
    std::call_once(once, [] { btAlignedAllocSetCustom(&bullet_alloc, &bullet_free); });
  }
};

class BulletEngine final : public Engine {
 public:
  explicit BulletEngine(ModelPtr model)
      : model_(std::move(model)),
        set_(read_settings(*model_)),
        hopper_(model_->hopper()),
        slope_(model_->slope()),
        dt_s_(model_->dt_s()),
        dispatcher_(&config_, set_.breaking_threshold_m, set_.processing_threshold_m),
        solver_(set_.arrival_friction_cap),
        plane_shape_(btVector3(slope_.normal.x, 0.0, slope_.normal.z), 0.0),
        body_shape_(hopper_.body_radius_m),
        foot_shape_(hopper_.foot_radius_m),
        ground_(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &plane_shape_)),
        body_(btRigidBody::btRigidBodyConstructionInfo(hopper_.body_mass_kg, nullptr, &body_shape_,
                                                       inertia(body_shape_, hopper_.body_mass_kg))),
        foot_(btRigidBody::btRigidBodyConstructionInfo(hopper_.foot_mass_kg, nullptr, &foot_shape_,
                                                       inertia(foot_shape_, hopper_.foot_mass_kg))),
        world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    mu_ = set_.use_kinetic_mu ? model_->ground().mu_kinetic : model_->ground().mu_static;

    world_.setGravity(btVector3(0.0, 0.0, -model_->gravity_m_s2()));
    btContactSolverInfo& info = world_.getSolverInfo();
    info.m_numIterations = set_.solver_iterations;
    info.m_erp = set_.erp;
    info.m_erp2 = set_.erp;
    info.m_splitImpulse = set_.split_impulse ? 1 : 0;
    info.m_splitImpulsePenetrationThreshold = set_.split_threshold_m;
    info.m_warmstartingFactor = set_.warmstart_factor;
    // SOLVER_USE_WARMSTARTING stays on: without it Bullet does not write the solved impulses
    // back to the manifold points (solveGroupCacheFriendlyFinish), and stance detection
    // reads them. warmstart_factor = 0 switches warm starting off while keeping them.
    info.m_solverMode = SOLVER_SIMD | SOLVER_USE_WARMSTARTING |
                        (set_.friction_directions == 2 ? SOLVER_USE_2_FRICTION_DIRECTIONS : 0);
    info.m_globalCfm = 0.0;
    info.m_linearSlop = 0.0;

    // The plane's margin is not used by the convex-plane algorithm, and a btSphereShape
    // always reports its radius as its margin; margin_m is applied anyway (ENGINE.md).
    plane_shape_.setMargin(set_.margin_m);
    body_shape_.setMargin(set_.margin_m);
    foot_shape_.setMargin(set_.margin_m);

    // Friction and restitution combine as products (btManifoldResult): ground 1 x foot mu.
    ground_.setFriction(1.0);
    ground_.setRestitution(0.0);
    ground_.setContactProcessingThreshold(set_.processing_threshold_m);
    setup_dynamic(body_, mu_);
    setup_dynamic(foot_, mu_);

    world_.addRigidBody(&ground_, kGroupGround, kGroupBody | kGroupFoot);
    world_.addRigidBody(&body_, kGroupBody, kGroupGround);
    world_.addRigidBody(&foot_, kGroupFoot, kGroupGround);

    prime();
    set_state(model_->start());
  }

  ~BulletEngine() override {
    world_.removeRigidBody(&foot_);
    world_.removeRigidBody(&body_);
    world_.removeRigidBody(&ground_);
  }

  BulletEngine(const BulletEngine&) = delete;
  BulletEngine& operator=(const BulletEngine&) = delete;

  std::string_view name() const override { return "bullet"; }

  void step(const Actuation& act) override {
    const InternalForces f = internal_forces(hopper_, state(), act);
    // Added to gravity (applyGravity) inside stepSimulation; cleared again at its end.
    body_.applyCentralForce(btVector3(f.on_body_N.x, 0.0, f.on_body_N.z));
    foot_.applyCentralForce(btVector3(f.on_foot_N.x, 0.0, f.on_foot_N.z));
    world_.stepSimulation(dt_s_, 0);
    foot_impulse_ = contact_impulse(&foot_);
    body_impulse_ = contact_impulse(&body_);
    ++sample_;
    time_s_ = static_cast<double>(sample_) * dt_s_;
  }

  Observation observe() const override {
    return {time_s_, state(), foot_impulse_ > 0.0 ? ContactPhase::stance : ContactPhase::flight};
  }

  ContactReport contact() const override {
    const HopperState s = state();
    ContactReport r;
    r.normal_force_N = foot_impulse_ / dt_s_;
    const double c = slope_.clearance(s.foot_pos_m, hopper_.foot_radius_m);
    r.penetration_m = c < 0.0 ? -c : 0.0;
    r.body_touched_ground =
        body_impulse_ > 0.0 || slope_.clearance(s.body_pos_m, hopper_.body_radius_m) <= 0.0;
    return r;
  }

  // Restores positions, velocities, time, the last step's contact impulses and the
  // contact manifolds of both spheres (points, distances, friction directions and the
  // applied impulses that warm-start the next solve), so a restored run continues
  // bit-for-bit. Not restored: the broadphase tree's internal layout (it does not
  // change results: the plane's AABB is infinite, both pairs always exist).
  EngineSnapshot save() const override {
    EngineSnapshot snap;
    snap.time_s = time_s_;
    const HopperState s = state();
    snap.data = {s.body_pos_m.x, s.body_pos_m.z, s.body_vel_m_s.x, s.body_vel_m_s.z,
                 s.foot_pos_m.x, s.foot_pos_m.z, s.foot_vel_m_s.x, s.foot_vel_m_s.z,
                 foot_impulse_,  body_impulse_,  static_cast<double>(sample_)};
    for (const btRigidBody* rb : {&body_, &foot_}) {
      const btPersistentManifold* m = manifold_of(rb);
      const int n = m != nullptr ? m->getNumContacts() : 0;
      snap.data.push_back(n);
      for (int i = 0; i < n; ++i) {
        const std::size_t at = snap.data.size();
        snap.data.resize(at + kPointDoubles, 0.0);
        std::memcpy(&snap.data[at], &m->getContactPoint(i), sizeof(btManifoldPoint));
      }
    }
    return snap;
  }

  void restore(const EngineSnapshot& snap) override {
    const auto& d = snap.data;
    if (d.size() < kStateDoubles + 2) throw ParamError("snapshot", "not a bullet snapshot");
    set_state({{d[0], d[1]}, {d[2], d[3]}, {d[4], d[5]}, {d[6], d[7]}});
    foot_impulse_ = d[8];
    body_impulse_ = d[9];
    sample_ = static_cast<long long>(d[10]);
    time_s_ = snap.time_s;
    std::size_t at = kStateDoubles;
    for (const btRigidBody* rb : {&body_, &foot_}) {
      btPersistentManifold* m = manifold_of(rb);
      const int n = static_cast<int>(d.at(at++));
      if (m == nullptr) {
        if (n != 0) throw ParamError("snapshot", "bullet contact manifold missing");
        continue;
      }
      if (at + static_cast<std::size_t>(n) * kPointDoubles > d.size()) {
        throw ParamError("snapshot", "truncated bullet snapshot");
      }
      m->clearManifold();
      for (int i = 0; i < n; ++i, at += kPointDoubles) {
        btManifoldPoint pt;
        std::memcpy(static_cast<void*>(&pt), &d[at], sizeof(btManifoldPoint));
        pt.m_userPersistentData = nullptr;
        m->addManifoldPoint(pt);
      }
    }
  }

  std::vector<EngineSetting> settings() const override {
    const auto b = [](bool v) { return std::string(v ? "1" : "0"); };
    const auto num = [](double v) { return format_double(v); };
    return {
        {"bullet.version", std::to_string(btGetVersion()), "Bullet SDK, double precision (BT_USE_DOUBLE_PRECISION)"},
        {"bullet.step", "stepSimulation(dt, 0)", "maxSubSteps = 0: exactly one internal step of dt per sample"},
        {"bullet.integrator", "semi-implicit Euler", "Bullet's: v += a dt, then r += v dt (core default is eq. 1)"},
        {"bullet.shapes", "btSphereShape body/foot, btStaticPlaneShape ground (constant 0)",
         "rotation locked (angular factor 0), y locked (linear factor 1,0,1)"},
        {"bullet.use_kinetic_mu", b(set_.use_kinetic_mu), "0: mu_static, 1: mu_kinetic"},
        {"bullet.mu", num(mu_), "combined friction = foot mu x ground 1 (product rule)"},
        {"bullet.restitution", "0", "product of body and ground restitution, both 0"},
        {"bullet.solver_iterations", std::to_string(set_.solver_iterations), "sequential impulse iterations"},
        {"bullet.erp", num(set_.erp), "m_erp and m_erp2 (contact position correction per step)"},
        {"bullet.split_impulse", b(set_.split_impulse), "position correction without added velocity"},
        {"bullet.split_threshold_m", num(set_.split_threshold_m),
         "penetrations deeper than this use split impulse, shallower use Baumgarte"},
        {"bullet.warmstart_factor", num(set_.warmstart_factor),
         "m_warmstartingFactor: share of last step's impulse applied first (0 = no warm start)"},
        {"bullet.friction_directions", std::to_string(set_.friction_directions),
         "2: SOLVER_USE_2_FRICTION_DIRECTIONS (friction along the slope even at zero slip)"},
        {"bullet.margin_m", num(set_.margin_m), "shape margins (no effect on sphere-plane; spheres use radius)"},
        {"bullet.breaking_threshold_m", num(set_.breaking_threshold_m),
         "contact breaking threshold: contacts within this gap are kept (speculative)"},
        {"bullet.processing_threshold_m", num(set_.processing_threshold_m),
         "contacts with gap above this are not solved"},
        {"bullet.arrival_friction_cap", b(set_.arrival_friction_cap),
         "1: a speculative point arriving from flight (gap > 0, no impulse last step) gets friction "
         "min(mu, |v_t|/|v_n|) for that step, so a landing inside the cone stops where its path meets "
         "the slope; 0: mu (Bullet's)"},
        {"bullet.deactivation", "disabled", "DISABLE_DEACTIVATION on both spheres"},
        {"bullet.damping", "0", "linear and angular damping"},
        {"bullet.global_cfm", "0", "hard contact"},
        {"bullet.stance", "sum of btManifoldPoint::getAppliedImpulse() on the foot-plane manifold > 0",
         "normal_force_N = that sum / dt"},
    };
  }

 private:
  static btVector3 inertia(const btCollisionShape& shape, double mass) {
    btVector3 i(0.0, 0.0, 0.0);
    shape.calculateLocalInertia(mass, i);
    return i;
  }

  void setup_dynamic(btRigidBody& rb, double mu) {
    rb.setFriction(mu);
    rb.setRestitution(0.0);
    rb.setRollingFriction(0.0);
    rb.setSpinningFriction(0.0);
    rb.setDamping(0.0, 0.0);
    rb.setAngularFactor(0.0);
    rb.setLinearFactor(btVector3(1.0, 0.0, 1.0));
    rb.setActivationState(DISABLE_DEACTIVATION);
    rb.setContactProcessingThreshold(set_.processing_threshold_m);
  }

  HopperState state() const {
    const btVector3& pb = body_.getWorldTransform().getOrigin();
    const btVector3& vb = body_.getLinearVelocity();
    const btVector3& pf = foot_.getWorldTransform().getOrigin();
    const btVector3& vf = foot_.getLinearVelocity();
    return {{pb.x(), pb.z()}, {vb.x(), vb.z()}, {pf.x(), pf.z()}, {vf.x(), vf.z()}};
  }

  static void place(btRigidBody& rb, Vec2 p, Vec2 v) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(p.x, 0.0, p.z));
    rb.setWorldTransform(t);
    rb.setInterpolationWorldTransform(t);
    rb.setLinearVelocity(btVector3(v.x, 0.0, v.z));
    rb.setInterpolationLinearVelocity(btVector3(v.x, 0.0, v.z));
    rb.setAngularVelocity(btVector3(0.0, 0.0, 0.0));
    rb.setInterpolationAngularVelocity(btVector3(0.0, 0.0, 0.0));
    rb.clearForces();
  }

  void set_state(const HopperState& s) {
    place(body_, s.body_pos_m, s.body_vel_m_s);
    place(foot_, s.foot_pos_m, s.foot_vel_m_s);
  }

  // The contact manifold of `rb` with the ground (its only partner), or nullptr.
  const btPersistentManifold* manifold_of(const btRigidBody* rb) const {
    const int n = dispatcher_.getNumManifolds();
    for (int i = 0; i < n; ++i) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(i);
      if (m->getBody0() == rb || m->getBody1() == rb) return m;
    }
    return nullptr;
  }
  btPersistentManifold* manifold_of(const btRigidBody* rb) {
    const int n = dispatcher_.getNumManifolds();
    for (int i = 0; i < n; ++i) {
      btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(i);
      if (m->getBody0() == rb || m->getBody1() == rb) return m;
    }
    return nullptr;
  }

  // Normal impulse the ground applied to `rb` in the last step: the sum over the points
  // of its manifold that the solver processed (gap <= processing threshold).
  double contact_impulse(const btRigidBody* rb) const {
    const btPersistentManifold* m = manifold_of(rb);
    if (m == nullptr) return 0.0;
    double sum = 0.0;
    for (int i = 0; i < m->getNumContacts(); ++i) {
      const btManifoldPoint& p = m->getContactPoint(i);
      if (p.getDistance() <= m->getContactProcessingThreshold()) sum += p.getAppliedImpulse();
    }
    return sum;
  }

  // Runs one step with both spheres resting on the plane, so that Bullet creates the
  // overlapping pairs and manifolds and grows its internal arrays here, not in step().
  // The caller then sets the real initial state; the manifolds are cleared.
  void prime() {
    const Vec2 n = slope_.normal;
    place(body_, (hopper_.body_radius_m * 0.999) * n + Vec2{1.0, std::tan(slope_.phi_rad)}, {});
    place(foot_, (hopper_.foot_radius_m * 0.999) * n, {});
    world_.stepSimulation(dt_s_, 0);
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i) dispatcher_.getManifoldByIndexInternal(i)->clearManifold();
    foot_impulse_ = 0.0;
    body_impulse_ = 0.0;
  }

  CheckedBulletAllocation checked_allocation_;  // first: before any Bullet object
  ModelPtr model_;
  BulletSettings set_;
  const HopperDef& hopper_;
  const Slope& slope_;
  double dt_s_;
  double mu_ = 0.0;
  // Bullet objects; the world is declared last so that it is destroyed first.
  btDefaultCollisionConfiguration config_;
  ThresholdDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  bullet::HopperSolver solver_;
  btStaticPlaneShape plane_shape_;
  btSphereShape body_shape_;
  btSphereShape foot_shape_;
  btRigidBody ground_;
  btRigidBody body_;
  btRigidBody foot_;
  btDiscreteDynamicsWorld world_;
  // Last step's diagnostics and time.
  double foot_impulse_ = 0.0;
  double body_impulse_ = 0.0;
  long long sample_ = 0;
  double time_s_ = 0.0;
};

}  // namespace

EngineCapabilities bullet_engine_capabilities() {
  // Bullet's restitution acts only above m_restitutionVelocityThreshold and interacts
  // with speculative contacts; slope30 needs 0, so anything else is refused.
  return {Integrator::semi_implicit_euler, FrictionModel::single_coulomb, false,
          "the bullet adapter supports only 0 (plastic contact, like the core)"};
}

std::unique_ptr<Engine> make_bullet_engine(ModelPtr model) { return std::make_unique<BulletEngine>(std::move(model)); }

}  // namespace hopslope

// The hopper in Bullet Physics 3 (double precision), behind the Engine interface: the
// scene of bullet_scene.hpp on the rigid-engine base (rigid_engine.hpp). The solver is
// HopperSolver (bullet_solver.hpp): Bullet's sequential impulse with its pools reserved
// and the arrival friction cap on speculative landings. ENGINE.md documents every setting.
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "bullet_scene.hpp"

namespace hopslope {
namespace {

// Manifold points are plain data (vectors, scalars, ints and a null user pointer), so a
// snapshot copies them bytewise into doubles.
static_assert(std::is_trivially_copyable_v<btManifoldPoint>);
constexpr std::size_t kPointDoubles = (sizeof(btManifoldPoint) + sizeof(double) - 1) / sizeof(double);

class BulletEngine final : public RigidEngine {
 public:
  explicit BulletEngine(ModelPtr model)
      : RigidEngine("bullet", std::move(model), bullet::kOptions), scene_(this->model(), options(), mu()) {}

 private:
  HopperState read_state() const override { return scene_.state(); }

  bool advance(const InternalForces& f) override {
    scene_.step(f);
    // Stance: the solved normal impulse on the foot's manifold; the body touches when its
    // manifold carried an impulse or its sphere reaches the plane.
    const double foot = scene_.contact_impulse(&scene_.foot);
    const double body = scene_.contact_impulse(&scene_.body);
    const HopperState s = scene_.state();
    set_contact(foot / model().dt_s(),
                body > 0.0 || model().slope().clearance(s.body_pos_m, model().hopper().body_radius_m) <= 0.0);
    return true;
  }

  // Positions, velocities and the contact manifolds of both spheres (points, distances,
  // friction directions and the applied impulses that warm-start the next solve), so a
  // restored run continues bit-for-bit. Not restored: the broadphase tree's internal layout
  // (it does not change results: the plane's AABB is infinite, both pairs always exist).
  void save_state(SnapshotWriter& w) const override {
    const HopperState s = scene_.state();
    for (const Vec3* v : {&s.body_pos_m, &s.body_vel_m_s, &s.foot_pos_m, &s.foot_vel_m_s}) w.put({x_of(*v), y_of(*v), z_of(*v)});
    for (const btRigidBody* rb : {&scene_.body, &scene_.foot}) {
      const btPersistentManifold* m = scene_.manifold_of(rb);
      const int n = m != nullptr ? m->getNumContacts() : 0;
      w.put(n);
      for (int i = 0; i < n; ++i) std::memcpy(w.grow(kPointDoubles), &m->getContactPoint(i), sizeof(btManifoldPoint));
    }
  }

  void restore_state(SnapshotReader& r) override {
    const double* d = r.take(12);
    scene_.set_state({Vec3{d[0], d[1], d[2]}, Vec3{d[3], d[4], d[5]}, Vec3{d[6], d[7], d[8]}, Vec3{d[9], d[10], d[11]}});
    for (const btRigidBody* rb : {&scene_.body, &scene_.foot}) {
      btPersistentManifold* m = scene_.manifold_of(rb);
      const double n = r.next();
      if (!(n >= 0.0 && n <= MANIFOLD_CACHE_SIZE && n == static_cast<int>(n)))
        throw SnapshotError("bullet: bad manifold point count");
      if (m == nullptr && n != 0.0) throw SnapshotError("bullet: contact manifold missing");
      if (m == nullptr) continue;
      m->clearManifold();
      for (int i = 0; i < static_cast<int>(n); ++i) {
        btManifoldPoint pt;
        std::memcpy(static_cast<void*>(&pt), r.take(kPointDoubles), sizeof(btManifoldPoint));
        pt.m_userPersistentData = nullptr;
        m->addManifoldPoint(pt);
      }
    }
  }

  // btCollisionObject::setFriction on both spheres (the ground's is 1): btManifoldResult
  // recomputes every point's m_combinedFriction from them each time the collision pass
  // adds or refreshes it, so the next step's points, kept ones included, use the new mu.
  void set_mu(double mu) override { scene_.set_mu(mu); }

  std::vector<EngineSetting> facts() const override {
    return {
        {"bullet.version", std::to_string(btGetVersion()), "Bullet SDK, double precision (BT_USE_DOUBLE_PRECISION)"},
        {"bullet.step", "stepSimulation(dt, 0)", "maxSubSteps = 0: exactly one internal step of dt per sample"},
        {"bullet.integrator", "semi-implicit Euler", "Bullet's: v += a dt, then r += v dt (core default is eq. 1)"},
        {"bullet.shapes", "btSphereShape body/foot, btStaticPlaneShape ground (constant 0)",
         model().three_d() ? "rotation locked (angular factor 0), translation free in space (linear factor 1,1,1)"
                           : "rotation locked (angular factor 0), y locked (linear factor 1,0,1)"},
        {"bullet.friction_3d",
         model().three_d() ? "two lateral directions per contact point: along the slip (or btPlaneSpace1's basis at rest) and across it, each clamped to mu N separately (a box, not a circle, when friction_directions = 2)"
                           : "planar: friction along the slope only",
         "btSequentialImpulseConstraintSolver::convertContact"},
        {"bullet.mu", format_double(base_mu()), "combined friction = foot mu x ground 1 (product rule)"},
        {"bullet.restitution", "0", "product of body and ground restitution, both 0"},
        {"bullet.deactivation", "disabled", "DISABLE_DEACTIVATION on both spheres"},
        {"bullet.damping", "0", "linear and angular damping"},
        {"bullet.global_cfm", "0", "hard contact"},
        {"bullet.stance", "sum of btManifoldPoint::getAppliedImpulse() on the foot-plane manifold > 0",
         "normal_force_N = that sum / dt"},
    };
  }

  bullet::Scene scene_;
};

}  // namespace

EngineCapabilities bullet_engine_capabilities() {
  // Bullet's restitution acts only above m_restitutionVelocityThreshold and interacts
  // with speculative contacts; slope30 needs 0, so anything else is refused.
  return {Integrator::semi_implicit_euler, FrictionModel::single_coulomb, false,
          "the bullet adapter supports only 0 (plastic contact, like the core)", true};
}

std::span<const OptionSpec> bullet_engine_options() { return bullet::kOptions; }

std::unique_ptr<Engine> make_bullet_engine(ModelPtr model) { return std::make_unique<BulletEngine>(std::move(model)); }

}  // namespace hopslope

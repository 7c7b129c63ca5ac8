// The hopper in DART 6.12 (Dynamic Animation and Robotics Toolkit), as an engine plugin
// built outside the hopslope tree against the installed package only (find_package(hopslope)
// and find_package(DART)). Engine name "dart". ENGINE.md documents every modelling choice,
// every setting and what was measured.
//
// Frame: hopslope (x, z) = DART (X, Z), gravity -Z, DART Y is out of the motion plane.
// Each sphere is a root BodyNode on a TranslationalJoint (three translations, no rotation
// at all: a sphere cannot roll, friction makes it slide). Nothing pushes along Y: gravity,
// the leg's forces, the contact normal and the slope-tangent friction row lie in the X-Z
// plane, and the second friction row (along Y) solves to zero, so Y stays 0.
// (TranslationalJoint2D, the obvious choice, does not work in DART 6.12: ENGINE.md.)
// The slope is a static Skeleton: a BoxShape whose top face is the slope plane (DART's own
// collision detector has no plane shape), or with dart.collision_detector = fcl a
// PlaneShape, which FCL collides as a half-space.
#include <dart/collision/CollisionObject.hpp>
#include <dart/collision/CollisionResult.hpp>
#include <dart/collision/dart/DARTCollisionDetector.hpp>
#include <dart/collision/fcl/FCLCollisionDetector.hpp>
#include <dart/config.hpp>
#include <dart/constraint/BoxedLcpConstraintSolver.hpp>
#include <dart/constraint/ContactConstraint.hpp>
#include <dart/constraint/DantzigBoxedLcpSolver.hpp>
#include <dart/constraint/PgsBoxedLcpSolver.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/BoxShape.hpp>
#include <dart/dynamics/PlaneShape.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/dynamics/SphereShape.hpp>
#include <dart/dynamics/TranslationalJoint.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <dart/simulation/World.hpp>

#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hopslope/engine.hpp"
#include "hopslope/engine_options.hpp"
#include "hopslope/plugin.hpp"
#include "hopslope/rigid_engine.hpp"
#include "hopslope/snapshot.hpp"

namespace {

using namespace hopslope;

constexpr const char* kName = "dart";

enum Detector { kDartDetector = 0, kFclDetector = 1 };
enum Lcp { kDantzig = 0, kPgs = 1 };

// The option table: every DART setting of this adapter that can change a result (also in
// the EngineInfo, so that `hopslope params --plugin` lists it).
constexpr OptionSpec kOptions[] = {
    kUseKineticMu,
    {"collision_detector", kDartDetector, 0, 1, OptionType::integer, "",
     "DART's own detector on a box slope, or FCL (primitive shapes) on a plane slope", false, false, "dart fcl"},
    {"lcp_solver", kDantzig, 0, 1, OptionType::integer, "",
     "BoxedLcpConstraintSolver's primary solver: Dantzig pivoting (exact; DART's PGS as its fallback) or PGS alone",
     false, false, "dantzig pgs"},
    {"pgs_iterations", 30, 1, 100000, OptionType::integer, "", "PGS sweeps (DART's default 30; with lcp_solver pgs)"},
    {"box_half_extent", 100, 1, 1e4, OptionType::number, "m",
     "m, half the slope box's length and width (collision_detector dart); its thickness is 1 m"},
};

// DART keeps the contact constraint's error correction and constraint force mixing in
// static members of ContactConstraint, shared by every World of the process. They are
// fixed here (not options: two engines of one process could not hold different values)
// and set once, before the first engine steps. ENGINE.md, "Contact".
constexpr double kErrorAllowance = 0.0;
constexpr double kErp = 0.01;          // DART's default; irrelevant with kMaxErv = 0
constexpr double kMaxErv = 0.0;        // no push-out of a penetration (as in the core)
constexpr double kCfm = 1e-9;          // DART's lower bound (it clamps smaller values)

void set_dart_contact_statics() {
  static std::once_flag once;
  std::call_once(once, [] {
    dart::constraint::ContactConstraint::setErrorAllowance(kErrorAllowance);
    dart::constraint::ContactConstraint::setErrorReductionParameter(kErp);
    dart::constraint::ContactConstraint::setMaxErrorReductionVelocity(kMaxErv);
    dart::constraint::ContactConstraint::setConstraintForceMixing(kCfm);
  });
}

// hopslope's (x, z) into DART's (X, Y = 0, Z): the scene is planar (its y is held at 0).
Eigen::Vector3d to3(const Vec3& v) { return {x_of(v), 0.0, z_of(v)}; }

class DartEngine final : public RigidEngine {
 public:
  explicit DartEngine(ModelPtr model) : RigidEngine(kName, std::move(model), kOptions) {
    set_dart_contact_statics();
    const Model& m = this->model();
    const Slope& slope = m.slope();
    n_ = to3(slope.normal);
    detector_ = options().integer("collision_detector");
    lcp_ = options().integer("lcp_solver");

    world_ = dart::simulation::World::create("hopslope");
    world_->setGravity(Eigen::Vector3d(0.0, 0.0, -m.gravity_m_s2()));
    world_->setTimeStep(m.dt_s());
    dart::constraint::BoxedLcpSolverPtr primary;
    if (lcp_ == kPgs) {
      auto pgs = std::make_shared<dart::constraint::PgsBoxedLcpSolver>();
      dart::constraint::PgsBoxedLcpSolver::Option o = pgs->getOption();
      o.mMaxIteration = options().integer("pgs_iterations");
      pgs->setOption(o);
      primary = pgs;
      world_->setConstraintSolver(std::make_unique<dart::constraint::BoxedLcpConstraintSolver>(primary, nullptr));
    } else {
      primary = std::make_shared<dart::constraint::DantzigBoxedLcpSolver>();
      world_->setConstraintSolver(std::make_unique<dart::constraint::BoxedLcpConstraintSolver>(
          primary, std::make_shared<dart::constraint::PgsBoxedLcpSolver>()));
    }
    if (detector_ == kFclDetector) {
      auto fcl = dart::collision::FCLCollisionDetector::create();
      fcl->setPrimitiveShapeType(dart::collision::FCLCollisionDetector::PRIMITIVE);
      world_->getConstraintSolver()->setCollisionDetector(fcl);
    } else {
      world_->getConstraintSolver()->setCollisionDetector(dart::collision::DARTCollisionDetector::create());
    }

    // The slope: a static body, rotated so that its local Z is the slope normal n.
    ground_ = dart::dynamics::Skeleton::create("slope");
    dart::dynamics::BodyNode* g = ground_->createJointAndBodyNodePair<dart::dynamics::WeldJoint>().second;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(-slope.phi_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
    dart::dynamics::ShapePtr shape;
    if (detector_ == kFclDetector) {
      shape = std::make_shared<dart::dynamics::PlaneShape>(Eigen::Vector3d::UnitZ(), 0.0);
    } else {
      const double half = options().number("box_half_extent");
      shape = std::make_shared<dart::dynamics::BoxShape>(Eigen::Vector3d(2.0 * half, 2.0 * half, 1.0));
      T.translation() = -0.5 * n_;  // the top face through the origin
    }
    g->getParentJoint()->setTransformFromParentBodyNode(T);
    ground_shape_ = g->createShapeNodeWith<dart::dynamics::CollisionAspect, dart::dynamics::DynamicsAspect>(shape);
    set_surface(ground_shape_, m.ground().restitution);
    ground_->setMobile(false);

    // The hopper: one Skeleton with two root BodyNodes (self-collision is off by default in
    // DART, so the spheres never collide with each other: the leg is a spring).
    hopper_ = dart::dynamics::Skeleton::create("hopper");
    const HopperDef& h = m.hopper();
    body_ = make_sphere("body", h.body_mass_kg, h.body_radius_m, &body_shape_);
    foot_ = make_sphere("foot", h.foot_mass_kg, h.foot_radius_m, &foot_shape_);
    const HopperState& s = m.start();
    Eigen::VectorXd q(6), v(6);
    q << to3(s.body_pos_m), to3(s.foot_pos_m);
    v << to3(s.body_vel_m_s), to3(s.foot_vel_m_s);
    hopper_->setPositions(q);
    hopper_->setVelocities(v);
    world_->addSkeleton(ground_);
    world_->addSkeleton(hopper_);
  }

 private:
  // Named, so that DART does not print a renaming message (on std::cout, which is
  // hopslope's result stream) for the second one.
  dart::dynamics::BodyNode* make_sphere(const std::string& name, double mass_kg, double radius_m,
                                        dart::dynamics::ShapeNode** shape_node) {
    dart::dynamics::TranslationalJoint::Properties joint;
    joint.mName = name + "_joint";
    dart::dynamics::BodyNode* b = hopper_
                                      ->createJointAndBodyNodePair<dart::dynamics::TranslationalJoint>(
                                          nullptr, joint, dart::dynamics::BodyNode::AspectProperties(name))
                                      .second;
    dart::dynamics::Inertia inertia;
    inertia.setMass(mass_kg);
    const double I = 0.4 * mass_kg * radius_m * radius_m;  // unused: there is no rotational DOF
    inertia.setMoment(I, I, I, 0.0, 0.0, 0.0);
    b->setInertia(inertia);
    b->setGravityMode(true);
    *shape_node = b->createShapeNodeWith<dart::dynamics::CollisionAspect, dart::dynamics::DynamicsAspect>(
        std::make_shared<dart::dynamics::SphereShape>(radius_m));
    set_surface(*shape_node, model().ground().restitution);
    return b;
  }

  // Friction: DART combines the two shapes' coefficients by min(), so every shape gets the
  // scenario's one Coulomb mu; the first friction direction is the slope tangent (world
  // frame). Restitution: the product of the two shapes' coefficients (refused above 0 by
  // the declared capabilities, so 0 here).
  void set_surface(dart::dynamics::ShapeNode* sn, double restitution) {
    dart::dynamics::DynamicsAspect* d = sn->getDynamicsAspect();
    d->setFrictionCoeff(mu());  // primary (along the slope) and secondary (along Y)
    d->setRestitutionCoeff(restitution);
    d->setFirstFrictionDirection(to3(model().slope().tangent));
    d->setFirstFrictionDirectionFrame(dart::dynamics::Frame::World());
  }

  // Friction that varies per touchdown: the drawn coefficient on every shape (DART reads the
  // shapes' coefficients each time it builds a contact, so it acts from the next step).
  void set_mu(double mu) override {
    for (dart::dynamics::ShapeNode* sn : {ground_shape_, body_shape_, foot_shape_})
      sn->getDynamicsAspect()->setFrictionCoeff(mu);
  }

  HopperState read_state() const override {
    const Eigen::VectorXd& q = hopper_->getPositions();
    const Eigen::VectorXd& v = hopper_->getVelocities();
    return {Vec3(q[0], 0.0, q[2]), Vec3(v[0], 0.0, v[2]), Vec3(q[3], 0.0, q[5]), Vec3(v[3], 0.0, v[5])};
  }

  bool advance(const InternalForces& f) override {
    // External forces at the centres, in the world frame; World::step() clears them after
    // the step.
    body_->addExtForce(to3(f.on_body_N), Eigen::Vector3d::Zero(), false, true);
    foot_->addExtForce(to3(f.on_foot_N), Eigen::Vector3d::Zero(), false, true);
    world_->step();
    // The ground's force on each sphere over the step, from the contacts the constraint
    // solver used (their force = impulse / dt, set by DART's ContactConstraint).
    double foot_n = 0.0;
    bool body_touched = false;
    for (const dart::collision::Contact& c : world_->getLastCollisionResult().getContacts()) {
      const dart::dynamics::ShapeFrame* a = c.collisionObject1->getShapeFrame();
      const dart::dynamics::ShapeFrame* b = c.collisionObject2->getShapeFrame();
      if (a == body_shape_ || b == body_shape_) body_touched = true;
      if (a == foot_shape_) foot_n += n_.dot(c.force);
      else if (b == foot_shape_) foot_n -= n_.dot(c.force);
    }
    set_contact(foot_n, body_touched);
    return true;
  }

  // Positions and velocities of both spheres (3 + 3 each). Nothing else carries over from
  // one DART step to the next here: contact constraints are made again every step, both
  // LCP solvers start from zero, the collision detectors keep no contact cache between
  // steps, and the external forces are cleared by each step.
  void save_state(SnapshotWriter& w) const override {
    const Eigen::VectorXd& q = hopper_->getPositions();
    const Eigen::VectorXd& v = hopper_->getVelocities();
    for (int i = 0; i < 6; ++i) w.put(q[i]);
    for (int i = 0; i < 6; ++i) w.put(v[i]);
  }
  void restore_state(SnapshotReader& r) override {
    const double* d = r.take(12);
    hopper_->setPositions(Eigen::Map<const Eigen::VectorXd>(d, 6));
    hopper_->setVelocities(Eigen::Map<const Eigen::VectorXd>(d + 6, 6));
  }

  std::vector<EngineSetting> facts() const override {
    return {
        {"dart.version", DART_VERSION, "DART headers this plugin was built with"},
        {"dart.geometry",
         detector_ == kFclDetector ? "body and foot SphereShape, slope PlaneShape (FCL half-space)"
                                   : "body and foot SphereShape, slope BoxShape, top face = the slope plane",
         "the spheres do not collide with each other (one Skeleton, self-collision off)"},
        {"dart.joints", "TranslationalJoint per sphere (x, y, z; no rotation)",
         "hopslope (x,z) = DART (X,Z), gravity -Z; y stays 0: no force has a Y part"},
        {"dart.mu", format_double(base_mu()), "Coulomb coefficient of every shape, so of every contact (before any per-touchdown draw)"},
        {"dart.friction", "mu on every shape (DART combines by min), first direction = slope tangent (world frame)",
         "box friction: |f_t| <= mu N and |f_y| <= mu N; f_y solves to 0"},
        {"dart.contact_statics",
         "error_allowance 0, erp 0.01, max_error_reduction_velocity 0, cfm 1e-9",
         "ContactConstraint's process-wide statics, fixed: no push-out of penetration; cfm = DART's minimum"},
        {"dart.restitution", format_double(model().ground().restitution), "product of the shapes' coefficients"},
        {"dart.integrator", "semi-implicit Euler (DART World::step): v += a dt (+ contact impulse), x += v_new dt",
         "differs from paper eq. (1)"},
        {"dart.stance", "the foot's contact force along n over the last step > 0", ""},
    };
  }

  Eigen::Vector3d n_;
  int detector_ = kDartDetector;
  int lcp_ = kDantzig;
  dart::simulation::WorldPtr world_;
  dart::dynamics::SkeletonPtr ground_;
  dart::dynamics::SkeletonPtr hopper_;
  dart::dynamics::BodyNode* body_ = nullptr;
  dart::dynamics::BodyNode* foot_ = nullptr;
  dart::dynamics::ShapeNode* ground_shape_ = nullptr;
  dart::dynamics::ShapeNode* body_shape_ = nullptr;
  dart::dynamics::ShapeNode* foot_shape_ = nullptr;
};

std::unique_ptr<Engine> make_dart_engine(ModelPtr model) { return std::make_unique<DartEngine>(std::move(model)); }

ConformanceTolerances dart_tolerances() {
  // DART integrates semi-implicit Euler (World::step: velocities, then the constraint
  // impulses, then positions with the new velocities), so the integrator's analytic
  // tolerances apply (conformance_tolerances.hpp). Measured values: ENGINE.md.
  ConformanceTolerances t = semi_implicit_euler_tolerances();
  t.restore_repeat_m = 0.0;  // the snapshot holds all the state a step reads
  return t;
}

}  // namespace

HOPSLOPE_ENGINE_PLUGIN((hopslope::EngineInfo{
    kName, "DART 6.12 (dartsim): TranslationalJoint spheres, box or plane slope, boxed-LCP contact; a plugin",
    {hopslope::Integrator::semi_implicit_euler, hopslope::FrictionModel::single_coulomb, false,
     "DART bounces only above 0.1 m/s of normal speed (DART_BOUNCING_VELOCITY_THRESHOLD), so a restitution "
     "would act on some touchdowns and not on others; restitution must be 0 with engine dart"},
    &make_dart_engine, dart_tolerances(), kOptions}))

// The hopper in Simbody 3.7: the scene of simbody_scene.hpp on the rigid-engine base
// (rigid_engine.hpp). Simbody reports errors by throwing (SimTK::Exception::Base, a
// std::exception); a step that throws becomes a fault of the run. ENGINE.md documents
// every setting.
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "simbody_scene.hpp"

namespace hopslope {
namespace {

constexpr const char* kNoRestitution =
    "simbody's Hunt-Crossley contact sets its rebound by the dissipation c (restitution about 1 - c v, "
    "depending on the impact speed v), not by a coefficient of restitution";

class SimbodyEngine final : public RigidEngine {
 public:
  explicit SimbodyEngine(ModelPtr model) : RigidEngine("simbody", std::move(model), simbody::kOptions) {
    if (options().flag("use_kinetic_mu"))
      throw ParamError("simbody.use_kinetic_mu",
                       "simbody has static and kinetic friction (mu_static and mu_kinetic as given); only 0 is allowed");
    if (this->model().ground().mu_sigma > 0.0)
      throw ParamError("mu_sigma",
                       "simbody keeps friction in its contact materials, fixed when the system is built; "
                       "friction varying per touchdown is not supported (use 0)");
    world_ = simbody::make_world(this->model(), options());
    state_size_ = static_cast<std::size_t>(world_->state_size());
  }

 private:
  HopperState read_state() const override { return simbody::state_of(*world_); }

  bool advance(const InternalForces& f) override {
    simbody::StepContact c;
    try {
      simbody::step(*world_, f, &c);
    } catch (const std::exception& e) {
      std::snprintf(fault_.message, sizeof fault_.message, "Simbody: %s", e.what());
      fault_.raised = true;
      fault_.broken = true;
      return false;
    }
    set_contact(c.foot_normal_N, c.body_touched);
    return true;
  }

  // The integrator's whole state vector Y (q, u and z: the contact subsystem's dissipated
  // energy) and the sample count. Nothing else carries over between fixed-step
  // semi-explicit Euler steps: the contact list and forces are recomputed from the state
  // at every step and the leg forces are set before each step. A restored run repeats bit
  // for bit (the conformance suite checks it).
  void save_state(SnapshotWriter& w) const override {
    world_->save(w.grow(state_size_));
    w.put(static_cast<double>(world_->samples()));
  }
  void restore_state(SnapshotReader& r) override {
    const double* y = r.take(state_size_);
    const double n = r.next();
    if (!(n >= 0.0 && n <= 9e15 && n == static_cast<double>(static_cast<long long>(n))))
      throw SnapshotError("simbody: bad sample count");
    world_->restore(y, static_cast<long long>(n));
  }

  void set_mu(double) override {}  // never called: mu_sigma > 0 is refused in the constructor

  std::vector<EngineSetting> facts() const override {
    const GroundDef& g = model().ground();
    const HopperDef& h = model().hopper();
    const double k = 4.0 / 3.0 * options().number("stiffness_Pa") * std::sqrt(h.foot_radius_m);
    return {
        {"simbody.integrator",
         "SemiExplicitEulerIntegrator, fixed step dt_s / " +
             std::to_string(simbody::substeps_of(model().dt_s(), options().number("max_step_s"))) + ", that many steps per sample",
         "u += udot dt, then q += qdot(u_new) dt: semi-implicit Euler, differs from paper eq. (1)"},
        {"simbody.contact", "CompliantContactSubsystem + ContactTrackerSubsystem, Hunt-Crossley (Hertz) contact",
         "sphere on half-space: f = k x^1.5 (1 + 1.5 c xdot), friction from the same f"},
        {"simbody.mu_static", format_double(g.mu_static), "ContactMaterial static friction (every surface)"},
        {"simbody.mu_kinetic", format_double(g.mu_kinetic), "ContactMaterial dynamic friction (every surface)"},
        {"simbody.friction",
         "Stribeck (Hollars): mu(v) = min(v/vt,1) (mu_kinetic + 2 (mu_static - mu_kinetic)/(1 + (v/vt)^2)) + mu_v v",
         "continuous in the slip speed v: no true stiction, a held foot creeps below vt"},
        {"simbody.surface_stiffness_Pa", format_double(world_->surface_stiffness_Pa()),
         "each surface's ContactMaterial stiffness, 2^1.5 stiffness_Pa: the pair combines to stiffness_Pa"},
        {"simbody.foot_hertz_k", format_double(k), "N/m^1.5, (4/3) E sqrt(rho) of the foot on the slope"},
        {"simbody.geometry", "ContactGeometry::Sphere per body (one clique), ContactGeometry::HalfSpace on Ground",
         "spheres do not collide with each other"},
        {"simbody.mobilizers", "MobilizedBody::Translation per sphere (3 translations, no rotation)",
         "hopslope (x,y,z) = Simbody (X,Y,Z), gravity -Z; leg forces by Force::DiscreteForces"},
        {"simbody.stance", "Hunt-Crossley normal force on the foot > 0 at the step's start state", ""},
        {"simbody.version", "3.7", "Debian libsimbody-dev"},
    };
  }

  std::unique_ptr<simbody::World> world_;
  std::size_t state_size_ = 0;
};

}  // namespace

EngineCapabilities simbody_engine_capabilities() {
  return {Integrator::semi_implicit_euler, FrictionModel::static_and_kinetic, false, kNoRestitution, true};
}

std::span<const OptionSpec> simbody_engine_options() { return simbody::kOptions; }

std::unique_ptr<Engine> make_simbody_engine(ModelPtr model) { return std::make_unique<SimbodyEngine>(std::move(model)); }

}  // namespace hopslope

// The hopper's Simbody system (simbody_world.hpp): compiled as C++17, the only file that
// includes Simbody's headers. Two spheres, each on its own MobilizedBody::Translation from
// Ground (three translations, no rotation: q is the centre in Ground, u its velocity); the
// slope a ContactGeometry::HalfSpace on Ground; contact by ContactTrackerSubsystem +
// CompliantContactSubsystem (Hunt-Crossley normal force, Hollars' Stribeck friction with
// static, dynamic and viscous coefficients); gravity by Force::UniformGravity; the leg's two
// forces by one Force::DiscreteForces (a discrete state variable set before each step);
// SemiExplicitEulerIntegrator at a fixed step of dt / substeps. ENGINE.md documents every setting.
#include "simbody_world.hpp"

#include <Simbody.h>

#include <cmath>
#include <stdexcept>

namespace hopslope::simbody {

struct World::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  SimTK::Force::DiscreteForces leg{forces, matter};
  SimTK::MobilizedBody::Translation mobod[2];
  SimTK::ContactSurfaceIndex surface[2];
  SimTK::Vec3 normal;
  std::unique_ptr<SimTK::SemiExplicitEulerIntegrator> integ;
  double dt_s = 0;
  double surface_stiffness_Pa = 0;
  long long samples = 0;

  explicit Impl(const WorldParams& p) : dt_s(p.dt_s) {
    SimTK::Force::UniformGravity(forces, matter, SimTK::Vec3(0, 0, -p.gravity_m_s2));
    contact.setTransitionVelocity(p.transition_velocity_m_s);
    // Two surfaces of modulus k1 combine to (k1^(2/3)/2)^(3/2) = k1 / 2^1.5
    // (CompliantContactSubsystem's Hertz pair rule): each surface gets 2^1.5 E.
    surface_stiffness_Pa = p.stiffness_Pa * std::pow(2.0, 1.5);
    const SimTK::ContactMaterial mat(surface_stiffness_Pa, p.dissipation_s_per_m, p.mu_static, p.mu_kinetic,
                                     p.mu_viscous_s_per_m);
    // Simbody's HalfSpace is x > 0 of its frame, outward normal -X: rotate -X onto n.
    normal = SimTK::Vec3(p.normal[0], p.normal[1], p.normal[2]);
    const SimTK::UnitVec3 n(normal);
    const SimTK::Rotation R(SimTK::UnitVec3(-n), SimTK::XAxis);
    const SimTK::Vec3 got = R * SimTK::Vec3(-1, 0, 0);
    if ((got - normal).norm() > 1e-15) throw std::logic_error("simbody: the half-space normal is not the slope's");
    matter.Ground().updBody().addContactSurface(SimTK::Transform(R, SimTK::Vec3(0)),
                                                SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), mat));
    // The spheres share a clique: they never touch each other (the leg is a spring).
    const SimTK::ContactCliqueId clique = SimTK::ContactSurface::createNewContactClique();
    for (int i = 0; i < 2; ++i) {
      SimTK::Body::Rigid info(SimTK::MassProperties(p.mass_kg[i], SimTK::Vec3(0), SimTK::UnitInertia::sphere(p.radius_m[i])));
      info.addContactSurface(SimTK::Transform(),
                             SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(p.radius_m[i]), mat).joinClique(clique));
      mobod[i] = SimTK::MobilizedBody::Translation(matter.Ground(), SimTK::Transform(), info, SimTK::Transform());
    }
    SimTK::State s = system.realizeTopology();
    for (int i = 0; i < 2; ++i) {
      surface[i] = tracker.getContactSurfaceIndex(mobod[i], 0);
      mobod[i].setQToFitTranslation(s, SimTK::Vec3(p.pos_m[i][0], p.pos_m[i][1], p.pos_m[i][2]));
      mobod[i].setUToFitLinearVelocity(s, SimTK::Vec3(p.vel_m_s[i][0], p.vel_m_s[i][1], p.vel_m_s[i][2]));
    }
    if (p.substeps < 1) throw std::logic_error("simbody: substeps < 1");
    integ = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(system, dt_s / p.substeps);
    integ->setAllowInterpolation(false);
    integ->initialize(s);
  }
};

World::World(const WorldParams& p) : impl_(std::make_unique<Impl>(p)) {}
World::~World() = default;

void World::step(const double on_body_N[3], const double on_foot_N[3], StepContact* out) {
  Impl& w = *impl_;
  SimTK::State& s = w.integ->updAdvancedState();
  w.leg.setOneBodyForce(s, w.mobod[kBody],
                        SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(on_body_N[0], on_body_N[1], on_body_N[2])));
  w.leg.setOneBodyForce(s, w.mobod[kFoot],
                        SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(on_foot_N[0], on_foot_N[1], on_foot_N[2])));
  // The integrator keeps the derivatives of the state it ended on (realized with the last
  // sample's leg forces) and would step with those: a changed discrete variable is seen
  // only after reinitialize() from the stage it invalidates.
  w.integ->reinitialize(SimTK::Stage::Dynamics, false);
  if (out != nullptr) {
    // The forces of this step are those of its start state (semi-explicit Euler evaluates
    // them once, there): realized here, which the integrator then reuses.
    w.system.realize(s, SimTK::Stage::Dynamics);
    *out = StepContact{};
    const int n = w.contact.getNumContactForces(s);
    if (n > 0) {
      const SimTK::ContactSnapshot& snap = w.tracker.getActiveContacts(s);
      for (int i = 0; i < n; ++i) {
        const SimTK::ContactForce& cf = w.contact.getContactForce(s, i);
        const SimTK::Contact& c = snap.getContactById(cf.getContactId());
        const SimTK::ContactSurfaceIndex a = c.getSurface1(), b = c.getSurface2();
        const double on2 = ~cf.getForceOnSurface2()[1] * w.normal;  // force on surface 2 along n
        if (a == w.surface[kFoot]) out->foot_normal_N += -on2;
        else if (b == w.surface[kFoot]) out->foot_normal_N += on2;
        else if (a == w.surface[kBody] || b == w.surface[kBody]) out->body_touched = true;
      }
    }
  }
  ++w.samples;
  // After reinitialize() the first stepTo() only reports the start of a continuous
  // interval (Integrator::StartOfContinuousInterval) without moving; the second takes the
  // one fixed step of dt to the sample's time.
  const double t = static_cast<double>(w.samples) * w.dt_s;
  for (int call = 0; call < 3 && w.integ->getTime() < t; ++call) w.integ->stepTo(t);
  if (w.integ->getTime() != t) throw std::runtime_error("simbody: the integrator did not reach the sample time");
}

void World::state(double pos_m[2][3], double vel_m_s[2][3]) const {
  const SimTK::State& s = impl_->integ->getState();
  for (int i = 0; i < 2; ++i) {
    const SimTK::Vec3 p = impl_->mobod[i].getBodyOriginLocation(s);
    const SimTK::Vec3 v = impl_->mobod[i].getBodyOriginVelocity(s);
    for (int k = 0; k < 3; ++k) {
      pos_m[i][k] = p[k];
      vel_m_s[i][k] = v[k];
    }
  }
}

long long World::samples() const { return impl_->samples; }
int World::state_size() const { return impl_->integ->getState().getNY(); }
void World::save(double* y) const {
  const SimTK::Vector& v = impl_->integ->getState().getY();
  for (int i = 0; i < v.size(); ++i) y[i] = v[i];
}
void World::restore(const double* y, long long samples) {
  SimTK::State s = impl_->integ->getState();
  for (int i = 0; i < s.getNY(); ++i) s.updY()[i] = y[i];
  impl_->samples = samples;
  s.setTime(static_cast<double>(samples) * impl_->dt_s);
  impl_->integ->initialize(s);
}
double World::surface_stiffness_Pa() const { return impl_->surface_stiffness_Pa; }

}  // namespace hopslope::simbody

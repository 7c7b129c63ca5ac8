// The hopper's scene in Siconos 4.4 (siconos_scene.hpp): the one file that includes
// Siconos, compiled as C++17 (Boost.uBLAS 1.74 under Siconos' headers needs
// std::allocator::construct, which C++20 removed).
//
// Each sphere is a LagrangianLinearTIDS with q = (x, z), mass matrix m*I, no stiffness and
// no damping, its external force vector (gravity plus the leg's force of the sample) set
// before every step. Each sphere has one Interaction with the slope: a
// LagrangianLinearTIR y = C q + e with the rows (n; t) and e = (-radius, 0), i.e. y0 the
// sphere's clearance and y1 its position along the slope, under a NewtonImpactFrictionNSL
// (normal restitution e, tangential 0, Coulomb mu, size 2). The simulation is a
// TimeStepping with one MoreauJeanOSI (theta, gamma) and a FrictionContact(2) problem
// solved by Siconos/Numerics (Lemke by default: the 2-D friction-contact problem as an
// exact LCP).
#include "siconos_scene.hpp"

#include <siconos/kernel/SiconosKernel.hpp>
#include <siconos/numerics/SolverOptions.h>

#include <cstdio>
#include <exception>
#include <limits>

namespace hopslope::siconos {

namespace {

// The TimeStepping whose solver check records the status instead of printing it to
// std::cout (hopslope's result stream): Siconos calls the check with the simulation.
class HopperTimeStepping : public TimeStepping {
 public:
  HopperTimeStepping(SP::NonSmoothDynamicalSystem nsds, SP::TimeDiscretisation td, SP::OneStepIntegrator osi,
                     SP::OneStepNSProblem osnspb)
      : TimeStepping(nsds, td, osi, osnspb) {
    setCheckSolverFunction(&HopperTimeStepping::check);
  }
  int info = 0;

 private:
  static void check(int status, Simulation* sim) {
    auto* self = static_cast<HopperTimeStepping*>(sim);
    if (status != 0 && self->info == 0) self->info = status;
  }
};

int numerics_solver(Solver s) {
  switch (s) {
    case Solver::nsgs: return SICONOS_FRICTION_2D_NSGS;
    case Solver::enumerative: return SICONOS_FRICTION_2D_ENUM;
    case Solver::lemke: break;
  }
  return SICONOS_FRICTION_2D_LEMKE;
}

// Simulated end time: far beyond any run (hopslope counts the samples itself).
constexpr double kEndTime_s = 1e12;

}  // namespace

struct Scene::Impl {
  SP::LagrangianLinearTIDS sphere[2];
  SP::SiconosVector force[2];
  SP::NewtonImpactFrictionNSL law[2];
  SP::Interaction contact[2];
  std::shared_ptr<HopperTimeStepping> sim;
  // The vectors Siconos updates in place, read every sample: taken once after initialize()
  // (the accessors return shared_ptr copies, an atomic count each).
  const SiconosVector* q[2] = {nullptr, nullptr};
  const SiconosVector* v[2] = {nullptr, nullptr};
  SiconosVector* lambda[2] = {nullptr, nullptr};
  double dt_s = 0.0;
  char message[200] = {};

  Impl(const SceneConfig& c, const double* saved) : dt_s(c.dt_s) {
    const double mass[2] = {c.body_mass_kg, c.foot_mass_kg};
    const double radius[2] = {c.body_radius_m, c.foot_radius_m};
    const double* pos[2] = {c.body_pos_m, c.foot_pos_m};
    const double* vel[2] = {c.body_vel_m_s, c.foot_vel_m_s};
    auto nsds = std::make_shared<NonSmoothDynamicalSystem>(0.0, kEndTime_s);
    for (int i = 0; i < 2; ++i) {
      auto q0 = std::make_shared<SiconosVector>(2);
      auto v0 = std::make_shared<SiconosVector>(2);
      for (unsigned k = 0; k < 2; ++k) {
        (*q0)(k) = saved != nullptr ? saved[4 * i + k] : pos[i][k];
        (*v0)(k) = saved != nullptr ? saved[4 * i + 2 + k] : vel[i][k];
      }
      auto m = std::make_shared<SimpleMatrix>(2, 2);
      (*m)(0, 0) = mass[i];
      (*m)(1, 1) = mass[i];
      sphere[i] = std::make_shared<LagrangianLinearTIDS>(q0, v0, m);
      force[i] = std::make_shared<SiconosVector>(2);
      force[i]->zero();
      (*force[i])(1) = -mass[i] * c.gravity_m_s2;
      sphere[i]->setFExtPtr(force[i]);
      nsds->insertDynamicalSystem(sphere[i]);
      auto C = std::make_shared<SimpleMatrix>(2, 2);
      (*C)(0, 0) = c.normal[0];
      (*C)(0, 1) = c.normal[1];
      (*C)(1, 0) = c.tangent[0];
      (*C)(1, 1) = c.tangent[1];
      auto e = std::make_shared<SiconosVector>(2);
      (*e)(0) = -radius[i];
      (*e)(1) = 0.0;
      law[i] = std::make_shared<NewtonImpactFrictionNSL>(c.restitution, 0.0, c.mu, 2);
      contact[i] = std::make_shared<Interaction>(law[i], std::make_shared<LagrangianLinearTIR>(C, e));
      nsds->link(contact[i], sphere[i]);
    }
    auto td = std::make_shared<TimeDiscretisation>(0.0, c.dt_s);
    auto osi = std::make_shared<MoreauJeanOSI>(c.theta, c.gamma);
    auto osnspb = std::make_shared<FrictionContact>(2, numerics_solver(c.solver));
    osnspb->numericsSolverOptions()->iparam[SICONOS_IPARAM_MAX_ITER] = c.iterations;
    osnspb->numericsSolverOptions()->dparam[SICONOS_DPARAM_TOL] = c.tolerance;
    osnspb->setNumericsVerboseMode(false);
    sim = std::make_shared<HopperTimeStepping>(nsds, td, osi, osnspb);
    sim->initialize();
    for (int i = 0; i < 2; ++i) {
      q[i] = sphere[i]->q().get();
      v[i] = sphere[i]->velocity().get();
      lambda[i] = contact[i]->lambda(1).get();
    }
    if (saved != nullptr) {
      for (int i = 0; i < 2; ++i) {
        (*lambda[i])(0) = saved[8 + 2 * i];
        (*lambda[i])(1) = saved[8 + 2 * i + 1];
      }
    }
  }
};

Scene::Scene(const SceneConfig& config) : config_(config), impl_(std::make_unique<Impl>(config, nullptr)) {}
Scene::~Scene() = default;

bool Scene::step(const double on_body_N[2], const double on_foot_N[2]) {
  Impl& s = *impl_;
  const double* f[2] = {on_body_N, on_foot_N};
  const double mass[2] = {config_.body_mass_kg, config_.foot_mass_kg};
  for (int i = 0; i < 2; ++i) {
    (*s.force[i])(0) = f[i][0];
    (*s.force[i])(1) = f[i][1] - mass[i] * config_.gravity_m_s2;
  }
  try {
    s.sim->computeOneStep();
    s.sim->nextStep();
  } catch (const std::exception& e) {
    std::snprintf(s.message, sizeof s.message, "Siconos: %s", e.what());
    return false;
  } catch (...) {
    std::snprintf(s.message, sizeof s.message, "Siconos: unknown exception");
    return false;
  }
  return true;
}

void Scene::state(double out[8]) const {
  for (int i = 0; i < 2; ++i) {
    const SiconosVector& q = *impl_->q[i];
    const SiconosVector& v = *impl_->v[i];
    out[4 * i + 0] = q(0);
    out[4 * i + 1] = q(1);
    out[4 * i + 2] = v(0);
    out[4 * i + 3] = v(1);
  }
}

// lambda(1) is the contact's impulse over the step (zeroed at each step's start for an
// inactive contact): its normal row over dt is the mean normal force.
double Scene::foot_normal_N() const { return (*impl_->lambda[1])(0) / impl_->dt_s; }
bool Scene::body_touched() const { return (*impl_->lambda[0])(0) > 0.0; }
int Scene::solver_info() const { return impl_->sim->info; }
const char* Scene::message() const { return impl_->message; }

void Scene::set_mu(double mu) {
  for (auto& law : impl_->law) law->setMu(mu);
}

void Scene::save(double* out) const {
  state(out);
  for (int i = 0; i < 2; ++i) {
    const SiconosVector& lambda = *impl_->lambda[i];
    out[8 + 2 * i] = lambda(0);
    out[8 + 2 * i + 1] = lambda(1);
  }
}

void Scene::restore(const double* in) {
  const double mu = impl_->law[0]->mu();
  impl_ = std::make_unique<Impl>(config_, in);
  set_mu(mu);
}

const char* Scene::version() { return "4.4.0"; }

}  // namespace hopslope::siconos

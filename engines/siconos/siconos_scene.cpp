// The hopper's scene in Siconos 4.4 (siconos_scene.hpp): the one file that includes
// Siconos, compiled as C++17 (Boost.uBLAS 1.74 under Siconos' headers needs
// std::allocator::construct, which C++20 removed).
//
// Each sphere is a LagrangianLinearTIDS with q = (x, z) (planar) or q = (x, y, z) (a run in
// space), mass matrix m*I, no stiffness and no damping, its external force vector (gravity
// plus the leg's force of the sample) set before every step. Each sphere has one
// Interaction with the slope: a LagrangianLinearTIR y = C q + e, under a
// NewtonImpactFrictionNSL (normal restitution e, tangential 0, Coulomb mu) of the
// problem's size. Planar: the rows (n; t), e = (-radius, 0), i.e. y0 the sphere's
// clearance and y1 its position along the slope, size 2. In space: the rows (n; t; t2)
// with t the fall line (uphill) and t2 across it, e = (-radius, 0, 0), size 3. The
// simulation is a TimeStepping with one MoreauJeanOSI (theta, gamma) and a
// FrictionContact problem solved by Siconos/Numerics: FrictionContact(2) planar (Lemke by
// default: the 2-D friction-contact problem as an exact LCP), FrictionContact(3) in space
// with SICONOS_FRICTION_3D_NSGS (its default local solver FC3D_ONECONTACT_NSN_GP_HYBRID,
// a one-contact nonsmooth Newton to 1e-14 in 10 iterations with a projected-gradient
// fallback; the full error evaluated every sweep; tolerance and sweeps from the config).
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
  unsigned d = 2;  // the dimension of q and of each contact's y
  char message[200] = {};

  Impl(const SceneConfig& c, const double* saved) : dt_s(c.dt_s), d(c.three_d ? 3 : 2) {
    const double mass[2] = {c.body_mass_kg, c.foot_mass_kg};
    const double radius[2] = {c.body_radius_m, c.foot_radius_m};
    const double* pos[2] = {c.body_pos_m, c.foot_pos_m};
    const double* vel[2] = {c.body_vel_m_s, c.foot_vel_m_s};
    const double* rows[3] = {c.normal, c.tangent, c.across};
    const unsigned up = d - 1;  // z, the coordinate gravity acts along
    auto nsds = std::make_shared<NonSmoothDynamicalSystem>(0.0, kEndTime_s);
    for (int i = 0; i < 2; ++i) {
      auto q0 = std::make_shared<SiconosVector>(d);
      auto v0 = std::make_shared<SiconosVector>(d);
      for (unsigned k = 0; k < d; ++k) {
        (*q0)(k) = saved != nullptr ? saved[2 * d * i + k] : pos[i][k];
        (*v0)(k) = saved != nullptr ? saved[2 * d * i + d + k] : vel[i][k];
      }
      auto m = std::make_shared<SimpleMatrix>(d, d);
      for (unsigned k = 0; k < d; ++k) (*m)(k, k) = mass[i];
      sphere[i] = std::make_shared<LagrangianLinearTIDS>(q0, v0, m);
      force[i] = std::make_shared<SiconosVector>(d);
      force[i]->zero();
      (*force[i])(up) = -mass[i] * c.gravity_m_s2;
      sphere[i]->setFExtPtr(force[i]);
      nsds->insertDynamicalSystem(sphere[i]);
      auto C = std::make_shared<SimpleMatrix>(d, d);
      for (unsigned r = 0; r < d; ++r)
        for (unsigned k = 0; k < d; ++k) (*C)(r, k) = rows[r][k];
      auto e = std::make_shared<SiconosVector>(d);
      e->zero();
      (*e)(0) = -radius[i];
      law[i] = std::make_shared<NewtonImpactFrictionNSL>(c.restitution, 0.0, c.mu, d);
      contact[i] = std::make_shared<Interaction>(law[i], std::make_shared<LagrangianLinearTIR>(C, e));
      nsds->link(contact[i], sphere[i]);
    }
    auto td = std::make_shared<TimeDiscretisation>(0.0, c.dt_s);
    auto osi = std::make_shared<MoreauJeanOSI>(c.theta, c.gamma);
    auto osnspb = c.three_d ? std::make_shared<FrictionContact>(3, SICONOS_FRICTION_3D_NSGS)
                            : std::make_shared<FrictionContact>(2, numerics_solver(c.solver));
    osnspb->numericsSolverOptions()->iparam[SICONOS_IPARAM_MAX_ITER] = c.iterations;
    osnspb->numericsSolverOptions()->dparam[SICONOS_DPARAM_TOL] = c.tolerance;
    if (c.three_d) {
      // The full error (fc3d_compute_error) after every sweep: NSGS stops on the true
      // residual, not on the cheap incremental one.
      osnspb->numericsSolverOptions()->iparam[SICONOS_FRICTION_3D_IPARAM_ERROR_EVALUATION] =
          SICONOS_FRICTION_3D_NSGS_ERROR_EVALUATION_FULL;
    }
    osnspb->setNumericsVerboseMode(false);
    sim = std::make_shared<HopperTimeStepping>(nsds, td, osi, osnspb);
    sim->initialize();
    for (int i = 0; i < 2; ++i) {
      q[i] = sphere[i]->q().get();
      v[i] = sphere[i]->velocity().get();
      lambda[i] = contact[i]->lambda(1).get();
    }
    if (saved != nullptr) {
      for (int i = 0; i < 2; ++i)
        for (unsigned k = 0; k < d; ++k) (*lambda[i])(k) = saved[4 * d + d * i + k];
    }
  }
};

Scene::Scene(const SceneConfig& config) : config_(config), impl_(std::make_unique<Impl>(config, nullptr)) {}
Scene::~Scene() = default;

bool Scene::step(const double* on_body_N, const double* on_foot_N) {
  Impl& s = *impl_;
  const double* f[2] = {on_body_N, on_foot_N};
  const double mass[2] = {config_.body_mass_kg, config_.foot_mass_kg};
  const unsigned up = s.d - 1;
  for (int i = 0; i < 2; ++i) {
    for (unsigned k = 0; k < up; ++k) (*s.force[i])(k) = f[i][k];
    (*s.force[i])(up) = f[i][up] - mass[i] * config_.gravity_m_s2;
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

void Scene::state(double* out) const {
  const unsigned d = impl_->d;
  for (int i = 0; i < 2; ++i) {
    const SiconosVector& q = *impl_->q[i];
    const SiconosVector& v = *impl_->v[i];
    for (unsigned k = 0; k < d; ++k) {
      out[2 * d * i + k] = q(k);
      out[2 * d * i + d + k] = v(k);
    }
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
  const unsigned d = impl_->d;
  for (int i = 0; i < 2; ++i) {
    const SiconosVector& lambda = *impl_->lambda[i];
    for (unsigned k = 0; k < d; ++k) out[4 * d + d * i + k] = lambda(k);
  }
}

void Scene::restore(const double* in) {
  const double mu = impl_->law[0]->mu();
  impl_ = std::make_unique<Impl>(config_, in);
  set_mu(mu);
}

const char* Scene::version() { return "4.4.0"; }

}  // namespace hopslope::siconos

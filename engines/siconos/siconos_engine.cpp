// The hopper in Siconos 4.4: Moreau-Jean time stepping with a Newton impact law
// (restitution 0 by default) and exact Coulomb friction solved as a 2-D friction-contact
// problem by Siconos/Numerics (planar), or in space as a 3-D one (NSGS to a tight tolerance). The scene (siconos_scene.hpp, the one C++17 file that
// includes Siconos) on the rigid-engine base (rigid_engine.hpp). ENGINE.md documents
// every setting.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "siconos_options.hpp"

#ifndef HOPSLOPE_SICONOS_VERSION
#define HOPSLOPE_SICONOS_VERSION "unknown"
#endif

namespace hopslope {
namespace {

const char* solver_name(int s) {
  switch (s) {
    case 1: return "SICONOS_FRICTION_2D_NSGS";
    case 2: return "SICONOS_FRICTION_2D_ENUM";
    default: return "SICONOS_FRICTION_2D_LEMKE";
  }
}

class SiconosEngine final : public RigidEngine {
 public:
  explicit SiconosEngine(ModelPtr model)
      : RigidEngine("siconos", std::move(model), siconos::kOptions),
        scene_(siconos::make_config(this->model(), options(), mu())) {}

 private:
  HopperState read_state() const override { return siconos::read_scene(scene_); }

  bool advance(const InternalForces& f) override {
    if (!siconos::step_scene(scene_, f)) {
      record(scene_.message());
      fault_.broken = true;
      return false;
    }
    if (scene_.solver_info() != 0 && !fault_.raised) {
      // The friction-contact solver did not converge (NSGS) or failed (Lemke, enum): the
      // step's impulses are not a solution; the runner ends the run with engine_error.
      record("Siconos/Numerics friction-contact solver failed");
    }
    set_contact(scene_.foot_normal_N(), scene_.body_touched());
    return true;
  }

  void record(const char* what) {
    if (fault_.raised) return;
    std::snprintf(fault_.message, sizeof fault_.message, "%s", what);
    fault_.raised = true;
  }

  // Both spheres' q and v and each contact's impulse of the last step (NSGS starts from
  // it; Lemke and enum do not read it). The restore rebuilds the Siconos simulation from
  // them: the index set of the next step is then decided from the restored state by the
  // same activation rule, as after a step. Nothing else carries over between steps.
  // Planar 12 values, in space 18 (siconos::saved_values).
  void save_state(SnapshotWriter& w) const override {
    scene_.save(w.grow(siconos::saved_values(scene_.three_d())));
  }
  void restore_state(SnapshotReader& r) override { scene_.restore(r.take(siconos::saved_values(scene_.three_d()))); }

  // NewtonImpactFrictionNSL::setMu on both contacts; FrictionContact reads the laws' mu
  // at every solve.
  void set_mu(double mu) override { scene_.set_mu(mu); }

  std::vector<EngineSetting> facts() const override {
    const double e = model().ground().restitution;
    return {
        {"siconos.version", HOPSLOPE_SICONOS_VERSION, "Debian libsiconos-kernel-dev"},
        {"siconos.mu", format_double(base_mu()), "Coulomb coefficient of both NewtonImpactFrictionNSL laws"},
        {"siconos.restitution", format_double(e), "Newton normal restitution; tangential restitution 0"},
        scene_.three_d()
            ? EngineSetting{"siconos.osnsp",
                            "FrictionContact(3), SICONOS_FRICTION_3D_NSGS (local FC3D_ONECONTACT_NSN_GP_HYBRID, "
                            "full error each sweep)",
                            "3-D Coulomb cone per contact, solved to siconos.tolerance within siconos.iterations; "
                            "siconos.solver unused"}
            : EngineSetting{"siconos.osnsp", std::string("FrictionContact(2), ") + solver_name(options().integer("solver")),
                            "exact 2-D Coulomb friction-contact problem per step"},
        {"siconos.integrator", "MoreauJeanOSI(theta, gamma), TimeStepping",
         "velocity-level impulses; theta 0.5 = paper eq. (1) in flight"},
        scene_.three_d()
            ? EngineSetting{"siconos.model",
                            "LagrangianLinearTIDS q=(x,y,z) per sphere, LagrangianLinearTIR y=(n.q-radius, t.q, t2.q)",
                            "in space; t the fall line uphill, t2 across it; spheres do not rotate; body-foot no contact"}
            : EngineSetting{"siconos.model",
                            "LagrangianLinearTIDS q=(x,z) per sphere, LagrangianLinearTIR y=(n.q-radius, t.q)",
                            "planar; spheres do not rotate; body-foot no contact"},
        {"siconos.stance", "foot contact impulse along n over dt > 0", ""},
    };
  }

  siconos::Scene scene_;
};

}  // namespace

EngineCapabilities siconos_engine_capabilities() {
  // Integrator: Moreau-Jean at the default theta 0.5 integrates constant forces as paper eq. (1)
  // (ENGINE.md). Restitution: the Newton impact law's normal coefficient. A 3-D scene:
  // q = (x, y, z) per sphere and FrictionContact(3) (siconos_scene.hpp).
  return {Integrator::paper_eq1, FrictionModel::single_coulomb, true, "", true};
}

std::span<const OptionSpec> siconos_engine_options() { return siconos::kOptions; }

std::unique_ptr<Engine> make_siconos_engine(ModelPtr model) {
  return std::make_unique<SiconosEngine>(std::move(model));
}

}  // namespace hopslope

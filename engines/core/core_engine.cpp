// The core model (docs/definition.md §3) behind the Engine interface: a thin adapter over
// hopslope_core's core_step(), the same shape as every other engine.
#include <memory>

#include "hopslope/core_contact.hpp"
#include "hopslope/core_model.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/engine_options.hpp"
#include "hopslope/snapshot.hpp"

namespace hopslope {
namespace {

class CoreEngine final : public Engine {
 public:
  explicit CoreEngine(const Model& m) : model_(make_core_model(m)), state_(make_core_state(m)) {
    const EngineOptions no_options("core", {}, m);  // core has no settings: any "core.*" key is refused
  }

  std::string_view name() const override { return "core"; }

  void step(const Actuation& act) override { core_step(model_, state_, act); }

  Observation observe() const override {
    return {state_.time_s, state_.s, state_.phase};
  }

  ContactReport contact() const override { return core_contact_report(model_, state_); }

  // The one snapshot format (snapshot.hpp): the header, then the state and the phase.
  EngineSnapshot save() const override {
    const HopperState& s = state_.s;
    SnapshotWriter w("core", model_.dt_s, {state_.sample, state_.normal_force_N, false}, 9);
    w.put({x_of(s.body_pos_m), z_of(s.body_pos_m), x_of(s.body_vel_m_s), z_of(s.body_vel_m_s), x_of(s.foot_pos_m), z_of(s.foot_pos_m),
           x_of(s.foot_vel_m_s), z_of(s.foot_vel_m_s), state_.phase == ContactPhase::stance ? 1.0 : 0.0});
    return w.finish();
  }

  void restore(const EngineSnapshot& snap) override {
    SnapshotReader r(snap, "core", model_.dt_s);
    const double* d = r.take(9);
    r.finish();
    HopperState& s = state_.s;
    s.body_pos_m = {d[0], d[1]};
    s.body_vel_m_s = {d[2], d[3]};
    s.foot_pos_m = {d[4], d[5]};
    s.foot_vel_m_s = {d[6], d[7]};
    state_.phase = d[8] != 0.0 ? ContactPhase::stance : ContactPhase::flight;
    state_.sample = r.header().sample;
    state_.normal_force_N = r.header().foot_normal_N;
    state_.time_s = snap.time_s;
  }

  std::vector<EngineSetting> settings() const override {
    return {{"core.integrator", to_string(model_.integrator), "paper_eq1 = paper eq. (1)"},
            {"core.impact", "plastic (paper eq. 4: a_f = -v_f/dt)", "restitution must be 0"},
            {"core.friction", "Coulomb, mu_static to hold, mu_kinetic to slide", "docs/definition.md section 3"},
            {"core.contact", "unilateral: liftoff when N = -n.F <= 0; no position correction", ""}};
  }

 private:
  CoreModel model_;
  CoreState state_;
};

}  // namespace

// The core copies its few constants into CoreModel and keeps nothing else of the model.
EngineCapabilities core_engine_capabilities() {
  // The integrator is the scenario's own (sim.integrator); paper_eq1 by default.
  return {Integrator::paper_eq1, FrictionModel::static_and_kinetic, false, kCoreNoRestitution};
}

// The core has no settings: every modelling choice is a scenario parameter.
std::span<const OptionSpec> core_engine_options() { return {}; }

std::unique_ptr<Engine> make_core_engine(ModelPtr model) { return std::make_unique<CoreEngine>(*model); }

}  // namespace hopslope

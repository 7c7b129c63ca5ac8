// An engine plugin built outside the hopslope tree, against the installed package only:
// the paper's discrete-time model (hopslope_core's core_step) behind the Engine interface,
// registered as engine "core_plugin". It is the smallest complete plugin (a template for a
// real adapter: replace the CoreModel with your simulator) and, being the same physics as
// the built-in engine "core", it measures what loading through the plugin ABI costs
// (bench/bench_plugin.cpp) and passes `hopslope conformance` with core's tolerances.
#include <memory>
#include <string>
#include <vector>

#include "hopslope/core_model.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/engine_options.hpp"
#include "hopslope/plugin.hpp"
#include "hopslope/snapshot.hpp"

namespace {

using namespace hopslope;

constexpr const char* kName = "core_plugin";

class CorePluginEngine final : public Engine {
 public:
  explicit CorePluginEngine(ModelPtr m) : model_ptr_(std::move(m)), model_(make_core_model(*model_ptr_)),
                                          state_(make_core_state(*model_ptr_)) {
    const EngineOptions no_options(kName, {}, *model_ptr_);  // no settings of its own: any "core_plugin.*" is refused
  }

  std::string_view name() const override { return kName; }
  void step(const Actuation& act) override { core_step(model_, state_, act); }
  Observation observe() const override { return {state_.time_s, state_.s, state_.phase}; }

  ContactReport contact() const override {
    ContactReport r;
    r.normal_force_N = state_.normal_force_N;
    const double c = model_.slope.clearance(state_.s.foot_pos_m, model_.hopper.foot_radius_m);
    r.penetration_m = c < 0.0 ? -c : 0.0;
    r.body_touched_ground = model_.slope.clearance(state_.s.body_pos_m, model_.hopper.body_radius_m) <= 0.0;
    return r;
  }

  // The one snapshot format (hopslope/snapshot.hpp): the header, then the state and the phase.
  EngineSnapshot save() const override {
    const HopperState& s = state_.s;
    SnapshotWriter w(kName, model_.dt_s, {state_.sample, state_.normal_force_N, false}, 9);
    w.put({x_of(s.body_pos_m), z_of(s.body_pos_m), x_of(s.body_vel_m_s), z_of(s.body_vel_m_s), x_of(s.foot_pos_m), z_of(s.foot_pos_m),
           x_of(s.foot_vel_m_s), z_of(s.foot_vel_m_s), state_.phase == ContactPhase::stance ? 1.0 : 0.0});
    return w.finish();
  }

  void restore(const EngineSnapshot& snap) override {
    SnapshotReader r(snap, kName, model_.dt_s);  // throws SnapshotError for anything but its own
    const double* d = r.take(9);
    r.finish();
    HopperState& s = state_.s;
    s.body_pos_m = Vec3{d[0], 0.0, d[1]};  // a planar engine: y is 0
    s.body_vel_m_s = Vec3{d[2], 0.0, d[3]};
    s.foot_pos_m = Vec3{d[4], 0.0, d[5]};
    s.foot_vel_m_s = Vec3{d[6], 0.0, d[7]};
    state_.phase = d[8] != 0.0 ? ContactPhase::stance : ContactPhase::flight;
    state_.sample = r.header().sample;
    state_.normal_force_N = r.header().foot_normal_N;
    state_.time_s = snap.time_s;
  }

  std::vector<EngineSetting> settings() const override {
    return {{"core_plugin.integrator", to_string(model_.integrator), "the scenario's integrator (paper_eq1 = paper eq. (1))"},
            {"core_plugin.model", "hopslope_core core_step, loaded as a plugin", "the physics of the built-in engine core"}};
  }

 private:
  ModelPtr model_ptr_;
  CoreModel model_;
  CoreState state_;
};

std::unique_ptr<Engine> make_core_plugin_engine(ModelPtr model) { return std::make_unique<CorePluginEngine>(std::move(model)); }

ConformanceTolerances core_plugin_tolerances() {
  // The physics is core's, so are its tolerances (engines/core/core_tolerances.cpp).
  ConformanceTolerances t;
  t.flight_com_m = 1e-12;
  t.spring_omega_rel = 1e-4;
  t.flight_energy_rel = 7e-3;  // eq. (1) grows the leg oscillation's energy by ½(ωΔt)² per sample
  t.touchdown_time_s = 1e-5;
  t.stance_duration_rel = 2e-3;
  t.slide_accel_rel = 1e-9;
  t.hold_slip_m = 0.0;
  t.landing_stop_m = 0.0;
  t.landing_mu_shift_m = 0.0;
  t.pre_touchdown_vs_core_m = 0.0;  // the same arithmetic as core
  t.pre_touchdown_same_integrator_m = 0.0;
  t.restore_repeat_m = 0.0;
  return t;
}

}  // namespace

HOPSLOPE_ENGINE_PLUGIN((hopslope::EngineInfo{
    kName, "the paper's discrete-time model (hopslope_core), built out of tree as a plugin",
    {hopslope::Integrator::paper_eq1, hopslope::FrictionModel::static_and_kinetic, false, hopslope::kCoreNoRestitution, false},
    &make_core_plugin_engine, core_plugin_tolerances()}))

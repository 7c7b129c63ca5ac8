// The core model (docs/definition.md §3) behind the Engine interface: a thin adapter over
// hopslope_core's core_step(), the same shape as every other engine.
#include <memory>

#include "hopslope/core3d.hpp"
#include "hopslope/core_contact.hpp"
#include "hopslope/core_model.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/engine_options.hpp"
#include "hopslope/snapshot.hpp"
#include "hopslope/touchdown_friction.hpp"

namespace hopslope {
namespace {

class CoreEngine final : public Engine {
 public:
  explicit CoreEngine(const Model& m)
      : model_(make_core_model(m)),
        state_(make_core_state(m)),
        friction_(m.ground(), m.scenario().sensing.seed, m.slope().tangent.dot(m.start().foot_pos_m)),
        three_d_(m.three_d()) {
    const EngineOptions no_options("core", {}, m);  // core has no settings: any "core.*" key is refused
    if (friction_.active()) use(friction_.current());
  }

  std::string_view name() const override { return "core"; }

  // With mu_sigma > 0 the next touchdown's pair goes into the CoreModel's mu_static and
  // mu_kinetic (all the kernel reads) when a stance ends; with patches (mu_patch_m > 0),
  // when the foot enters another patch.
  // A run in space takes the 3-D core's sample (core3d.hpp), a planar one the planar
  // kernel's; on a planar scenario the two give the same bits.
  void step(const Actuation& act) override {
    if (three_d_) core3_step(model_, state_, act.force_on_body_N);
    else core_step(model_, state_, act);
    if (friction_.active() &&
        friction_.after_sample(state_.phase == ContactPhase::stance,
                               model_.slope.clearance(state_.s.foot_pos_m, model_.hopper.foot_radius_m),
                               model_.slope.tangent.dot(state_.s.foot_pos_m)))
      use(friction_.current());
  }

  Observation observe() const override {
    return {state_.time_s, state_.s, state_.phase};
  }

  ContactReport contact() const override { return core_contact_report(model_, state_); }

  // The one snapshot format (snapshot.hpp): the header, then the state and the phase.
  EngineSnapshot save() const override {
    const HopperState& s = state_.s;
    SnapshotWriter w("core", model_.dt_s, {state_.sample, state_.normal_force_N, false}, 13);
    for (const Vec3* v : {&s.body_pos_m, &s.body_vel_m_s, &s.foot_pos_m, &s.foot_vel_m_s}) w.put({x_of(*v), y_of(*v), z_of(*v)});
    w.put({state_.phase == ContactPhase::stance ? 1.0 : 0.0});
    if (friction_.active()) w.put({static_cast<double>(friction_.touchdown()), friction_.in_stance() ? 1.0 : 0.0});
    return w.finish();
  }

  void restore(const EngineSnapshot& snap) override {
    SnapshotReader r(snap, "core", model_.dt_s);
    const double* d = r.take(13);
    const double touchdown = friction_.active() ? r.next() : 0.0;
    const double in_stance = friction_.active() ? r.next() : 0.0;
    r.finish();
    if (!(touchdown >= 0.0 && touchdown <= 9e15 && touchdown == static_cast<double>(static_cast<long long>(touchdown))))
      throw SnapshotError("core: bad touchdown count");
    HopperState& s = state_.s;
    s.body_pos_m = Vec3{d[0], d[1], d[2]};
    s.body_vel_m_s = Vec3{d[3], d[4], d[5]};
    s.foot_pos_m = Vec3{d[6], d[7], d[8]};
    s.foot_vel_m_s = Vec3{d[9], d[10], d[11]};
    state_.phase = d[12] != 0.0 ? ContactPhase::stance : ContactPhase::flight;
    state_.sample = r.header().sample;
    state_.normal_force_N = r.header().foot_normal_N;
    state_.time_s = snap.time_s;
    if (friction_.active()) {
      friction_.restore(static_cast<long long>(touchdown), in_stance != 0.0, model_.slope.tangent.dot(s.foot_pos_m));
      use(friction_.current());
    }
  }

  std::vector<EngineSetting> settings() const override {
    std::vector<EngineSetting> out{{"core.integrator", to_string(model_.integrator), "paper_eq1 = paper eq. (1)"},
                                   {"core.scene", three_d_ ? "3-D (core3d: circular friction cone)" : "planar (x-z)",
                                    "scene_3d, slope_heading_deg, tilt_azimuth_deg"},
                                   {"core.impact", "plastic (paper eq. 4: a_f = -v_f/dt)", "restitution must be 0"},
                                   {"core.friction", "Coulomb, mu_static to hold, mu_kinetic to slide", "docs/definition.md section 3"},
                                   {"core.contact", "unilateral: liftoff when N = -n.F <= 0; no position correction", ""}};
    if (friction_.patches())
      out.push_back({"core.mu_per_patch", "mu_static_j, mu_kinetic_j",
                     "mu_sigma > 0, mu_patch_m > 0: patch j's pair (docs/realism.md), j = floor(s / mu_patch_m) of the foot's along-slope coordinate s after every sample"});
    else if (friction_.active())
      out.push_back({"core.mu_per_touchdown", "mu_static_k, mu_kinetic_k",
                     "mu_sigma > 0: each touchdown k's pair is drawn (docs/realism.md), put in when the foot is 1 mm clear after the stance before it"});
    return out;
  }

 private:
  void use(const FrictionPair& p) {
    model_.mu_static = p.mu_static;
    model_.mu_kinetic = p.mu_kinetic;
  }

  CoreModel model_;
  CoreState state_;
  TouchdownFriction friction_;
  bool three_d_;
};

}  // namespace

// The core copies its few constants into CoreModel and keeps nothing else of the model.
EngineCapabilities core_engine_capabilities() {
  // The integrator is the scenario's own (sim.integrator); paper_eq1 by default.
  return {Integrator::paper_eq1, FrictionModel::static_and_kinetic, false, kCoreNoRestitution, true};
}

// The core has no settings: every modelling choice is a scenario parameter.
std::span<const OptionSpec> core_engine_options() { return {}; }

std::unique_ptr<Engine> make_core_engine(ModelPtr model) { return std::make_unique<CoreEngine>(*model); }

}  // namespace hopslope

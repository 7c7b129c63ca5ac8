#include "hopslope/rigid_engine.hpp"

#include <string>
#include <utility>

namespace hopslope {

RigidEngine::RigidEngine(std::string_view name, ModelPtr model, std::span<const OptionSpec> options)
    : name_(name),
      model_(std::move(model)),
      options_(name, options, *model_),
      friction_(model_->ground(), model_->scenario().sensing.seed, model_->slope().tangent.dot(model_->start().foot_pos_m)),
      kinetic_(options_.flag(kUseKineticMu.key)),
      mu_(kinetic_ ? friction_.current().mu_kinetic : friction_.current().mu_static) {}

void RigidEngine::step(const Actuation& act) {
  if (fault_.raised) return;  // the library's state is not to be trusted after a report
  const InternalForces f = internal_forces(model_->hopper(), read_state(), act);
  if (!advance(f)) return;
  ++sample_;
  time_s_ = static_cast<double>(sample_) * model_->dt_s();
  if (!friction_.active()) return;
  const Vec3 foot = read_state().foot_pos_m;
  if (friction_.after_sample(foot_normal_N_ > 0.0, model_->slope().clearance(foot, model_->hopper().foot_radius_m),
                             model_->slope().tangent.dot(foot))) {
    mu_ = kinetic_ ? friction_.current().mu_kinetic : friction_.current().mu_static;
    set_mu(mu_);
  }
}

Observation RigidEngine::observe() const {
  return {time_s_, read_state(), foot_normal_N_ > 0.0 ? ContactPhase::stance : ContactPhase::flight};
}

ContactReport RigidEngine::contact() const {
  ContactReport r;
  r.normal_force_N = foot_normal_N_;
  const double c = model_->slope().clearance(read_state().foot_pos_m, model_->hopper().foot_radius_m);
  r.penetration_m = c < 0.0 ? -c : 0.0;
  r.body_touched_ground = body_touched_;
  return r;
}

EngineSnapshot RigidEngine::save() const {
  SnapshotWriter w(name_, model_->dt_s(), {sample_, foot_normal_N_, body_touched_});
  save_state(w);
  if (friction_.active())  // after the engine's own values
    w.put({static_cast<double>(friction_.touchdown()), friction_.in_stance() ? 1.0 : 0.0});
  return w.finish();
}

void RigidEngine::restore(const EngineSnapshot& snap) {
  SnapshotReader r(snap, name_, model_->dt_s());
  restore_state(r);
  const double touchdown = friction_.active() ? r.next() : 0.0;
  const double in_stance = friction_.active() ? r.next() : 0.0;
  r.finish();
  if (!(touchdown >= 0.0 && touchdown <= 9e15 && touchdown == static_cast<double>(static_cast<long long>(touchdown))))
    throw SnapshotError(std::string(name_) + ": bad touchdown count");
  sample_ = r.header().sample;
  time_s_ = snap.time_s;
  foot_normal_N_ = r.header().foot_normal_N;
  body_touched_ = r.header().body_touched;
  if (friction_.active()) {
    friction_.restore(static_cast<long long>(touchdown), in_stance != 0.0, model_->slope().tangent.dot(read_state().foot_pos_m));
    mu_ = kinetic_ ? friction_.current().mu_kinetic : friction_.current().mu_static;
    set_mu(mu_);
  }
}

std::vector<EngineSetting> RigidEngine::settings() const {
  std::vector<EngineSetting> out = facts();
  for (EngineSetting& s : options_.settings()) out.push_back(std::move(s));
  if (friction_.patches())
    out.push_back({std::string(name_) + ".mu_per_patch", kinetic_ ? "mu_kinetic_j" : "mu_static_j",
                   "mu_sigma > 0, mu_patch_m > 0: the Coulomb mu above is replaced by patch j's draw (docs/realism.md), "
                   "j = floor(s / mu_patch_m) of the foot's along-slope coordinate s after every sample"});
  else if (friction_.active())
    out.push_back({std::string(name_) + ".mu_per_touchdown", kinetic_ ? "mu_kinetic_k" : "mu_static_k",
                   "mu_sigma > 0: the Coulomb mu above is replaced at every touchdown k by this draw "
                   "(docs/realism.md), put in when the foot is 1 mm clear after the stance before it"});
  return out;
}

std::string_view RigidEngine::fault() const {
  return fault_.raised ? std::string_view(fault_.message) : std::string_view();
}

}  // namespace hopslope

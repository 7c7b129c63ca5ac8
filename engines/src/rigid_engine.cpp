#include "hopslope/rigid_engine.hpp"

#include <utility>

namespace hopslope {

RigidEngine::RigidEngine(std::string_view name, ModelPtr model, std::span<const OptionSpec> options)
    : name_(name),
      model_(std::move(model)),
      options_(name, options, *model_),
      mu_(options_.flag(kUseKineticMu.key) ? model_->ground().mu_kinetic : model_->ground().mu_static) {}

void RigidEngine::step(const Actuation& act) {
  if (fault_.raised) return;  // the library's state is not to be trusted after a report
  const InternalForces f = internal_forces(model_->hopper(), read_state(), act);
  if (!advance(f)) return;
  ++sample_;
  time_s_ = static_cast<double>(sample_) * model_->dt_s();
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
  return w.finish();
}

void RigidEngine::restore(const EngineSnapshot& snap) {
  SnapshotReader r(snap, name_, model_->dt_s());
  restore_state(r);
  r.finish();
  sample_ = r.header().sample;
  time_s_ = snap.time_s;
  foot_normal_N_ = r.header().foot_normal_N;
  body_touched_ = r.header().body_touched;
}

std::vector<EngineSetting> RigidEngine::settings() const {
  std::vector<EngineSetting> out = facts();
  for (EngineSetting& s : options_.settings()) out.push_back(std::move(s));
  return out;
}

std::string_view RigidEngine::fault() const {
  return fault_.raised ? std::string_view(fault_.message) : std::string_view();
}

}  // namespace hopslope

#pragma once
// What every rigid-body adapter (Bullet, ODE, MuJoCo) shares, written once: the model and
// the option table, the sample count and the time (time = samples x dt, in every engine),
// the internal_forces() call, observe() and contact(), the Coulomb mu (mu_static, or
// mu_kinetic with "<engine>.use_kinetic_mu" = 1, a row every rigid engine has), the
// snapshot format (snapshot.hpp), settings() and the fault record, and friction that varies
// per touchdown (touchdown_friction.hpp: the base draws, the adapter's set_mu() hands the
// coefficient to its library). An adapter supplies
// its scene and a few hooks: read the state, advance one sample under the given forces
// (and report the contact), save and restore its own state, its fixed settings.
// (Restitution is refused by the registry from the engine's declared capabilities.)
#include <span>
#include <string_view>
#include <vector>

#include "hopslope/engine.hpp"
#include "hopslope/engine_fault.hpp"
#include "hopslope/engine_options.hpp"
#include "hopslope/snapshot.hpp"
#include "hopslope/touchdown_friction.hpp"

namespace hopslope {

// The row every rigid engine's table starts with (kRigidOptions below).
inline constexpr OptionSpec kUseKineticMu{"use_kinetic_mu", 0, 0, 1, OptionType::flag, "", "0: mu_static, 1: mu_kinetic"};

class RigidEngine : public Engine {
 public:
  std::string_view name() const final { return name_; }
  void step(const Actuation& act) final;
  Observation observe() const final;
  ContactReport contact() const final;
  EngineSnapshot save() const final;
  void restore(const EngineSnapshot& snap) final;
  std::vector<EngineSetting> settings() const final;
  std::string_view fault() const final;

 protected:
  // `options`: the engine's table; it must hold kUseKineticMu.
  RigidEngine(std::string_view name, ModelPtr model, std::span<const OptionSpec> options);

  // ---- Hooks. ----
  // Both centres and velocities, in hopslope's (x, z) frame.
  virtual HopperState read_state() const = 0;
  // Applies the two forces and advances the SDK one sample of dt, then calls
  // set_contact() with what the ground did in that sample. Returns false if the library's
  // call was left by a jump (fault_.broken): the sample did not complete. Must not allocate.
  virtual bool advance(const InternalForces& f) = 0;
  // The engine's own values of a snapshot (after the common header), and their restore.
  virtual void save_state(SnapshotWriter& w) const = 0;
  virtual void restore_state(SnapshotReader& r) = 0;
  // The settings that are not options (SDK version, shapes, derived values), in order.
  virtual std::vector<EngineSetting> facts() const = 0;
  // Friction that varies per touchdown (mu_sigma > 0): called between samples, after the
  // sample whose contact ended a stance (and after a restore), with the one Coulomb
  // coefficient of the next touchdown (with patches, mu_patch_m > 0: after any sample whose
  // foot has entered another patch, stance or flight, with that patch's); the adapter puts
  // it into its library so that the next sample's contacts use it. Never called with
  // mu_sigma 0. Must not allocate.
  virtual void set_mu(double mu) = 0;

  void set_contact(double foot_normal_N, bool body_touched) {
    foot_normal_N_ = foot_normal_N;
    body_touched_ = body_touched;
  }
  const Model& model() const { return *model_; }
  const EngineOptions& options() const { return options_; }
  // The Coulomb coefficient in force: the ground's (mu_static, or mu_kinetic with
  // use_kinetic_mu), or with mu_sigma > 0 that of the current touchdown's draw.
  double mu() const { return mu_; }
  // The ground's coefficient before any draw (= mu() with mu_sigma 0): the one the
  // settings report.
  double base_mu() const { return kinetic_ ? model_->ground().mu_kinetic : model_->ground().mu_static; }
  long long sample() const { return sample_; }

  // For libraries that report errors through a callback (engine_fault.hpp); the base
  // stops stepping once it is raised and fault() reports it.
  EngineFault fault_;

 private:
  std::string_view name_;
  ModelPtr model_;
  EngineOptions options_;
  TouchdownFriction friction_;
  bool kinetic_;  // use_kinetic_mu
  double mu_;
  long long sample_ = 0;
  double time_s_ = 0.0;
  double foot_normal_N_ = 0.0;  // ground on foot along n over the last sample; > 0: stance
  bool body_touched_ = false;
};

}  // namespace hopslope

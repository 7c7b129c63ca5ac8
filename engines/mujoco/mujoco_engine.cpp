// The hopper in MuJoCo 2.2.2 (Debian libmujoco-dev): the scene of mujoco_scene.hpp on the
// rigid-engine base (rigid_engine.hpp), with MuJoCo's warnings and errors turned into a
// fault of the run. ENGINE.md in this folder documents every setting and its effect.
#include <array>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "hopslope/engine_fault.hpp"
#include "mujoco_scene.hpp"

namespace hopslope {
namespace {

// MuJoCo reports warnings and errors through two process-wide hooks; unset, it prints
// warnings on stdout, appends both to MUJOCO_LOG.TXT in the working folder and exits on an
// error. hopslope's hooks put the message into the fault record of the engine whose MuJoCo
// call runs on this thread (engine_fault.hpp) and, after an error, jump back out of that
// call: the run ends with status engine_error.
struct MujocoFaults {};

void record(EngineFault& f, const char* kind, const char* msg) {
  if (f.raised) return;  // keep the first
  std::snprintf(f.message, sizeof f.message, "MuJoCo %s: %s", kind, msg != nullptr ? msg : "");
  f.raised = true;
}
void on_warning(const char* msg) {
  EngineFault* f = current_engine_fault<MujocoFaults>();
  if (f == nullptr) std::fprintf(stderr, "hopslope: MuJoCo warning: %s\n", msg != nullptr ? msg : "");
  else record(*f, "warning", msg);
}
void on_error(const char* msg) {
  EngineFault* f = current_engine_fault<MujocoFaults>();
  if (f == nullptr || f->jump == nullptr) {
    std::fprintf(stderr, "hopslope: MuJoCo error outside an engine call: %s\n", msg != nullptr ? msg : "");
    std::abort();
  }
  record(*f, "error", msg);
  std::longjmp(*f->jump, 1);
}

const char* warning_name(int w) {
  switch (w) {
    case mjWARN_INERTIA: return "inertia";
    case mjWARN_CONTACTFULL: return "contact buffer full";
    case mjWARN_CNSTRFULL: return "constraint buffer full";
    case mjWARN_VGEOMFULL: return "visual geom buffer full";
    case mjWARN_BADQPOS: return "bad qpos";
    case mjWARN_BADQVEL: return "bad qvel";
    case mjWARN_BADQACC: return "bad qacc";
    case mjWARN_BADCTRL: return "bad ctrl";
    default: return "unknown";
  }
}

class MujocoEngine final : public RigidEngine {
 public:
  explicit MujocoEngine(ModelPtr model) : RigidEngine("mujoco", std::move(model), mujoco::kOptions) {
    mujoco::check_options(this->model(), options());
    {
      const std::lock_guard<std::mutex> lock(mujoco::global_mutex());
      mju_user_warning = &on_warning;
      mju_user_error = &on_error;
    }
    mj_ = mujoco::load_model(mujoco::make_mjcf(this->model(), options(), mu()), this->model().three_d());
    if (!guarded([&] { data_.reset(mj_makeData(mj_.get())); }) || !data_)
      throw std::runtime_error(std::string("mujoco: mj_makeData failed: ") + fault_.message);
    plane_ = mj_name2id(mj_.get(), mjOBJ_GEOM, "slope");
    body_ = mj_name2id(mj_.get(), mjOBJ_GEOM, "body");
    foot_ = mj_name2id(mj_.get(), mjOBJ_GEOM, "foot");
    mjData* d = data_.get();
    mujoco::place_start(this->model(), mj_.get(), d);
    // Check the plane's orientation: its world z axis must be the slope normal n.
    if (!guarded([&] { mj_kinematics(mj_.get(), d); })) throw std::runtime_error(std::string("mujoco: ") + fault_.message);
    const mjtNum* R = d->geom_xmat + 9 * plane_;
    const Slope& sl = this->model().slope();
    if (std::abs(R[2] - x_of(sl.normal)) > 1e-12 || std::abs(R[5] - y_of(sl.normal)) > 1e-12 ||
        std::abs(R[8] - z_of(sl.normal)) > 1e-12)
      throw std::runtime_error("mujoco: slope plane normal does not match the slope's n");
    for (int w = 0; w < mjNWARNING; ++w) warnings_[w] = d->warning[w].number;
  }

  // The standalone MJCF of this engine's scene (hopslope export): make_mjcf() with the
  // adapter's own options and mu, loaded once here so that a file MuJoCo rejects is never
  // written.
  std::string standalone_mjcf(const std::string& comment) const {
    const mujoco::Standalone sa{comment};
    std::string xml = mujoco::make_mjcf(model(), options(), mu(), &sa);
    const mujoco::MjModelPtr check = mujoco::load_model(xml, model().three_d());
    if (check->ntendon != 1) throw std::runtime_error("mujoco: exported model has no leg tendon");
    return xml;
  }

 private:
  template <class Call>
  bool guarded(Call&& call) {
    return guarded_call<MujocoFaults>(fault_, std::forward<Call>(call));
  }

  HopperState read_state() const override { return mujoco::state(mj_.get(), data_.get()); }

  bool advance(const InternalForces& f) override {
    const mjModel* m = mj_.get();
    mjData* d = data_.get();
    mujoco::apply(m, d, f);
    if (!guarded([&] { mj_step(m, d); }) && fault_.broken) return false;
    // mj_step = mj_forward at the start state + integration: the contact list and the
    // constraint forces left in mjData are the ones that acted over this sample (for RK4:
    // those of its last stage).
    double normal_N = 0.0;
    bool body_touched = false;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if ((c.geom1 != plane_ && c.geom2 != plane_) || c.exclude != 0 || c.efc_address < 0) continue;
      if (c.geom1 == foot_ || c.geom2 == foot_) {
        mjtNum f6[6];
        mj_contactForce(m, d, i, f6);  // contact frame: f6[0] is the normal force
        normal_N += f6[0];
      } else if (c.geom1 == body_ || c.geom2 == body_) {
        body_touched = true;
      }
    }
    set_contact(normal_N, body_touched);
    for (int w = 0; w < mjNWARNING; ++w) {
      if (d->warning[w].number != warnings_[w] && !fault_.raised) {
        // mj_step resets the data on a bad qacc; never continue silently.
        std::snprintf(fault_.message, sizeof fault_.message, "MuJoCo warning %d (%s) at t = %.17g", w,
                      warning_name(w), d->time);
        fault_.raised = true;
      }
    }
    return true;
  }

  // mjModel::geom_friction[0] (sliding) of the three geoms: mj_collision mixes the pair's
  // coefficients (max, equal priority) into each new mjContact::friction at every
  // mj_step, so the next step's contacts use it. mjModel is the adapter's own copy.
  void set_mu(double mu) override {
    for (int g : {plane_, body_, foot_}) mj_->geom_friction[3 * g] = mu;
  }

  // qpos, qvel and qacc_warmstart (the solver's warm start). Nothing else in mjData carries
  // over between steps: mj_forward rebuilds contacts and constraint forces from the state,
  // so a restored run continues bit for bit.
  void save_state(SnapshotWriter& w) const override {
    const mjData* d = data_.get();
    for (const mjtNum* a : {d->qpos, d->qvel, d->qacc_warmstart})
      for (int i = 0; i < mj_->nq; ++i) w.put(a[i]);
  }
  void restore_state(SnapshotReader& r) override {
    mjData* d = data_.get();
    for (mjtNum* a : {d->qpos, d->qvel, d->qacc_warmstart}) {
      const double* v = r.take(static_cast<std::size_t>(mj_->nq));
      for (int i = 0; i < mj_->nq; ++i) a[i] = v[i];
    }
    d->time = static_cast<double>(r.header().sample) * model().dt_s();
  }

  std::vector<EngineSetting> facts() const override {
    const auto fmt = [](double v) { return format_double(v); };
    const mjModel* m = mj_.get();
    const mjtNum* sr = m->geom_solref + mjNREF * foot_;
    const mjtNum* si = m->geom_solimp + mjNIMP * foot_;
    return {
        {"mujoco.version", mj_versionString(), "libmujoco at run time"},
        {"mujoco.timestep", fmt(m->opt.timestep), "s, = sim.dt_s; one mj_step per sample"},
        {"mujoco.mu", fmt(base_mu()),
         options().flag("use_kinetic_mu") ? "Coulomb mu = ground.mu_kinetic (on both geoms)"
                                          : "Coulomb mu = ground.mu_static (on both geoms)"},
        {"mujoco.solref", fmt(sr[0]) + " " + fmt(sr[1]),
         sr[0] > 0 ? "timeconst s, dampratio (refsafe: timeconst >= 2 dt)" : "direct form -stiffness, -damping"},
        {"mujoco.solimp", fmt(si[0]) + " " + fmt(si[1]) + " " + fmt(si[2]) + " " + fmt(si[3]) + " " + fmt(si[4]),
         "dmin dmax width(m) midpoint power"},
        {"mujoco.margin", fmt(m->geom_margin[foot_]), "m, contact margin and gap 0 on every geom"},
        {"mujoco.condim", std::to_string(m->geom_condim[foot_]),
         std::string("normal + 2 sliding friction directions; ") +
             (options().flag("elliptic_cone") ? "elliptic cone (circular for isotropic mu)" : "pyramidal cone (4 edges)")},
        {"mujoco.joints", model().three_d() ? "3 slide joints per sphere (x, y, z); armature, damping, stiffness, frictionloss 0"
                                            : "2 slide joints per sphere (x, z); armature, damping, stiffness, frictionloss 0",
         "no rotational joint: the spheres cannot rotate"},
        {"mujoco.restitution", "0 (none in MuJoCo; overdamped soft contact, see solref)", ""},
        {"mujoco.body_foot_contact", "excluded", "the leg is the external spring"},
    };
  }

  mujoco::MjModelPtr mj_;
  mujoco::DataPtr data_;
  int plane_ = -1, body_ = -1, foot_ = -1;
  std::array<int, mjNWARNING> warnings_{};
};

}  // namespace

EngineCapabilities mujoco_engine_capabilities() {
  // mujoco.integrator = 0 (Euler, the default) is semi-implicit; 1 (RK4) and 2 (implicit)
  // are none of core's.
  return {Integrator::semi_implicit_euler, FrictionModel::single_coulomb, false,
          "mujoco has no restitution coefficient; only 0 is supported (the contact is an overdamped soft constraint)",
          true};
}

std::span<const OptionSpec> mujoco_engine_options() { return mujoco::kOptions; }

// hopslope export (hopslope/scene_export.hpp): the adapter's scene as standalone MJCF.
std::string mujoco_export_scene(ModelPtr model, const std::string& comment) {
  if (model->ground().mu_sigma != 0.0)
    throw ParamError("mu_sigma", "a friction drawn per touchdown cannot be written into an MJCF file (export needs mu_sigma = 0)");
  if (comment.find("--") != std::string::npos) throw std::logic_error("mujoco export: '--' inside an XML comment");
  const MujocoEngine engine(std::move(model));
  return engine.standalone_mjcf(
      " The scene of hopslope's MuJoCo adapter, written by the code that builds the adapter's model. The leg spring is\n"
      " the tendon 'leg' (stiffness k, springlength d0; in the adapter the same force goes through qfrc_applied).\n"
      " No controller: the hopper runs passively (hopslope's control mode none). The start state, at rest, is qpos0\n"
      " (each slide joint's ref) and the keyframe 'start'.\n" +
      comment);
}

std::unique_ptr<Engine> make_mujoco_engine(ModelPtr model) { return std::make_unique<MujocoEngine>(std::move(model)); }

}  // namespace hopslope

// The hopper in MuJoCo 2.2.2 (Debian libmujoco-dev): two spheres, each in its own body
// with two slide joints (x and z, so no rotation and no y motion), on a static plane
// through the origin tilted by phi about y. The leg spring and the actuator pair are
// not MuJoCo elements: they come from hopslope::internal_forces() and are written into
// qfrc_applied before every mj_step. Gravity, integration, contact and friction are
// MuJoCo's. See ENGINE.md in this folder for every setting and its measured effect.
#include <mujoco/mujoco.h>

#include <array>
#include <csetjmp>
#include <utility>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hopslope/engine.hpp"
#include "hopslope/engine_fault.hpp"

namespace hopslope {
namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);
    delete v;
  }
};

// MuJoCo reports warnings and errors through two process-wide hooks, mju_user_warning and
// mju_user_error; unset, it prints warnings on stdout, appends both to MUJOCO_LOG.TXT in
// the working folder and exits on an error. hopslope sets both hooks once: a message goes
// into the fault record of the engine whose MuJoCo call is running on this thread (found
// through a thread-local pointer set only during a guarded call), and after an error the
// call is left by a jump, so the run ends with status engine_error. MuJoCo's model
// compiler swaps both hooks for its own while it runs and puts back what it found, so every
// compile, and the installation of the hooks, holds this one lock (the only mutable static
// of the adapter; it guards the library's globals).
std::mutex& mujoco_global_mutex() {
  static std::mutex m;
  return m;
}

// A warning or an error reported by MuJoCo; after an error (broken) the mjData is only freed.
using MujocoFault = EngineFault;
struct MujocoFaults {};
MujocoFault*& current_fault() { return current_engine_fault<MujocoFaults>(); }

void record_fault(MujocoFault& f, const char* kind, const char* msg) {
  if (f.raised) return;  // keep the first
  std::snprintf(f.message, sizeof f.message, "MuJoCo %s: %s", kind, msg != nullptr ? msg : "");
  f.raised = true;
}

void on_mujoco_warning(const char* msg) {
  MujocoFault* f = current_fault();
  if (f == nullptr) {
    std::fprintf(stderr, "hopslope: MuJoCo warning: %s\n", msg != nullptr ? msg : "");
    return;
  }
  record_fault(*f, "warning", msg);
}

void on_mujoco_error(const char* msg) {
  MujocoFault* f = current_fault();
  if (f == nullptr || f->jump == nullptr) {
    std::fprintf(stderr, "hopslope: MuJoCo error outside an engine call: %s\n", msg != nullptr ? msg : "");
    std::abort();
  }
  record_fault(*f, "error", msg);
  std::longjmp(*f->jump, 1);
}

void install_mujoco_hooks() {
  const std::lock_guard<std::mutex> lock(mujoco_global_mutex());
  mju_user_warning = &on_mujoco_warning;
  mju_user_error = &on_mujoco_error;
}

// Runs `call` with `fault` as this thread's fault record; false if MuJoCo reported
// anything (after an error the call was left by a jump and the mjData must not be used).
template <class Call>
bool guarded(MujocoFault& fault, Call&& call) {
  return guarded_call<MujocoFaults>(fault, std::forward<Call>(call));
}

// Every result-changing MuJoCo setting, read once from the scenario.
struct MujocoSettings {
  bool use_kinetic_mu = false;
  bool elliptic_cone = true;
  int integrator = mjINT_EULER;
  double solref_timeconst_s = 0.0;   // 4 dt by default (refsafe minimum is 2 dt)
  double solref_dampratio = 20.0;
  double solref_stiffness = 0.0;     // > 0 (with damping): MuJoCo's direct form solref = (-k, -b)
  double solref_damping = 0.0;
  // A 0.3 um "skin": impedance mjMINIMP at zero depth rising to 0.99 at 0.3 um (ENGINE.md,
  // "Sliding contact"). With a constant 0.99 a sliding foot hops off the slope.
  double solimp_dmin = mjMINIMP;
  double solimp_dmax = 0.99;
  double solimp_width_m = 3e-7;
  double impratio = 1.0;
  int solver = mjSOL_NEWTON;
  int iterations = 100;
  double tolerance = 1e-10;
  int noslip_iterations = 0;
  bool warmstart = true;
};

int option_int(const Model& sc, std::string_view key, int fallback, int lo, int hi) {
  const double v = engine_option(sc, "mujoco", key, fallback);
  if (!(v >= lo && v <= hi) || v != std::floor(v)) {
    throw ParamError("mujoco." + std::string(key),
                     "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(v);
}

double option_pos(const Model& sc, std::string_view key, double fallback, bool allow_zero) {
  const double v = engine_option(sc, "mujoco", key, fallback);
  if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0)) {
    throw ParamError("mujoco." + std::string(key), allow_zero ? "must be >= 0" : "must be > 0");
  }
  return v;
}

MujocoSettings read_settings(const Model& sc) {
  check_engine_options(sc, "mujoco",
                       {"use_kinetic_mu", "elliptic_cone", "integrator", "solref_timeconst", "solref_dampratio",
                        "solref_stiffness", "solref_damping", "solimp_dmin", "solimp_dmax", "solimp_width",
                        "impratio", "solver", "iterations", "tolerance", "noslip_iterations", "warmstart"});
  MujocoSettings s;
  s.use_kinetic_mu = option_int(sc, "use_kinetic_mu", 0, 0, 1) == 1;
  s.elliptic_cone = option_int(sc, "elliptic_cone", 1, 0, 1) == 1;
  s.integrator = option_int(sc, "integrator", mjINT_EULER, mjINT_EULER, mjINT_IMPLICIT);
  const double dt = sc.dt_s();
  s.solref_timeconst_s = option_pos(sc, "solref_timeconst", 4.0 * dt, false);
  if (s.solref_timeconst_s < 2.0 * dt * (1.0 - 1e-12)) {
    // MuJoCo's refsafe rule would silently replace it by 2 dt; say so instead.
    throw ParamError("mujoco.solref_timeconst", "must be >= 2*dt (MuJoCo clamps smaller values; use "
                                                "mujoco.solref_stiffness/solref_damping for a stiffer contact)");
  }
  s.solref_dampratio = option_pos(sc, "solref_dampratio", 20.0, false);
  s.solref_stiffness = option_pos(sc, "solref_stiffness", 0.0, true);
  s.solref_damping = option_pos(sc, "solref_damping", 0.0, true);
  if ((s.solref_stiffness > 0.0) != (s.solref_damping > 0.0)) {
    throw ParamError("mujoco.solref_stiffness", "the direct form needs both solref_stiffness and solref_damping > 0");
  }
  s.solimp_dmin = option_pos(sc, "solimp_dmin", s.solimp_dmin, false);
  s.solimp_dmax = option_pos(sc, "solimp_dmax", s.solimp_dmax, false);
  for (auto [key, v] : {std::pair{"solimp_dmin", s.solimp_dmin}, std::pair{"solimp_dmax", s.solimp_dmax}}) {
    // MuJoCo silently clamps impedance to [mjMINIMP, mjMAXIMP]; say so instead.
    if (v < mjMINIMP || v > mjMAXIMP) {
      throw ParamError(std::string("mujoco.") + key, "must be in [1e-4, 0.9999] (MuJoCo's mjMINIMP, mjMAXIMP)");
    }
  }
  s.solimp_width_m = option_pos(sc, "solimp_width", s.solimp_width_m, false);
  s.impratio = option_pos(sc, "impratio", 1.0, false);
  s.solver = option_int(sc, "solver", mjSOL_NEWTON, mjSOL_PGS, mjSOL_NEWTON);
  s.iterations = option_int(sc, "iterations", 100, 1, 100000);
  s.tolerance = option_pos(sc, "tolerance", 1e-10, true);
  s.noslip_iterations = option_int(sc, "noslip_iterations", 0, 0, 100000);
  s.warmstart = option_int(sc, "warmstart", 1, 0, 1) == 1;
  return s;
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

const char* integrator_name(int i) {
  switch (i) {
    case mjINT_RK4: return "RK4";
    case mjINT_IMPLICIT: return "implicit";
    default: return "Euler";
  }
}
const char* solver_name(int s) {
  switch (s) {
    case mjSOL_PGS: return "PGS";
    case mjSOL_CG: return "CG";
    default: return "Newton";
  }
}

std::string fmt(double v) { return format_double(v); }

// The MJCF text. Bodies sit at the world origin: each slide joint's qpos is then the
// centre's world coordinate itself (qpos0 = 0), so no offsets enter the state.
std::string make_mjcf(const Model& sc, const MujocoSettings& s, double mu) {
  const HopperDef& h = sc.hopper();
  const double phi = deg_to_rad(sc.ground().slope_deg);
  // Rotation by -phi about y maps the plane's local +z to (-sin phi, 0, cos phi) = n:
  // the surface z = x tan(phi), rising toward +x. Checked in the constructor.
  const double qw = std::cos(-phi / 2.0);
  const double qy = std::sin(-phi / 2.0);
  const std::string solref = s.solref_stiffness > 0.0
                                 ? fmt(-s.solref_stiffness) + " " + fmt(-s.solref_damping)
                                 : fmt(s.solref_timeconst_s) + " " + fmt(s.solref_dampratio);
  const std::string solimp = fmt(s.solimp_dmin) + " " + fmt(s.solimp_dmax) + " " + fmt(s.solimp_width_m) + " 0.5 2";
  std::ostringstream x;
  x << "<mujoco model=\"hopslope\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n"
    << "  <option timestep=\"" << fmt(sc.dt_s()) << "\" gravity=\"0 0 " << fmt(-sc.gravity_m_s2()) << "\""
    << " integrator=\"" << integrator_name(s.integrator) << "\" cone=\"" << (s.elliptic_cone ? "elliptic" : "pyramidal")
    << "\" impratio=\"" << fmt(s.impratio) << "\" solver=\"" << solver_name(s.solver) << "\" iterations=\""
    << s.iterations << "\" tolerance=\"" << fmt(s.tolerance) << "\" noslip_iterations=\"" << s.noslip_iterations
    << "\" jacobian=\"dense\">\n"
    << "    <flag warmstart=\"" << (s.warmstart ? "enable" : "disable") << "\" refsafe=\"enable\"/>\n"
    << "  </option>\n"
    << "  <size nconmax=\"8\" njmax=\"32\"/>\n"
    << "  <default>\n"
    << "    <joint type=\"slide\" limited=\"false\" armature=\"0\" damping=\"0\" stiffness=\"0\" frictionloss=\"0\"/>\n"
    // The same friction, solref and solimp on every geom: MuJoCo mixes friction by max
    // and solref/solimp by solmix weights, so equal values pass through unchanged.
    << "    <geom condim=\"3\" margin=\"0\" gap=\"0\" friction=\"" << fmt(mu) << " 0 0\" solref=\"" << solref
    << "\" solimp=\"" << solimp << "\" solmix=\"1\" priority=\"0\"/>\n"
    << "  </default>\n"
    << "  <worldbody>\n"
    << "    <geom name=\"slope\" type=\"plane\" size=\"0 0 1\" quat=\"" << fmt(qw) << " 0 " << fmt(qy) << " 0\"/>\n"
    << "    <body name=\"body\" pos=\"0 0 0\">\n"
    << "      <joint name=\"body_x\" axis=\"1 0 0\"/>\n"
    << "      <joint name=\"body_z\" axis=\"0 0 1\"/>\n"
    << "      <geom name=\"body\" type=\"sphere\" size=\"" << fmt(h.body_radius_m) << "\" mass=\"" << fmt(h.body_mass_kg)
    << "\"/>\n"
    << "    </body>\n"
    << "    <body name=\"foot\" pos=\"0 0 0\">\n"
    << "      <joint name=\"foot_x\" axis=\"1 0 0\"/>\n"
    << "      <joint name=\"foot_z\" axis=\"0 0 1\"/>\n"
    << "      <geom name=\"foot\" type=\"sphere\" size=\"" << fmt(h.foot_radius_m) << "\" mass=\"" << fmt(h.foot_mass_kg)
    << "\"/>\n"
    << "    </body>\n"
    << "  </worldbody>\n"
    // The leg is a spring computed outside MuJoCo; the two spheres never collide.
    << "  <contact><exclude body1=\"body\" body2=\"foot\"/></contact>\n"
    << "</mujoco>\n";
  return x.str();
}

// mj_loadXML reads files only, so the MJCF goes through a one-file virtual file system.
std::unique_ptr<mjModel, ModelDeleter> load_model(const std::string& xml) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);  // ~2 MB of name buffers: heap, once
  mj_defaultVFS(vfs.get());
  const char* fname = "hopslope.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), fname, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("mujoco: mj_makeEmptyFileVFS failed");
  }
  const int idx = mj_findFileVFS(vfs.get(), fname);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  std::array<char, 1000> err{};
  mjModel* m = nullptr;
  {
    const std::lock_guard<std::mutex> lock(mujoco_global_mutex());  // the compiler swaps the hooks
    m = mj_loadXML(fname, vfs.get(), err.data(), static_cast<int>(err.size()));
  }
  if (m == nullptr) {
    if (std::strstr(err.data(), "allocate") != nullptr) throw std::bad_alloc();
    // Every value in the MJCF comes from a validated parameter; a model MuJoCo still
    // rejects is bad input for this engine.
    throw ParamError("scenario", std::string("MuJoCo cannot build this hopper from these parameters: ") + err.data());
  }
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

class MujocoEngine final : public Engine {
 public:
  explicit MujocoEngine(ModelPtr model)
      : model_(std::move(model)), hopper_(model_->hopper()), slope_(model_->slope()),
        set_(read_settings(*model_)), mu_(set_.use_kinetic_mu ? model_->ground().mu_kinetic : model_->ground().mu_static) {
    install_mujoco_hooks();
    mjmodel_ = load_model(make_mjcf(*model_, set_, mu_));
    if (!guarded(fault_, [&] { data_.reset(mj_makeData(mjmodel_.get())); }) || !data_) {
      throw std::runtime_error(std::string("mujoco: mj_makeData failed: ") + fault_.message);
    }
    mjModel* m = mjmodel_.get();
    if (m->nq != 4 || m->nv != 4 || m->na != 0) throw std::runtime_error("mujoco: unexpected model size");
    plane_geom_ = mj_name2id(m, mjOBJ_GEOM, "slope");
    body_geom_ = mj_name2id(m, mjOBJ_GEOM, "body");
    foot_geom_ = mj_name2id(m, mjOBJ_GEOM, "foot");

    const HopperState& s0 = model_->start();
    mjData* d = data_.get();
    d->qpos[0] = s0.body_pos_m.x;
    d->qpos[1] = s0.body_pos_m.z;
    d->qpos[2] = s0.foot_pos_m.x;
    d->qpos[3] = s0.foot_pos_m.z;
    mju_zero(d->qvel, 4);
    d->time = 0.0;
    // Check the plane's orientation: its world z axis must be the slope normal n.
    if (!guarded(fault_, [&] { mj_kinematics(m, d); })) {
      throw std::runtime_error(std::string("mujoco: ") + fault_.message);
    }
    const mjtNum* R = d->geom_xmat + 9 * plane_geom_;
    if (std::abs(R[2] - slope_.normal.x) > 1e-12 || std::abs(R[5]) > 1e-12 || std::abs(R[8] - slope_.normal.z) > 1e-12) {
      throw std::runtime_error("mujoco: slope plane normal does not match n = (-sin phi, cos phi)");
    }
    for (int w = 0; w < mjNWARNING; ++w) warnings_[w] = d->warning[w].number;
  }

  std::string_view name() const override { return "mujoco"; }

  std::string_view fault() const override { return fault_.raised ? std::string_view(fault_.message) : std::string_view(); }

  void step(const Actuation& act) override {
    if (fault_.raised) return;  // the runner stops at the first fault; never step past it
    const mjModel* m = mjmodel_.get();
    mjData* d = data_.get();
    const InternalForces f = internal_forces(hopper_, state(), act);
    d->qfrc_applied[0] = f.on_body_N.x;
    d->qfrc_applied[1] = f.on_body_N.z;
    d->qfrc_applied[2] = f.on_foot_N.x;
    d->qfrc_applied[3] = f.on_foot_N.z;
    if (!guarded(fault_, [&] { mj_step(m, d); }) && fault_.broken) return;
    // mj_step = mj_forward at the start state + integration: the contact list and the
    // constraint forces left in mjData are the ones that acted over this sample
    // (for RK4: those of its last stage).
    normal_force_N_ = 0.0;
    body_touched_ = false;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      const bool with_plane = c.geom1 == plane_geom_ || c.geom2 == plane_geom_;
      if (!with_plane || c.exclude != 0 || c.efc_address < 0) continue;
      if (c.geom1 == foot_geom_ || c.geom2 == foot_geom_) {
        mjtNum f6[6];
        mj_contactForce(m, d, i, f6);  // contact frame: f6[0] is the normal force
        normal_force_N_ += f6[0];
      } else if (c.geom1 == body_geom_ || c.geom2 == body_geom_) {
        body_touched_ = true;
      }
    }
    for (int w = 0; w < mjNWARNING; ++w) {
      if (d->warning[w].number != warnings_[w] && !fault_.raised) {
        // mj_step resets the data on a bad qacc; never continue silently.
        std::snprintf(fault_.message, sizeof fault_.message, "MuJoCo warning %d (%s) at t = %.17g", w,
                      warning_name(w), d->time);
        fault_.raised = true;
      }
    }
  }

  Observation observe() const override {
    return {data_->time, state(), normal_force_N_ > 0.0 ? ContactPhase::stance : ContactPhase::flight};
  }

  ContactReport contact() const override {
    ContactReport r;
    r.normal_force_N = normal_force_N_;
    const double c = slope_.clearance(state().foot_pos_m, hopper_.foot_radius_m);
    r.penetration_m = c < 0.0 ? -c : 0.0;
    r.body_touched_ground = body_touched_;
    return r;
  }

  // Restores qpos, qvel, act (none here), time and qacc_warmstart (the solver's warm
  // start), plus this adapter's last-sample contact diagnostics. Nothing else in mjData
  // carries over between steps: mj_forward rebuilds contacts and constraint forces from
  // the state, so a restored run continues bit for bit (checked in the scratch driver).
  EngineSnapshot save() const override {
    const mjData* d = data_.get();
    EngineSnapshot snap;
    snap.time_s = d->time;
    snap.data.reserve(14);
    for (int i = 0; i < 4; ++i) snap.data.push_back(d->qpos[i]);
    for (int i = 0; i < 4; ++i) snap.data.push_back(d->qvel[i]);
    for (int i = 0; i < 4; ++i) snap.data.push_back(d->qacc_warmstart[i]);
    snap.data.push_back(normal_force_N_);
    snap.data.push_back(body_touched_ ? 1.0 : 0.0);
    return snap;
  }

  void restore(const EngineSnapshot& snap) override {
    if (snap.data.size() != 14) throw std::invalid_argument("mujoco: snapshot of the wrong size");
    mjData* d = data_.get();
    for (int i = 0; i < 4; ++i) d->qpos[i] = snap.data[static_cast<std::size_t>(i)];
    for (int i = 0; i < 4; ++i) d->qvel[i] = snap.data[static_cast<std::size_t>(4 + i)];
    for (int i = 0; i < 4; ++i) d->qacc_warmstart[i] = snap.data[static_cast<std::size_t>(8 + i)];
    normal_force_N_ = snap.data[12];
    body_touched_ = snap.data[13] != 0.0;
    d->time = snap.time_s;
  }

  std::vector<EngineSetting> settings() const override {
    const mjModel* m = mjmodel_.get();
    const mjtNum* sr = m->geom_solref + mjNREF * foot_geom_;
    const mjtNum* si = m->geom_solimp + mjNIMP * foot_geom_;
    std::vector<EngineSetting> out = {
        {"mujoco.version", mj_versionString(), "libmujoco at run time"},
        {"mujoco.integrator", integrator_name(m->opt.integrator), "0 Euler (semi-implicit), 1 RK4, 2 implicit"},
        {"mujoco.timestep", fmt(m->opt.timestep), "s, = sim.dt_s; one mj_step per sample"},
        {"mujoco.elliptic_cone", m->opt.cone == mjCONE_ELLIPTIC ? "1" : "0", "1 elliptic, 0 pyramidal friction cone"},
        {"mujoco.mu", fmt(m->geom_friction[3 * foot_geom_]),
         set_.use_kinetic_mu ? "Coulomb mu = ground.mu_kinetic (on both geoms)" : "Coulomb mu = ground.mu_static (on both geoms)"},
        {"mujoco.use_kinetic_mu", set_.use_kinetic_mu ? "1" : "0", ""},
        {"mujoco.solref", fmt(sr[0]) + " " + fmt(sr[1]),
         sr[0] > 0 ? "timeconst s, dampratio (refsafe: timeconst >= 2 dt)" : "direct form -stiffness, -damping"},
        {"mujoco.solimp", fmt(si[0]) + " " + fmt(si[1]) + " " + fmt(si[2]) + " " + fmt(si[3]) + " " + fmt(si[4]),
         "dmin dmax width(m) midpoint power"},
        {"mujoco.impratio", fmt(m->opt.impratio), "friction-to-normal impedance ratio (elliptic cone)"},
        {"mujoco.solver", solver_name(m->opt.solver), "0 PGS, 1 CG, 2 Newton"},
        {"mujoco.iterations", std::to_string(m->opt.iterations), ""},
        {"mujoco.tolerance", fmt(m->opt.tolerance), ""},
        {"mujoco.noslip_iterations", std::to_string(m->opt.noslip_iterations), "0 = no noslip post-pass"},
        {"mujoco.warmstart", (m->opt.disableflags & mjDSBL_WARMSTART) ? "0" : "1", "solver warm start from qacc_warmstart"},
        {"mujoco.margin", fmt(m->geom_margin[foot_geom_]), "m, contact margin and gap 0 on every geom"},
        {"mujoco.condim", std::to_string(m->geom_condim[foot_geom_]), "normal + 2 sliding friction directions"},
        {"mujoco.joints", "2 slide joints per sphere (x, z); armature, damping, stiffness, frictionloss 0", ""},
        {"mujoco.restitution", "0 (none in MuJoCo; overdamped soft contact, see solref)", ""},
        {"mujoco.body_foot_contact", "excluded", "the leg is the external spring"},
    };
    return out;
  }

 private:
  HopperState state() const {
    const mjtNum* q = data_->qpos;
    const mjtNum* v = data_->qvel;
    return {{q[0], q[1]}, {v[0], v[1]}, {q[2], q[3]}, {v[2], v[3]}};
  }

  ModelPtr model_;
  const HopperDef& hopper_;
  const Slope& slope_;
  MujocoSettings set_;
  double mu_;
  std::unique_ptr<mjModel, ModelDeleter> mjmodel_;
  std::unique_ptr<mjData, DataDeleter> data_;
  int plane_geom_ = -1;
  int body_geom_ = -1;
  int foot_geom_ = -1;
  std::array<int, mjNWARNING> warnings_{};
  MujocoFault fault_;
  double normal_force_N_ = 0.0;
  bool body_touched_ = false;
};

}  // namespace

EngineCapabilities mujoco_engine_capabilities() {
  // mujoco.integrator = 0 (Euler, the default) is semi-implicit; 1 (RK4) and 2 (implicit)
  // are none of core's.
  return {Integrator::semi_implicit_euler, FrictionModel::single_coulomb, false,
          "mujoco has no restitution coefficient; only 0 is supported (the contact is an overdamped soft constraint)"};
}

std::unique_ptr<Engine> make_mujoco_engine(ModelPtr model) { return std::make_unique<MujocoEngine>(std::move(model)); }

}  // namespace hopslope

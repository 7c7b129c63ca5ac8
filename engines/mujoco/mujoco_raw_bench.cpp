// Adapter overhead, MuJoCo: the slope30 scene built and stepped straight against
// MuJoCo's API, the same scene as engines/mujoco/mujoco_engine.cpp with its default
// settings (the same MJCF text: Euler, elliptic cone, Newton, 100 iterations, tolerance
// 1e-10, solref 4 dt / 20, solimp mjMINIMP 0.99 3e-7 0.5 2, condim 3, margin 0, dense
// Jacobian, warm start on, body-foot contact excluded; loaded from a one-file VFS; the
// same start state and mj_kinematics call), so the final state must equal the adapter's
// bit for bit (counter same_state_as_adapter).
// The raw loop does what any user of MuJoCo must do for this hopper each sample: read
// qpos/qvel, compute the leg spring (hopslope::internal_forces), write qfrc_applied, call
// mj_step, and check mjData's warning counters (the adapter throws on a new warning, since
// mj_step silently resets the data on a bad qacc; kept here too). Left out, as in the raw
// Bullet and ODE loops: the adapter's stance detection after each mj_step (the scan of
// d->contact with mj_contactForce for the foot's normal force and the body touch flag).
// What the adapter adds beyond that: the virtual call and that contact scan.
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bench_common.hpp"
#include "hopslope/engine.hpp"

namespace hopslope::bench {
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

std::string fmt(double v) { return format_double(v); }

// The adapter's MJCF with every mujoco.* option at its default (make_mjcf there).
std::string scene_mjcf(const Scenario& sc) {
  const HopperDef& h = sc.hopper;
  const double phi = deg_to_rad(sc.ground.slope_deg);
  const double qw = std::cos(-phi / 2.0);
  const double qy = std::sin(-phi / 2.0);
  const std::string solref = fmt(4.0 * sc.sim.dt_s) + " " + fmt(20.0);
  const std::string solimp = fmt(mjMINIMP) + " " + fmt(0.99) + " " + fmt(3e-7) + " 0.5 2";
  std::ostringstream x;
  x << "<mujoco model=\"hopslope\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n"
    << "  <option timestep=\"" << fmt(sc.sim.dt_s) << "\" gravity=\"0 0 " << fmt(-sc.sim.gravity_m_s2) << "\""
    << " integrator=\"Euler\" cone=\"elliptic\" impratio=\"" << fmt(1.0) << "\" solver=\"Newton\" iterations=\""
    << 100 << "\" tolerance=\"" << fmt(1e-10) << "\" noslip_iterations=\"" << 0 << "\" jacobian=\"dense\">\n"
    << "    <flag warmstart=\"enable\" refsafe=\"enable\"/>\n"
    << "  </option>\n"
    << "  <size nconmax=\"8\" njmax=\"32\"/>\n"
    << "  <default>\n"
    << "    <joint type=\"slide\" limited=\"false\" armature=\"0\" damping=\"0\" stiffness=\"0\" frictionloss=\"0\"/>\n"
    << "    <geom condim=\"3\" margin=\"0\" gap=\"0\" friction=\"" << fmt(sc.ground.mu_static) << " 0 0\" solref=\""
    << solref << "\" solimp=\"" << solimp << "\" solmix=\"1\" priority=\"0\"/>\n"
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
    << "  <contact><exclude body1=\"body\" body2=\"foot\"/></contact>\n"
    << "</mujoco>\n";
  return x.str();
}

std::unique_ptr<mjModel, ModelDeleter> load_model(const std::string& xml) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const char* fname = "hopslope.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), fname, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("raw mujoco: mj_makeEmptyFileVFS failed");
  const int idx = mj_findFileVFS(vfs.get(), fname);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  std::array<char, 1000> err{};
  mjModel* m = mj_loadXML(fname, vfs.get(), err.data(), static_cast<int>(err.size()));
  if (m == nullptr) throw std::runtime_error(std::string("raw mujoco: mj_loadXML failed: ") + err.data());
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

HopperState raw_run(long long steps) {
  const Scenario sc = slope30("none");
  const HopperDef& h = sc.hopper;
  if (sc.ground.restitution != 0.0) throw std::runtime_error("raw mujoco: restitution must be 0");
  const std::unique_ptr<mjModel, ModelDeleter> model = load_model(scene_mjcf(sc));
  const std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
  if (!data) throw std::runtime_error("raw mujoco: mj_makeData failed");
  const mjModel* m = model.get();
  mjData* d = data.get();
  if (m->nq != 4 || m->nv != 4 || m->na != 0) throw std::runtime_error("raw mujoco: unexpected model size");
  const HopperState s0 = initial_state(sc);
  d->qpos[0] = s0.body_pos_m.x;
  d->qpos[1] = s0.body_pos_m.z;
  d->qpos[2] = s0.foot_pos_m.x;
  d->qpos[3] = s0.foot_pos_m.z;
  mju_zero(d->qvel, 4);
  d->time = 0.0;
  mj_kinematics(m, d);  // the adapter's plane-orientation check runs this once
  std::array<int, mjNWARNING> warnings{};
  for (int w = 0; w < mjNWARNING; ++w) warnings[static_cast<std::size_t>(w)] = d->warning[w].number;

  const Actuation zero{};
  for (long long n = 0; n < steps; ++n) {
    const mjtNum* q = d->qpos;
    const mjtNum* v = d->qvel;
    const HopperState s{{q[0], q[1]}, {v[0], v[1]}, {q[2], q[3]}, {v[2], v[3]}};
    const InternalForces f = internal_forces(h, s, zero);
    d->qfrc_applied[0] = f.on_body_N.x;
    d->qfrc_applied[1] = f.on_body_N.z;
    d->qfrc_applied[2] = f.on_foot_N.x;
    d->qfrc_applied[3] = f.on_foot_N.z;
    mj_step(m, d);
    for (int w = 0; w < mjNWARNING; ++w)
      if (d->warning[w].number != warnings[static_cast<std::size_t>(w)])
        throw std::runtime_error("raw mujoco: warning " + std::to_string(w) + " raised");
  }
  const mjtNum* q = d->qpos;
  const mjtNum* v = d->qvel;
  return {{q[0], q[1]}, {v[0], v[1]}, {q[2], q[3]}, {v[2], v[3]}};
}

void raw_bench(benchmark::State& state, long long steps) {
  HopperState last{};
  for (auto _ : state) last = raw_run(steps);
  set_rate_counters(state, static_cast<double>(steps) * static_cast<double>(state.iterations()), 5e-6);
  check_same_state(state, "mujoco", steps, last);
}

}  // namespace

void register_raw_mujoco() {
  benchmark::RegisterBenchmark("overhead/mujoco/raw/flight", raw_bench, kFlightSteps)->Unit(benchmark::kMillisecond)->MinTime(0.3);
  benchmark::RegisterBenchmark("overhead/mujoco/raw/mixed", raw_bench, kMixedSteps)->Unit(benchmark::kMillisecond)->MinTime(0.3);
  register_interface_overhead("mujoco");
}

}  // namespace hopslope::bench

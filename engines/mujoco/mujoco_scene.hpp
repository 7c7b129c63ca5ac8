#pragma once
// The hopper's scene in MuJoCo 2.2.2, built once here for the adapter (mujoco_engine.cpp)
// and its raw benchmark loop (mujoco_raw_bench.cpp): the option table, the MJCF text, its
// loading, the start state and one sample's forces. Private to engines/mujoco/.
//
// Two spheres, each in its own body with two slide joints (x and z: no rotation, no y
// motion), on a static plane through the origin tilted by phi about y. The leg spring and
// the actuator pair are not MuJoCo elements: they are written into qfrc_applied before
// every mj_step. Gravity, integration, contact and friction are MuJoCo's. ENGINE.md
// documents every setting and its measured effect.
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hopslope/rigid_engine.hpp"
#include "hopslope/text.hpp"

namespace hopslope::mujoco {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr OptionSpec kOptions[] = {
    kUseKineticMu,
    {"elliptic_cone", 1, 0, 1, OptionType::flag, "", "1 elliptic, 0 pyramidal friction cone"},
    {"integrator", mjINT_EULER, mjINT_EULER, mjINT_IMPLICIT, OptionType::integer, "",
     "0 Euler (semi-implicit), 1 RK4, 2 implicit", false, false, "Euler RK4 implicit"},
    // 4 dt by default; MuJoCo's refsafe rule would silently raise anything below 2 dt.
    {"solref_timeconst", 4, 0, kInf, OptionType::number, "s", "contact time constant (default 4 dt, at least 2 dt)", true,
     true},
    {"solref_dampratio", 20, 0, kInf, OptionType::number, "", "contact damping ratio", true},
    // > 0 (with damping): MuJoCo's direct form solref = (-stiffness, -damping).
    {"solref_stiffness", 0, 0, kInf, OptionType::number, "N/m per kg", "direct-form stiffness (0: timeconst form)"},
    {"solref_damping", 0, 0, kInf, OptionType::number, "N s/m per kg", "direct-form damping (0: timeconst form)"},
    // A 0.3 um "skin": impedance mjMINIMP at zero depth rising to 0.99 at 0.3 um (ENGINE.md,
    // "Sliding contact"). With a constant 0.99 a sliding foot hops off the slope. MuJoCo
    // silently clamps impedance to [mjMINIMP, mjMAXIMP]: the bounds say so instead.
    {"solimp_dmin", mjMINIMP, mjMINIMP, mjMAXIMP, OptionType::number, "", "impedance at zero depth"},
    {"solimp_dmax", 0.99, mjMINIMP, mjMAXIMP, OptionType::number, "", "impedance at solimp_width depth"},
    {"solimp_width", 3e-7, 0, kInf, OptionType::number, "m", "depth over which impedance rises", true},
    {"impratio", 1, 0, kInf, OptionType::number, "", "friction-to-normal impedance ratio (elliptic cone)", true},
    {"solver", mjSOL_NEWTON, mjSOL_PGS, mjSOL_NEWTON, OptionType::integer, "", "0 PGS, 1 CG, 2 Newton", false, false,
     "PGS CG Newton"},
    {"iterations", 100, 1, 100000, OptionType::integer},
    {"tolerance", 1e-10, 0, kInf},
    {"noslip_iterations", 0, 0, 100000, OptionType::integer, "", "0 = no noslip post-pass"},
    {"warmstart", 1, 0, 1, OptionType::flag, "", "solver warm start from qacc_warmstart"},
};

// The cross-option rules the table cannot state.
inline void check_options(const Model& m, const EngineOptions& o) {
  if (o.number("solref_timeconst") < 2.0 * m.dt_s() * (1.0 - 1e-12))
    throw ParamError("mujoco.solref_timeconst", "must be >= 2*dt (MuJoCo clamps smaller values; use "
                                                "mujoco.solref_stiffness/solref_damping for a stiffer contact)");
  if ((o.number("solref_stiffness") > 0.0) != (o.number("solref_damping") > 0.0))
    throw ParamError("mujoco.solref_stiffness", "the direct form needs both solref_stiffness and solref_damping > 0");
}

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
using MjModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// MuJoCo's compiler swaps its process-wide warning and error hooks for its own while it
// runs: every compile, and every installation of hooks, holds this one lock.
inline std::mutex& global_mutex() {
  static std::mutex m;
  return m;
}

// The slide joints: (x, z) per sphere, planar; (x, y, z) in space (nq = 6). qpos/qvel/
// qfrc_applied hold the body's, then the foot's.
inline void put(mjtNum* a, int nq, const Vec3& body, const Vec3& foot) {
  if (nq == 4) {
    a[0] = x_of(body), a[1] = z_of(body), a[2] = x_of(foot), a[3] = z_of(foot);
  } else {
    a[0] = x_of(body), a[1] = y_of(body), a[2] = z_of(body), a[3] = x_of(foot), a[4] = y_of(foot), a[5] = z_of(foot);
  }
}
// What a standalone file (hopslope export) adds to the adapter's scene: the leg spring as
// MuJoCo's own spatial tendon, the start state as qpos0 and as a keyframe, and a comment.
struct Standalone {
  std::string comment;  // the text of an XML comment (no "--" in it), written first
};

// The MJCF text. Bodies sit at the world origin: each slide joint's qpos is then the
// centre's world coordinate itself (qpos0 = 0), so no offsets enter the state.
// With `standalone` (hopslope export): every setting above, plus the leg as a spatial
// tendon between two sites at the sphere centres (stiffness k, springlength d0, damping 0),
// each body placed at its start position with joint ref = that coordinate (so qpos0 is the
// start state and qpos is still the world coordinate) and the keyframe "start". Without it
// the text is the adapter's, unchanged.
inline std::string make_mjcf(const Model& m, const EngineOptions& o, double mu, const Standalone* standalone = nullptr) {
  const auto fmt = [](double v) { return format_double(v); };
  const HopperDef& h = m.hopper();
  const double phi = deg_to_rad(m.ground().slope_deg);
  // Rotation by -phi about y maps the plane's local +z to (-sin phi, 0, cos phi) = n: the
  // surface z = x tan(phi), rising toward +x. The adapter checks it.
  const double qw = std::cos(-phi / 2.0);
  const double qy = std::sin(-phi / 2.0);
  // In space the plane is turned by the fall line's heading about z as well:
  // q = q_z(h) q_y(−phi) = (ch·qw, −sh·qy, ch·qy, sh·qw), ch = cos(h/2), sh = sin(h/2).
  const bool three_d = m.three_d();
  const double hd = m.slope().heading_rad;
  const std::string plane_quat =
      three_d ? format_double(std::cos(hd / 2.0) * qw) + " " + format_double(-std::sin(hd / 2.0) * qy) + " " +
                    format_double(std::cos(hd / 2.0) * qy) + " " + format_double(std::sin(hd / 2.0) * qw)
              : format_double(qw) + " 0 " + format_double(qy) + " 0";
  const std::string solref = o.number("solref_stiffness") > 0.0
                                 ? fmt(-o.number("solref_stiffness")) + " " + fmt(-o.number("solref_damping"))
                                 : fmt(o.number("solref_timeconst")) + " " + fmt(o.number("solref_dampratio"));
  const std::string solimp =
      fmt(o.number("solimp_dmin")) + " " + fmt(o.number("solimp_dmax")) + " " + fmt(o.number("solimp_width")) + " 0.5 2";
  static constexpr const char* kIntegrator[] = {"Euler", "RK4", "implicit"};
  static constexpr const char* kSolver[] = {"PGS", "CG", "Newton"};
  std::ostringstream x;
  x << "<mujoco model=\"hopslope\">\n";
  if (standalone != nullptr) x << "<!--\n" << standalone->comment << "\n-->\n";
  x << "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n"
    << "  <option timestep=\"" << fmt(m.dt_s()) << "\" gravity=\"0 0 " << fmt(-m.gravity_m_s2()) << "\""
    << " integrator=\"" << kIntegrator[o.integer("integrator")] << "\" cone=\""
    << (o.flag("elliptic_cone") ? "elliptic" : "pyramidal") << "\" impratio=\"" << fmt(o.number("impratio"))
    << "\" solver=\"" << kSolver[o.integer("solver")] << "\" iterations=\"" << o.integer("iterations")
    << "\" tolerance=\"" << fmt(o.number("tolerance")) << "\" noslip_iterations=\"" << o.integer("noslip_iterations")
    << "\" jacobian=\"dense\">\n"
    << "    <flag warmstart=\"" << (o.flag("warmstart") ? "enable" : "disable") << "\" refsafe=\"enable\"/>\n"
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
    << "    <geom name=\"slope\" type=\"plane\" size=\"0 0 1\" quat=\"" << plane_quat << "\"/>\n";
  const HopperState& s0 = m.start();
  for (const char* b : {"body", "foot"}) {
    const bool body = b[0] == 'b';
    const Vec3& p0 = body ? s0.body_pos_m : s0.foot_pos_m;
    // ref="c": qpos0 = c, and the body's frame at pos + (qpos - c) along the axis.
    std::ostringstream pos, rx, ry, rz;
    if (standalone != nullptr) {
      pos << fmt(x_of(p0)) << ' ' << fmt(three_d ? y_of(p0) : 0.0) << ' ' << fmt(z_of(p0));
      rx << " ref=\"" << fmt(x_of(p0)) << '"';
      ry << " ref=\"" << fmt(y_of(p0)) << '"';
      rz << " ref=\"" << fmt(z_of(p0)) << '"';
    } else {
      pos << "0 0 0";
    }
    x << "    <body name=\"" << b << "\" pos=\"" << text_of(pos) << "\">\n"
      << "      <joint name=\"" << b << "_x\" axis=\"1 0 0\"" << text_of(rx) << "/>\n";
    if (three_d) x << "      <joint name=\"" << b << "_y\" axis=\"0 1 0\"" << text_of(ry) << "/>\n";
    x << "      <joint name=\"" << b << "_z\" axis=\"0 0 1\"" << text_of(rz) << "/>\n"
      << "      <geom name=\"" << b << "\" type=\"sphere\" size=\"" << fmt(body ? h.body_radius_m : h.foot_radius_m)
      << "\" mass=\"" << fmt(body ? h.body_mass_kg : h.foot_mass_kg) << "\"/>\n"
      ;
    if (standalone != nullptr) x << "      <site name=\"" << b << "_centre\" pos=\"0 0 0\" size=\"0.002\"/>\n";
    x << "    </body>\n";
  }
  // In the adapter the leg is a spring computed outside MuJoCo (qfrc_applied); the two
  // spheres never collide.
  x << "  </worldbody>\n"
    << "  <contact><exclude body1=\"body\" body2=\"foot\"/></contact>\n";
  if (standalone != nullptr) {
    // The leg: a spatial tendon of length |r_b - r_f|, passive force -k (length - d0)
    // along it (mj_passive), the spring of internal_forces() with no actuator.
    x << "  <tendon>\n"
      << "    <spatial name=\"leg\" stiffness=\"" << fmt(h.spring_k_N_per_m) << "\" springlength=\""
      << fmt(h.rest_length_m) << "\" damping=\"0\" limited=\"false\" width=\"0.001\">\n"
      << "      <site site=\"body_centre\"/>\n"
      << "      <site site=\"foot_centre\"/>\n"
      << "    </spatial>\n"
      << "  </tendon>\n";
    const int nq = three_d ? 6 : 4;
    std::array<double, 6> q{};
    put(q.data(), nq, s0.body_pos_m, s0.foot_pos_m);
    x << "  <keyframe>\n"
      << "    <key name=\"start\" time=\"0\" qpos=\"";
    for (int i = 0; i < nq; ++i) x << (i != 0 ? " " : "") << fmt(q[static_cast<std::size_t>(i)]);
    x << "\" qvel=\"";
    for (int i = 0; i < nq; ++i) x << (i != 0 ? " 0" : "0");
    x << "\"/>\n"
      << "  </keyframe>\n";
  }
  x << "</mujoco>\n";
  return text_of(x);
}

// mj_loadXML reads files only, so the MJCF goes through a one-file virtual file system.
inline MjModelPtr load_model(const std::string& xml, bool three_d) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);  // ~2 MB of name buffers: heap, once
  mj_defaultVFS(vfs.get());
  const char* fname = "hopslope.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), fname, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("mujoco: mj_makeEmptyFileVFS failed");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), fname)], xml.data(), xml.size());
  std::array<char, 1000> err{};
  mjModel* m = nullptr;
  {
    const std::lock_guard<std::mutex> lock(global_mutex());  // the compiler swaps the hooks
    m = mj_loadXML(fname, vfs.get(), err.data(), static_cast<int>(err.size()));
  }
  if (m == nullptr) {
    if (std::strstr(err.data(), "allocate") != nullptr) throw std::bad_alloc();
    // Every value in the MJCF comes from a validated parameter; a model MuJoCo still
    // rejects is bad input for this engine.
    throw ParamError("scenario", std::string("MuJoCo cannot build this hopper from these parameters: ") + err.data());
  }
  const int dofs = three_d ? 6 : 4;
  if (m->nq != dofs || m->nv != dofs || m->na != 0) {
    mj_deleteModel(m);
    throw std::runtime_error("mujoco: unexpected model size");
  }
  return MjModelPtr(m);
}

inline Vec3 get(const mjtNum* a, int nq, int sphere) {
  if (nq == 4) return Vec3{a[2 * sphere], 0.0, a[2 * sphere + 1]};
  return Vec3{a[3 * sphere], a[3 * sphere + 1], a[3 * sphere + 2]};
}

// The start state (docs/definition.md §4), at rest, time 0.
inline void place_start(const Model& m, const mjModel* mm, mjData* d) {
  const HopperState& s0 = m.start();
  put(d->qpos, mm->nq, s0.body_pos_m, s0.foot_pos_m);
  mju_zero(d->qvel, mm->nv);
  d->time = 0.0;
}

inline HopperState state(const mjModel* m, const mjData* d) {
  return {get(d->qpos, m->nq, 0), get(d->qvel, m->nq, 0), get(d->qpos, m->nq, 1), get(d->qvel, m->nq, 1)};
}

// The leg's forces for the next mj_step.
inline void apply(const mjModel* m, mjData* d, const InternalForces& f) { put(d->qfrc_applied, m->nq, f.on_body_N, f.on_foot_N); }

}  // namespace hopslope::mujoco

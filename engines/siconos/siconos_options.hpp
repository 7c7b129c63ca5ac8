#pragma once
// The Siconos adapter's option table and the scene configuration made from a model and its
// options, shared by the adapter (siconos_engine.cpp) and the raw loop
// (siconos_raw_bench.cpp). Private to engines/siconos/. ENGINE.md documents every row.
#include "hopslope/rigid_engine.hpp"
#include "siconos_scene.hpp"

namespace hopslope::siconos {

inline constexpr OptionSpec kOptions[] = {
    kUseKineticMu,
    {"theta", 0.5, 0.5, 1, OptionType::number, "",
     "Moreau-Jean theta: 0.5 integrates flight as paper eq. (1), 1 as semi-implicit Euler"},
    {"gamma", 0, 0, 1, OptionType::number, "",
     "contact active in a step when gap + gamma*dt*gap_rate <= 0 at its start (0: the core's touchdown rule)"},
    {"solver", 0, 0, 2, OptionType::integer, "",
     "Siconos/Numerics 2-D friction-contact solver (planar; in space always SICONOS_FRICTION_3D_NSGS)", false, false,
     "lemke nsgs enum"},
    {"tolerance", 1e-12, 0, 1, OptionType::number, "", "NSGS tolerance, 2-D and 3-D (unused by lemke and enum)", true},
    {"iterations", 1000, 1, 1000000, OptionType::integer, "", "NSGS sweeps, 2-D and 3-D (unused by lemke and enum)"},
};

// The scene's coordinates of a vector of hopslope's frame: (x, z) planar, (x, y, z) in space.
inline void scene_coords(const Vec3& v, bool three_d, double* out) {
  if (three_d) {
    out[0] = x_of(v);
    out[1] = y_of(v);
    out[2] = z_of(v);
  } else {
    out[0] = x_of(v);
    out[1] = z_of(v);
  }
}

inline SceneConfig make_config(const Model& m, const EngineOptions& o, double mu) {
  SceneConfig c;
  c.three_d = m.three_d();
  c.dt_s = m.dt_s();
  c.gravity_m_s2 = m.gravity_m_s2();
  const Slope& s = m.slope();
  scene_coords(s.normal, c.three_d, c.normal);
  scene_coords(s.tangent, c.three_d, c.tangent);
  if (c.three_d) scene_coords(s.across, true, c.across);
  const HopperDef& h = m.hopper();
  c.body_mass_kg = h.body_mass_kg;
  c.body_radius_m = h.body_radius_m;
  c.foot_mass_kg = h.foot_mass_kg;
  c.foot_radius_m = h.foot_radius_m;
  const HopperState& st = m.start();
  scene_coords(st.body_pos_m, c.three_d, c.body_pos_m);
  scene_coords(st.body_vel_m_s, c.three_d, c.body_vel_m_s);
  scene_coords(st.foot_pos_m, c.three_d, c.foot_pos_m);
  scene_coords(st.foot_vel_m_s, c.three_d, c.foot_vel_m_s);
  c.mu = mu;
  c.restitution = m.ground().restitution;
  c.theta = o.number("theta");
  c.gamma = o.number("gamma");
  c.solver = static_cast<Solver>(o.integer("solver"));
  c.tolerance = o.number("tolerance");
  c.iterations = o.integer("iterations");
  return c;
}

// The scene's state in hopslope's frame (planar: y = 0).
inline HopperState read_scene(const Scene& scene) {
  double v[kMaxStateValues];
  scene.state(v);
  HopperState s;
  if (scene.three_d()) {
    s.body_pos_m = Vec3{v[0], v[1], v[2]};
    s.body_vel_m_s = Vec3{v[3], v[4], v[5]};
    s.foot_pos_m = Vec3{v[6], v[7], v[8]};
    s.foot_vel_m_s = Vec3{v[9], v[10], v[11]};
  } else {
    s.body_pos_m = Vec3{v[0], 0.0, v[1]};
    s.body_vel_m_s = Vec3{v[2], 0.0, v[3]};
    s.foot_pos_m = Vec3{v[4], 0.0, v[5]};
    s.foot_vel_m_s = Vec3{v[6], 0.0, v[7]};
  }
  return s;
}

// One sample under the leg's forces (planar: their y ignored).
inline bool step_scene(Scene& scene, const InternalForces& f) {
  double body[3], foot[3];
  scene_coords(f.on_body_N, scene.three_d(), body);
  scene_coords(f.on_foot_N, scene.three_d(), foot);
  return scene.step(body, foot);
}

}  // namespace hopslope::siconos

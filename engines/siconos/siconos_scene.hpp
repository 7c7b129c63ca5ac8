#pragma once
// The hopper's scene in Siconos, built once for the adapter (siconos_engine.cpp) and its raw
// benchmark loop (siconos_raw_bench.cpp). Private to engines/siconos/. ENGINE.md documents
// every setting.
//
// This header names no Siconos type: Siconos 4.4's headers include Boost.uBLAS 1.74, whose
// storage calls std::allocator::construct, removed in C++20, so they compile only as C++17.
// The scene is therefore a pimpl: siconos_scene.cpp is the one file that includes Siconos
// and is compiled as C++17; everything else (the adapter, the raw loop) is C++20 and sees
// only this plain interface. Frame: docs/definition.md §1. The planar scene (three_d
// false): each sphere is a two-degree-of-freedom Lagrangian system q = (x, z) (no rotation,
// no y). The 3-D scene (three_d true, a run in space): q = (x, y, z). Every vector of
// SceneConfig holds the scene's coordinates: (x, z) in the plane, (x, y, z) in space.
#include <cstddef>
#include <memory>

namespace hopslope::siconos {

// The solvers of Siconos/Numerics' 2-D friction-contact problem the planar scene can use.
// The 3-D scene always solves FrictionContact(3) with SICONOS_FRICTION_3D_NSGS.
enum class Solver { lemke = 0, nsgs = 1, enumerative = 2 };

struct SceneConfig {
  double dt_s = 0.0;
  double gravity_m_s2 = 0.0;
  bool three_d = false;                 // q = (x, y, z) and FrictionContact(3)
  double normal[3] = {0.0, 1.0, 0.0};   // slope unit normal n
  double tangent[3] = {1.0, 0.0, 0.0};  // slope unit tangent t, uphill along the fall line
  double across[3] = {0.0, 1.0, 0.0};   // 3-D only: the across-slope tangent t2 (x, y, z)
  double body_mass_kg = 0.0, body_radius_m = 0.0;
  double foot_mass_kg = 0.0, foot_radius_m = 0.0;
  double body_pos_m[3] = {}, body_vel_m_s[3] = {};
  double foot_pos_m[3] = {}, foot_vel_m_s[3] = {};
  double mu = 0.0;           // Coulomb coefficient of both contacts
  double restitution = 0.0;  // Newton normal restitution (tangential 0)
  double theta = 0.5;        // Moreau-Jean theta
  double gamma = 0.0;        // activation: gap + gamma*dt*gap_rate <= 0 at the step's start
  Solver solver = Solver::lemke;  // planar only
  double tolerance = 1e-12;  // NSGS tolerance (2-D NSGS, and the 3-D scene's NSGS)
  int iterations = 1000;     // NSGS sweeps (likewise)
};

// The Siconos state a run continues from bit for bit (save()/restore()): both spheres'
// q and v, and each contact's impulse of the last step (the NSGS warm start). Per
// dimension d (2 planar, 3 in space): 2 spheres x 2d + 2 contacts x d.
constexpr std::size_t saved_values(bool three_d) { return three_d ? 12 + 6 : 8 + 4; }
inline constexpr std::size_t kMaxStateValues = 12;

class Scene {
 public:
  explicit Scene(const SceneConfig& config);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // One sample under the leg's forces (the scene's coordinates: (x, z) or (x, y, z)),
  // constant over the step. Returns false if Siconos threw (message()); the solver's
  // status is solver_info().
  bool step(const double* on_body_N, const double* on_foot_N);

  // Per sphere (body, then foot) its q then its v: planar bx, bz, bvx, bvz, fx, fz, fvx,
  // fvz (8 values); in space bx, by, bz, bvx, bvy, bvz, then the foot's (12 values).
  void state(double* out) const;
  bool three_d() const { return config_.three_d; }
  // The ground's force on the foot along n over the last step (impulse / dt); 0 without contact.
  double foot_normal_N() const;
  bool body_touched() const;
  // The status of the last friction-contact solve (0: solved); nonzero is a fault.
  int solver_info() const;
  const char* message() const;
  // The Coulomb coefficient of both contacts from the next step on.
  void set_mu(double mu);

  // saved_values(three_d()) doubles. restore() rebuilds the Siconos simulation from them (it allocates;
  // step() does not rebuild).
  void save(double* out) const;
  void restore(const double* in);

  static const char* version();

 private:
  struct Impl;
  SceneConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hopslope::siconos

#pragma once
// The hopper's scene in Siconos, built once for the adapter (siconos_engine.cpp) and its raw
// benchmark loop (siconos_raw_bench.cpp). Private to engines/siconos/. ENGINE.md documents
// every setting.
//
// This header names no Siconos type: Siconos 4.4's headers include Boost.uBLAS 1.74, whose
// storage calls std::allocator::construct, removed in C++20, so they compile only as C++17.
// The scene is therefore a pimpl: siconos_scene.cpp is the one file that includes Siconos
// and is compiled as C++17; everything else (the adapter, the raw loop) is C++20 and sees
// only this plain interface. Frame: the planar (x, z) of docs/definition.md §1; each sphere
// is a two-degree-of-freedom Lagrangian system q = (x, z) (no rotation, no y).
#include <cstddef>
#include <memory>

namespace hopslope::siconos {

// The solvers of Siconos/Numerics' 2-D friction-contact problem the scene can use.
enum class Solver { lemke = 0, nsgs = 1, enumerative = 2 };

struct SceneConfig {
  double dt_s = 0.0;
  double gravity_m_s2 = 0.0;
  double normal[2] = {0.0, 1.0};   // slope unit normal n (x, z)
  double tangent[2] = {1.0, 0.0};  // slope unit tangent t (x, z), uphill
  double body_mass_kg = 0.0, body_radius_m = 0.0;
  double foot_mass_kg = 0.0, foot_radius_m = 0.0;
  double body_pos_m[2] = {}, body_vel_m_s[2] = {};
  double foot_pos_m[2] = {}, foot_vel_m_s[2] = {};
  double mu = 0.0;           // Coulomb coefficient of both contacts
  double restitution = 0.0;  // Newton normal restitution (tangential 0)
  double theta = 0.5;        // Moreau-Jean theta
  double gamma = 0.0;        // activation: gap + gamma*dt*gap_rate <= 0 at the step's start
  Solver solver = Solver::lemke;
  double tolerance = 1e-12;  // NSGS tolerance
  int iterations = 1000;     // NSGS sweeps
};

// The Siconos state a run continues from bit for bit (save()/restore()): both spheres'
// q and v, and each contact's impulse of the last step (the NSGS warm start).
inline constexpr std::size_t kSavedValues = 8 + 4;

class Scene {
 public:
  explicit Scene(const SceneConfig& config);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // One sample under the leg's forces (x, z), constant over the step. Returns false if
  // Siconos threw (message()); the solver's status is solver_info().
  bool step(const double on_body_N[2], const double on_foot_N[2]);

  // bx, bz, bvx, bvz, fx, fz, fvx, fvz.
  void state(double out[8]) const;
  // The ground's force on the foot along n over the last step (impulse / dt); 0 without contact.
  double foot_normal_N() const;
  bool body_touched() const;
  // The status of the last friction-contact solve (0: solved); nonzero is a fault.
  int solver_info() const;
  const char* message() const;
  // The Coulomb coefficient of both contacts from the next step on.
  void set_mu(double mu);

  // kSavedValues doubles. restore() rebuilds the Siconos simulation from them (it allocates;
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

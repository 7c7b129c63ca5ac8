#pragma once
// The hopper's Simbody system behind a plain interface (doubles and arrays only: no Simbody
// and no hopslope type). Simbody 3.7's headers do not compile as C++20 (its unique index
// types' operator== is ambiguous with C++20's reversed comparison candidates, an error in
// GCC 12), so simbody_world.cpp, the one file that includes them, is compiled as C++17,
// and the adapter and the raw loop (C++20, hopslope's headers) reach Simbody only through
// this class. Private to engines/simbody/.
#include <memory>

namespace hopslope::simbody {

struct WorldParams {
  double gravity_m_s2 = 0;
  double dt_s = 0;
  double normal[3] = {0, 0, 0};  // the slope's unit normal (hopslope = Simbody frame)
  double mass_kg[2] = {0, 0};    // body, foot
  double radius_m[2] = {0, 0};
  double pos_m[2][3] = {};
  double vel_m_s[2][3] = {};
  double mu_static = 0, mu_kinetic = 0, mu_viscous_s_per_m = 0;
  double stiffness_Pa = 0;         // the pair's combined Hertz modulus
  double dissipation_s_per_m = 0;  // Hunt-Crossley c
  double transition_velocity_m_s = 0;
  int substeps = 1;  // fixed integrator steps of dt_s / substeps per sample
};

// What the ground did in a step, from the step's start state (the state its forces are
// evaluated at).
struct StepContact {
  double foot_normal_N = 0;  // along the slope normal
  bool body_touched = false;
};

class World {
 public:
  static constexpr int kBody = 0, kFoot = 1;
  explicit World(const WorldParams& p);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // One sample: the two leg forces held constant, `substeps` fixed semi-explicit Euler steps
  // of dt / substeps.
  // `contact` (if not null) gets the contact of the start state. Throws what Simbody throws.
  void step(const double on_body_N[3], const double on_foot_N[3], StepContact* contact);
  // Centres and velocities of body (0) and foot (1).
  void state(double pos_m[2][3], double vel_m_s[2][3]) const;
  long long samples() const;
  // The state vector Y (q, u, z) and its restore; time = samples x dt afterwards.
  int state_size() const;
  void save(double* y) const;
  void restore(const double* y, long long samples);
  // Each surface's ContactMaterial stiffness (2^1.5 x the pair's modulus).
  double surface_stiffness_Pa() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hopslope::simbody

#pragma once
// The Raibert-style baseline controller "raibert" (docs/controllers.md, "The Raibert-style
// baseline"): in flight, foot placement from the horizontal velocity about a slope-aware
// neutral point, realised by a leg-angle servo through the hip couple of the actuator pair;
// in stance, a passive leg (the point-mass body has no attitude to servo) with optional
// thrust along the leg for the hop height. Its settings are the "raibert.<key>" rows of
// raibert_options().
//
// The pure pieces of the law are exposed for tests; they are what command() computes.
#include <span>

#include "hopslope/controller.hpp"

namespace hopslope {

const ControllerInfo& raibert_controller_info();

// The option table (keys after "raibert.").
std::span<const OptionSpec> raibert_options();

// Stance time of the body on the leg spring pinned at the foot (a vertical leg), from
// touchdown at rest length with downward speed `touchdown_speed_m_s` until the spring is
// back at rest length: T_s = (2/w)(pi - atan(V w / g)), w = sqrt(k / m_b). V = 0 gives
// pi/w plus gravity's share; V -> inf gives pi/w.
double raibert_stance_time_s(double touchdown_speed_m_s, double body_mass_kg, double spring_k_N_per_m,
                             double gravity_m_s2);

// The stance of the body on the leg spring pinned at the foot, linearised about the vertical
// bounce (docs/controllers.md): the leg length r(t) of the vertical bounce from touchdown at
// rest length with downward speed V, m_b·r'' = k(d0 − r) − m_b·g, and the body's horizontal
// offset from the foot x (body − foot) on it, x'' = k(d0 − r)/(m_b·r) · x, from touchdown
// (x0, u0) to the liftoff at r = d0 (x_lo, u_lo) = [[xx, xu], [ux, uu]]·(x0, u0). Integrated
// with RK4 in `steps` steps; no allocation.
struct StanceMap {
  double stance_s = 0.0;
  double xx = 1.0, xu = 0.0, ux = 0.0, uu = 1.0;
};
StanceMap raibert_stance_map(double touchdown_speed_m_s, double body_mass_kg, double spring_k_N_per_m,
                             double rest_length_m, double gravity_m_s2, int steps = 2000);

// Foot placement from the stance map, one hop from touchdown to the next: the hopper's
// horizontal velocity in flight is v' = (m_b/M)·u_lo (the foot leaves at rest). The foot
// x_f = neutral_s·v + deadbeat_s·(v − v_d) ahead of the body gives v' = v_d:
//   neutral_s = (uu − M/m_b)/ux  (v' = v: the neutral point), deadbeat_s = (M/m_b)/ux.
// For a rigid leg (k -> inf) they tend to Raibert's T_s/2 and d0/(2V) (less the m_f share).
struct PlacementCoefficients {
  double stance_s = 0.0;
  double neutral_s = 0.0;
  double deadbeat_s = 0.0;
};
PlacementCoefficients raibert_placement(const StanceMap& map, double body_mass_kg, double foot_mass_kg);

// The neutral leg angle (world, from vertical, + = body uphill of the foot) at horizontal
// velocity v (+ uphill): the foot neutral_s·v ahead of the body,
// alpha_n = -asin(neutral_s·v / d0) (the argument clamped to [-1, 1]).
double raibert_neutral_angle_rad(double v_m_s, double neutral_s, double rest_length_m);

// The range of touchdown leg angles whose leg force the foot's friction holds on a slope of
// angle phi (rising toward +): |alpha + phi| <= atan(c), c = friction_use·assumed_mu, and
// |alpha| <= max_lean (the placement's own limit).
struct AngleBand {
  double lo_rad = 0.0;
  double hi_rad = 0.0;
};
AngleBand raibert_friction_band(double phi_rad, double friction_c, double max_lean_rad);

// Raibert's placement: the foot x_f = neutral_s·v + gain_s·(v − v_d) ahead of the body,
// alpha_t = -asin(x_f / d0), then clipped to `band`. `clipped` says whether the band
// changed it.
double raibert_touchdown_angle_rad(double v_m_s, double v_desired_m_s, double neutral_s, double gain_s,
                                   double rest_length_m, AngleBand band, bool* clipped = nullptr);

// The touchdown angle nearest to `alpha_td` whose whole stance the friction holds: the
// touchdown angle inside `band`, and the liftoff angle the stance map predicts for it
// (x_lo = xx·x0 + xu·v, x0 = d0·sin alpha) inside it too; where both cannot hold, the
// touchdown's. `clipped` says whether it changed alpha_td.
double raibert_stance_feasible_rad(double alpha_td, double v_m_s, const StanceMap& map, double rest_length_m,
                                   AngleBand band, bool* clipped = nullptr);

}  // namespace hopslope

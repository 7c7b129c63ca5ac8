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

// The deadbeat foot-placement gain d0 / (2 V) in seconds: the offset (per m/s of velocity
// error) whose stance impulse cancels that error in one hop (docs/controllers.md).
double raibert_deadbeat_gain_s(double touchdown_speed_m_s, double rest_length_m);

// The neutral leg angle (world, from vertical, + = body uphill of the foot) for a touchdown
// at horizontal velocity v (+ uphill): the foot v·T_s/2 ahead of the body,
// alpha_n = -asin(v·T_s / (2·d0)) (the argument clamped to [-1, 1]).
double raibert_neutral_angle_rad(double v_m_s, double stance_time_s, double rest_length_m);

// The range of touchdown leg angles whose leg force the foot's friction holds on a slope of
// angle phi (rising toward +): |alpha + phi| <= atan(c), c = friction_use·assumed_mu, and
// |alpha| <= max_lean (the placement's own limit).
struct AngleBand {
  double lo_rad = 0.0;
  double hi_rad = 0.0;
};
AngleBand raibert_friction_band(double phi_rad, double friction_c, double max_lean_rad);

// Raibert's placement: the foot x_f = v·T_s/2 + k_v·(v − v_d) ahead of the body,
// alpha_t = -asin(x_f / d0), then clipped to `band` (with an empty band, its hi end).
// `clipped` says whether the band changed it.
double raibert_touchdown_angle_rad(double v_m_s, double v_desired_m_s, double stance_time_s, double gain_s,
                                   double rest_length_m, AngleBand band, bool* clipped = nullptr);

}  // namespace hopslope

#include "hopslope/hop_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hopslope {

HopCycleDef hop_cycle_def(const Scenario& sc) {
  HopCycleDef d;
  // A quarter of the body's half-period on the leg spring (see hop_cycle.hpp).
  d.bounce_max_s = 0.25 * std::numbers::pi * std::sqrt(sc.hopper.body_mass_kg / sc.hopper.spring_k_N_per_m);
  d.fall_tilt_rad = deg_to_rad(sc.sim.fall_tilt_deg);
  d.body_radius_m = sc.hopper.body_radius_m;
  d.slope = Slope::from_degrees(sc.ground.slope_deg, sc.ground.slope_heading_deg);
  return d;
}

// The sweep's SIMD lanes repeat this function's arithmetic for quiet samples
// (tools/src/sweep_core_lanes.cpp): a change here needs the same change there
// (tests/sweep_core_lanes_test.cpp fails on any bit that differs).
HopEvent HopCycle::update(const Observation& obs, bool body_contact) {
  const bool contact = obs.phase == ContactPhase::stance;
  const double t = obs.time_s;
  HopEvent ev = HopEvent::none;
  if (!started_) {
    started_ = true;
    in_contact_ = contact;
    if (contact) {
      contact_start_s_ = t;
      ++contacts_;
    }
  } else if (contact && !in_contact_) {
    in_contact_ = true;
    contact_start_s_ = t;
    ++contacts_;
    ev = HopEvent::touchdown;
  } else if (!contact && in_contact_) {
    in_contact_ = false;
    last_contact_s_ = t - contact_start_s_;
    if (in_stance_ || last_contact_s_ >= def_.bounce_max_s) {
      // Observed coarsely (a slow control rate), a stance can end before it was seen
      // loaded: its length decides.
      if (!in_stance_) ++stances_;
      in_stance_ = false;
      liftoff_s_ = t;
      hop_pending_ = true;
      ev = HopEvent::liftoff;
    } else {
      ++bounces_;
      longest_bounce_s_ = std::max(longest_bounce_s_, last_contact_s_);
      ev = HopEvent::bounce;
    }
  } else if (contact && !in_stance_ && t - contact_start_s_ >= def_.bounce_max_s) {
    in_stance_ = true;
    ++stances_;
    ev = HopEvent::loaded;
  }

  const HopperState& s = obs.state;
  tilt_ = LegTilt(s, def_.slope);
  if (!fell_) {
    if (body_contact || def_.slope.clearance(s.body_pos_m, def_.body_radius_m) <= 0.0) {
      fell_ = true;
      fall_reason_ = "body touched the slope";
    } else if (!tilt_.certainly_below(tan_fall_tilt_) && tilt_.exact() > def_.fall_tilt_rad) {
      fell_ = true;
      fall_reason_ = "leg tilt beyond fall_tilt_deg";
    }
    if (fell_) return HopEvent::fall;
  }
  // A liftoff is a hop once its flight has lasted bounce_max_s without a fall: the foot
  // leaving the slope while the robot tips over is not a hop.
  if (hop_pending_ && !fell_ && t - liftoff_s_ >= def_.bounce_max_s) {
    hop_pending_ = false;
    ++hops_;
  }
  return ev;
}

}  // namespace hopslope

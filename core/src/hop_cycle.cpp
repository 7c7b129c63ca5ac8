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

HopEvent HopCycle::update(const Observation& obs, bool body_contact) {
  const bool contact = obs.phase == ContactPhase::stance;
  const double t = obs.time_s;
  const HopperState& s = obs.state;
  const lanes::HopperLane<lanes::ScalarOps> hs = lanes::hopper_lane(s);
  tilt_ = LegTilt(lanes::leg_tilt<lanes::ScalarOps>(hs, frame_.slope), def_.slope);
  // Most observations change nothing but the tilt (the test the sweep's lanes make too).
  if (started_ && !fell_ && !body_contact &&
      lanes::hop_cycle_quiet<lanes::ScalarOps>(lane_, frame_, tan_fall_tilt_, hs, tilt_.lane(), contact, t)) {
    return HopEvent::none;
  }
  HopEvent ev = HopEvent::none;
  if (!started_) {
    started_ = true;
    lane_.in_contact = contact;
    if (contact) {
      lane_.contact_start_s = t;
      ++contacts_;
    }
  } else if (contact && !lane_.in_contact) {
    lane_.in_contact = true;
    lane_.contact_start_s = t;
    ++contacts_;
    ev = HopEvent::touchdown;
  } else if (!contact && lane_.in_contact) {
    lane_.in_contact = false;
    last_contact_s_ = t - lane_.contact_start_s;
    if (lane_.in_stance || last_contact_s_ >= def_.bounce_max_s) {
      // Observed coarsely (a slow control rate), a stance can end before it was seen
      // loaded: its length decides.
      if (!lane_.in_stance) ++stances_;
      lane_.in_stance = false;
      lane_.liftoff_s = t;
      lane_.hop_pending = true;
      ev = HopEvent::liftoff;
    } else {
      ++bounces_;
      longest_bounce_s_ = std::max(longest_bounce_s_, last_contact_s_);
      ev = HopEvent::bounce;
    }
  } else if (contact && !lane_.in_stance && t - lane_.contact_start_s >= def_.bounce_max_s) {
    lane_.in_stance = true;
    ++stances_;
    ev = HopEvent::loaded;
  }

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
  if (lane_.hop_pending && !fell_ && t - lane_.liftoff_s >= def_.bounce_max_s) {
    lane_.hop_pending = false;
    ++hops_;
  }
  return ev;
}

}  // namespace hopslope

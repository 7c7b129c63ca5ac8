#pragma once
// The hop cycle: the one definition of touchdown, stance, liftoff, bounce, flight and
// fall. The compensator and the run metrics both read the phases from here, and
// nothing else re-derives them. It sees only an Observation (what the compensator
// sees), so it works unchanged on every engine and at any control rate.
//
//   contact   the observation's contact flag is set (the engine's foot touches the slope)
//   stance    a contact that has lasted at least bounce_max_s: the leg carries the body
//   bounce    a contact that ended before bounce_max_s: the foot hit the slope and left
//             again without loading the leg. It neither ends a flight nor is a stance.
//   liftoff   the end of a stance; the flight after it starts there
//   hop       a stance followed by a flight that lasted bounce_max_s without a fall
//   fall      the body's sphere reaches the slope, or the leg tilts beyond fall_tilt
//
// Why bounce_max_s = (pi/4)·sqrt(m_b/k): a loaded stance is the body riding the leg
// spring; it cannot end before the spring has pushed the body back out, which takes
// about half the body's period on the spring, pi·sqrt(m_b/k) (43 ms for the paper's
// robot; gravity's preload only lengthens it). A contact that ends in a quarter of that
// did not carry the body: its foot bounced. The measured contacts sit far on either
// side of the line (docs/model.md): bounces last 1–13 samples (5–65 µs), stances 40 ms
// and more.
#include <cmath>
#include <limits>

#include "hopslope/detail/hop_cycle_lane.hpp"
#include "hopslope/hopper.hpp"
#include "hopslope/params.hpp"

namespace hopslope {

// The leg's tilt from the slope normal, |alpha + phi|, of one state, for comparisons
// against a threshold. exact() is the tilt every consumer reports,
// std::abs(leg_angle_rad(s) + phi), bit for bit; it costs an atan2, so it is computed
// only when a comparison cannot be decided without it. certainly_below(q) decides from
// the leg's components along the slope normal (u) and tangent (v), tan(tilt) = |v|/u,
// with a margin (relative 1e-9 and absolute 1e-9 in tan) that is ~1e4 times every
// rounding error of u, v, q, atan2 and the addition of phi: when it says true, exact()
// is below the threshold whose tangent is q. It says false (ask exact()) near the
// threshold, for a leg pointing away from the slope (u <= 0), for q >= 10 (thresholds
// beyond ~84 deg, where tan grows too steep for the margin) and for non-finite states.
class LegTilt {
 public:
  LegTilt() = default;
  // The leg d = r_b − r_f against the slope: u = n·d, v = t·d (along the fall line),
  // w = t2·d (across it), each summed x, then y, then z, so that with d_y = 0 and a planar
  // slope (y components ±0) they are the sagittal-plane sums bit for bit
  // (lanes::leg_tilt(), detail/hop_cycle_lane.hpp, which the sweep's lanes share).
  LegTilt(const HopperState& s, const Slope& slope)
      : LegTilt(lanes::leg_tilt<lanes::ScalarOps>(lanes::hopper_lane(s), lanes::slope_frame(slope)), slope) {}
  LegTilt(const lanes::TiltLane<lanes::ScalarOps>& t, const Slope& slope)
      : t_(t), phi_(slope.phi_rad), in_plane_(t.w == 0.0 && slope.planar() && t.dy == 0.0) {}

  // True only if exact() < the threshold whose tangent is q (false says nothing).
  bool certainly_below(double q) const { return lanes::tilt_certainly_below<lanes::ScalarOps>(t_, q); }
  // tan(exact()) as certainly_below() reads it, to be used as a later threshold q
  // (+inf when the leg points away from the slope: never certain).
  double tan_tilt() const { return lanes::tilt_tan<lanes::ScalarOps>(t_); }
  // The angle between the leg and the slope normal: in the sagittal plane
  // std::abs(leg_angle_rad(s) + phi), in space atan2(|d_t|, n·d); computed once.
  double exact() const {
    if (!have_exact_) {
      exact_ = in_plane_ ? std::abs(atan2_dd(t_.dx, t_.dz) + phi_)  // d = r_b - r_f as leg_angle_rad() forms it
                         : atan2_dd(lanes::tilt_tangential<lanes::ScalarOps>(t_), t_.u);
      have_exact_ = true;
    }
    return exact_;
  }
  const lanes::TiltLane<lanes::ScalarOps>& lane() const { return t_; }

 private:
  lanes::TiltLane<lanes::ScalarOps> t_{};
  double phi_ = 0.0;
  bool in_plane_ = true;
  mutable double exact_ = 0.0;
  mutable bool have_exact_ = false;
};

struct HopCycleDef {
  double bounce_max_s = 0.0;   // a contact shorter than this is a bounce
  double fall_tilt_rad = 0.0;  // the leg's angle from the slope normal (|alpha + phi| in the plane) beyond this is a fall
  double body_radius_m = 0.0;  // the body sphere touching the slope is a fall
  Slope slope;
};
HopCycleDef hop_cycle_def(const Scenario& sc);

// What one observation changed.
enum class HopEvent {
  none,
  touchdown,  // a contact began (a stance or a bounce: which one is known when it ends)
  loaded,     // the contact has lasted bounce_max_s: it is a stance, from its touchdown
  liftoff,    // a stance ended; a flight begins
  bounce,     // a contact ended before bounce_max_s; the flight it interrupted goes on
  fall,       // the robot fell at this observation
};

class HopCycle {
 public:
  explicit HopCycle(const HopCycleDef& def)
      : def_(def),
        tan_fall_tilt_(std::tan(def.fall_tilt_rad)),
        frame_{lanes::slope_frame(def.slope), def.bounce_max_s, def.body_radius_m} {}

  // Feed every observation in time order (every sample, or every control tick; the
  // first call only records the initial phase). `body_contact` lets a caller that
  // knows more than the Observation (the metrics: the engine's own contact report)
  // add that evidence of a fall. Allocation-free.
  HopEvent update(const Observation& obs, bool body_contact = false);

  bool in_contact() const { return lane_.in_contact; }
  bool in_stance() const { return lane_.in_stance; }   // a contact that is (already) a stance
  bool fell() const { return fell_; }
  const char* fall_reason() const { return fall_reason_; }

  double contact_start_s() const { return lane_.contact_start_s; }  // of the current or last contact
  double last_contact_s() const { return last_contact_s_; }    // duration of the contact that ended last
  double liftoff_s() const { return lane_.liftoff_s; }              // time of the last liftoff (-1: none)

  int contacts() const { return contacts_; }   // every contact (stances and bounces)
  int stances() const { return stances_; }
  int bounces() const { return bounces_; }
  int hops() const { return hops_; }
  double longest_bounce_s() const { return longest_bounce_s_; }
  // The leg's tilt at the last update()'s observation (its exact value is computed at
  // most once, by whoever asks first).
  const LegTilt& tilt() const { return tilt_; }
  // What the next update() decides an event from (lanes::hop_cycle_quiet(), which
  // update() and the sweep's lanes share), and the constants it reads.
  const lanes::HopCycleLane<lanes::ScalarOps>& lane() const { return lane_; }
  const lanes::HopCycleFrame<double>& frame() const { return frame_; }
  bool started() const { return started_; }
  bool hop_pending() const { return lane_.hop_pending; }
  double tan_fall_tilt() const { return tan_fall_tilt_; }

  const HopCycleDef& def() const { return def_; }

 private:
  HopCycleDef def_;
  double tan_fall_tilt_;  // tan(fall_tilt_rad): a tilt certainly below it is no fall
  lanes::HopCycleFrame<double> frame_;
  LegTilt tilt_;
  bool started_ = false;
  // in_contact, in_stance, hop_pending (a liftoff whose flight has not yet lasted
  // bounce_max_s), contact_start_s, liftoff_s (-1: none).
  lanes::HopCycleLane<lanes::ScalarOps> lane_{false, false, false, 0.0, -1.0};
  bool fell_ = false;
  const char* fall_reason_ = "";
  double last_contact_s_ = 0.0;
  int contacts_ = 0;
  int stances_ = 0;
  int bounces_ = 0;
  int hops_ = 0;
  double longest_bounce_s_ = 0.0;
};

}  // namespace hopslope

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
  // slope (y components ±0) they are the sagittal-plane sums bit for bit.
  LegTilt(const HopperState& s, const Slope& slope)
      : dx_(x_of(s.body_pos_m) - x_of(s.foot_pos_m)),
        dy_(y_of(s.body_pos_m) - y_of(s.foot_pos_m)),
        dz_(z_of(s.body_pos_m) - z_of(s.foot_pos_m)),
        phi_(slope.phi_rad),
        u_(x_of(slope.normal) * dx_ + y_of(slope.normal) * dy_ + z_of(slope.normal) * dz_),
        v_(x_of(slope.tangent) * dx_ + y_of(slope.tangent) * dy_ + z_of(slope.tangent) * dz_),
        w_(x_of(slope.across) * dx_ + y_of(slope.across) * dy_ + z_of(slope.across) * dz_),
        in_plane_(w_ == 0.0 && slope.planar() && dy_ == 0.0),
        r_(std::abs(dx_) + std::abs(dy_) + std::abs(dz_)) {}

  // True only if exact() < the threshold whose tangent is q (false says nothing).
  bool certainly_below(double q) const {
    return q < kMaxTan && u_ > 0.0 && tangential() + kMargin * r_ <= u_ * q * (1.0 - kMargin);
  }
  // tan(exact()) as certainly_below() reads it, to be used as a later threshold q
  // (+inf when the leg points away from the slope: never certain).
  double tan_tilt() const { return u_ > 0.0 ? tangential() / u_ : std::numeric_limits<double>::infinity(); }
  // The angle between the leg and the slope normal: in the sagittal plane
  // std::abs(leg_angle_rad(s) + phi), in space atan2(|d_t|, n·d); computed once.
  double exact() const {
    if (!have_exact_) {
      exact_ = in_plane_ ? std::abs(atan2_dd(dx_, dz_) + phi_)  // d = r_b - r_f as leg_angle_rad() forms it
                         : atan2_dd(tangential(), u_);
      have_exact_ = true;
    }
    return exact_;
  }

 private:
  static constexpr double kMargin = 1e-9;
  static constexpr double kMaxTan = 10.0;
  // |d_t|, the leg's part in the slope's plane: |v| with nothing across.
  double tangential() const { return w_ == 0.0 ? std::abs(v_) : std::sqrt(v_ * v_ + w_ * w_); }
  double dx_ = 0.0;  // d = r_b - r_f
  double dy_ = 0.0;
  double dz_ = 0.0;
  double phi_ = 0.0;
  double u_ = 0.0;  // d along the slope normal
  double v_ = 0.0;  // d along the fall line
  double w_ = 0.0;  // d across it
  bool in_plane_ = true;
  double r_ = 0.0;  // |d_x| + |d_y| + |d_z|, the scale of the rounding errors of u, v and w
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
  explicit HopCycle(const HopCycleDef& def) : def_(def), tan_fall_tilt_(std::tan(def.fall_tilt_rad)) {}

  // Feed every observation in time order (every sample, or every control tick; the
  // first call only records the initial phase). `body_contact` lets a caller that
  // knows more than the Observation (the metrics: the engine's own contact report)
  // add that evidence of a fall. Allocation-free.
  HopEvent update(const Observation& obs, bool body_contact = false);

  bool in_contact() const { return in_contact_; }
  bool in_stance() const { return in_stance_; }   // a contact that is (already) a stance
  bool fell() const { return fell_; }
  const char* fall_reason() const { return fall_reason_; }

  double contact_start_s() const { return contact_start_s_; }  // of the current or last contact
  double last_contact_s() const { return last_contact_s_; }    // duration of the contact that ended last
  double liftoff_s() const { return liftoff_s_; }              // time of the last liftoff (-1: none)

  int contacts() const { return contacts_; }   // every contact (stances and bounces)
  int stances() const { return stances_; }
  int bounces() const { return bounces_; }
  int hops() const { return hops_; }
  double longest_bounce_s() const { return longest_bounce_s_; }
  // The leg's tilt at the last update()'s observation (its exact value is computed at
  // most once, by whoever asks first).
  const LegTilt& tilt() const { return tilt_; }
  // What the next update() decides from without an event (the sweep's SIMD lanes,
  // sweep_core_lanes.cpp, decide it so for samples they keep from update()).
  bool hop_pending() const { return hop_pending_; }
  double tan_fall_tilt() const { return tan_fall_tilt_; }

  const HopCycleDef& def() const { return def_; }

 private:
  HopCycleDef def_;
  double tan_fall_tilt_;  // tan(fall_tilt_rad): a tilt certainly below it is no fall
  LegTilt tilt_;
  bool started_ = false;
  bool in_contact_ = false;
  bool in_stance_ = false;
  bool hop_pending_ = false;  // a liftoff whose flight has not yet lasted bounce_max_s
  bool fell_ = false;
  const char* fall_reason_ = "";
  double contact_start_s_ = 0.0;
  double last_contact_s_ = 0.0;
  double liftoff_s_ = -1.0;
  int contacts_ = 0;
  int stances_ = 0;
  int bounces_ = 0;
  int hops_ = 0;
  double longest_bounce_s_ = 0.0;
};

}  // namespace hopslope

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
#include "hopslope/hopper.hpp"
#include "hopslope/params.hpp"

namespace hopslope {

struct HopCycleDef {
  double bounce_max_s = 0.0;   // a contact shorter than this is a bounce
  double fall_tilt_rad = 0.0;  // |alpha + phi| beyond this is a fall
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
  explicit HopCycle(const HopCycleDef& def) : def_(def) {}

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

  const HopCycleDef& def() const { return def_; }

 private:
  HopCycleDef def_;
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

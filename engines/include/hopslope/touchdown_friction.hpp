#pragma once
// Friction that varies per touchdown (docs/realism.md, "Friction that varies"): every
// engine's adapter keeps one TouchdownFriction and hands the coefficients it gives to its
// own library. Touchdown k (k = 0: the first of the run) has
//   mu_static_k  = max(0, mu_static + mu_sigma z_k),
//   mu_kinetic_k = mu_kinetic x mu_static_k / mu_static   (so mu_kinetic_k <= mu_static_k),
// z_k ~ N(0, 1) = random_normal(seed, NoiseStream::friction, k): a pure function of the
// scenario's seed and k, independent of threads, shards and case order. The coefficient of
// touchdown k + 1 is put in when stance k has ended: the first sample after a stance whose
// contact reads flight with the foot more than kTouchdownClearance_m clear of the slope,
// so that it is in place for the whole next stance, the impact included, and a contact
// that flickers while the foot slides (MuJoCo's soft contact, engines/mujoco/ENGINE.md)
// is one touchdown, not many; touchdown 0's is in place from the start. With mu_sigma = 0 nothing is
// drawn and nothing changes: the ground's own coefficients, bit for bit.
#include <cstdint>

#include "hopslope/params.hpp"

namespace hopslope {

// How far the foot must be clear of the slope (m) before the next contact counts as a new
// touchdown.
inline constexpr double kTouchdownClearance_m = 1e-3;

struct FrictionPair {
  double mu_static;
  double mu_kinetic;
};

// Touchdown k's coefficients (the ground's own when mu_sigma is 0).
FrictionPair touchdown_friction(const GroundDef& g, std::uint64_t seed, long long k);

class TouchdownFriction {
 public:
  TouchdownFriction(const GroundDef& g, double seed);
  bool active() const { return active_; }
  FrictionPair current() const { return current_; }
  long long touchdown() const { return touchdown_; }  // index of the stance `current` is for
  // After each sample, with whether that sample's contact read stance and the foot's
  // clearance (m). True when a stance has just ended and `current` now holds the next
  // touchdown's coefficients.
  bool after_sample(bool stance, double foot_clearance_m) {
    if (!active_) return false;
    if (stance) {
      in_stance_ = true;
      return false;
    }
    if (!in_stance_ || !(foot_clearance_m > kTouchdownClearance_m)) return false;
    in_stance_ = false;
    current_ = touchdown_friction(ground_, seed_, ++touchdown_);
    return true;
  }
  // Whether a stance has begun that has not yet ended (see after_sample).
  bool in_stance() const { return in_stance_; }
  // A snapshot's values, so that a restored run draws the same sequence.
  void restore(long long touchdown, bool in_stance);

 private:
  GroundDef ground_;
  std::uint64_t seed_;
  bool active_;
  long long touchdown_ = 0;
  bool in_stance_ = false;
  FrictionPair current_;
};

}  // namespace hopslope

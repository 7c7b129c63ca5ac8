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
//
// Friction patches (mu_patch_m > 0, with mu_sigma > 0): the draw belongs to the ground, not
// to the touchdown. Patch j = floor(s / mu_patch_m), s = t·r_f the foot centre's coordinate
// along the slope's uphill tangent (the contact point's too: it lies along the normal from
// the centre), has mu_static_j = max(0, mu_static + mu_sigma z_j), z_j =
// random_normal(seed, NoiseStream::friction_patch, j), mu_kinetic_j by the same ratio. The
// patch is looked up after every sample from the foot's position then (stance or flight),
// and its pair is put in when the index changes: so the coefficient of a touchdown is that
// of the patch under the foot one sample before the contact (one sample's travel, ~10 µm at
// 2 m/s), and a foot that slides across a border takes the new patch's coefficient from the
// next sample on, mid-stance, as it would on real ground.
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
// Patch j's coefficients (the ground's own when mu_sigma is 0; mu_patch_m is not read).
FrictionPair patch_friction(const GroundDef& g, std::uint64_t seed, long long j);
// The index of the patch at along-slope coordinate s_m (mu_patch_m > 0), clamped to
// +-2^53; `fallback` for a non-finite s_m.
long long patch_index(double s_m, double patch_m, long long fallback);

class TouchdownFriction {
 public:
  // `foot_along_m`: the foot centre's along-slope coordinate at the start (read only with
  // patches).
  TouchdownFriction(const GroundDef& g, double seed, double foot_along_m = 0.0);
  bool active() const { return active_; }
  bool patches() const { return patches_; }
  long long patch() const { return patch_; }  // with patches: the patch `current` is for
  FrictionPair current() const { return current_; }
  long long touchdown() const { return touchdown_; }  // index of the stance `current` is for
  // After each sample, with whether that sample's contact read stance, the foot's
  // clearance (m) and its along-slope coordinate (m). True when `current` has changed:
  // per touchdown, a stance has just ended and it holds the next touchdown's coefficients;
  // with patches, the foot has entered another patch.
  bool after_sample(bool stance, double foot_clearance_m, double foot_along_m = 0.0) {
    if (!active_) return false;
    if (patches_) {
      count(stance, foot_clearance_m);
      return locate(foot_along_m);
    }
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
  // A snapshot's values, so that a restored run draws the same sequence (with patches, the
  // restored foot's along-slope coordinate: the patch is a function of where it is).
  void restore(long long touchdown, bool in_stance, double foot_along_m = 0.0);

 private:
  // The touchdown count alone (patches: the pair does not depend on it).
  void count(bool stance, double foot_clearance_m) {
    if (stance) in_stance_ = true;
    else if (in_stance_ && foot_clearance_m > kTouchdownClearance_m) {
      in_stance_ = false;
      ++touchdown_;
    }
  }
  bool locate(double foot_along_m) {
    const long long j = patch_index(foot_along_m, ground_.mu_patch_m, patch_);
    if (j == patch_) return false;
    patch_ = j;
    current_ = patch_friction(ground_, seed_, j);
    return true;
  }

  GroundDef ground_;
  std::uint64_t seed_;
  bool active_;
  bool patches_;
  long long patch_ = 0;
  long long touchdown_ = 0;
  bool in_stance_ = false;
  FrictionPair current_;
};

}  // namespace hopslope

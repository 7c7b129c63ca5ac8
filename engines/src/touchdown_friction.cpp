#include "hopslope/touchdown_friction.hpp"

#include <algorithm>
#include <cmath>

#include "hopslope/random.hpp"

namespace hopslope {

namespace {
FrictionPair draw(const GroundDef& g, std::uint64_t seed, NoiseStream stream, long long counter) {
  if (g.mu_sigma == 0.0) return {g.mu_static, g.mu_kinetic};
  // A negative patch index is its two's-complement word: a counter of its own.
  const double z = random_normal(seed, static_cast<std::uint64_t>(stream), static_cast<std::uint64_t>(counter));
  const double mus = std::max(0.0, g.mu_static + g.mu_sigma * z);
  const double muk = g.mu_static > 0.0 ? g.mu_kinetic * (mus / g.mu_static) : 0.0;
  return {mus, std::min(muk, mus)};
}
}  // namespace

FrictionPair touchdown_friction(const GroundDef& g, std::uint64_t seed, long long k) {
  return draw(g, seed, NoiseStream::friction, k);
}

FrictionPair patch_friction(const GroundDef& g, std::uint64_t seed, long long j) {
  return draw(g, seed, NoiseStream::friction_patch, j);
}

long long patch_index(double s_m, double patch_m, long long fallback) {
  const double j = std::floor(s_m / patch_m);
  if (!std::isfinite(j)) return fallback;
  constexpr double kLimit = 9007199254740992.0;  // 2^53
  return static_cast<long long>(std::clamp(j, -kLimit, kLimit));
}

TouchdownFriction::TouchdownFriction(const GroundDef& g, double seed, double foot_along_m)
    : ground_(g),
      seed_(static_cast<std::uint64_t>(seed)),
      active_(g.mu_sigma != 0.0),
      patches_(active_ && g.mu_patch_m > 0.0),
      patch_(patches_ ? patch_index(foot_along_m, g.mu_patch_m, 0) : 0),
      current_(patches_ ? patch_friction(g, seed_, patch_) : touchdown_friction(g, seed_, 0)) {}

void TouchdownFriction::restore(long long touchdown, bool in_stance, double foot_along_m) {
  if (!active_) return;
  touchdown_ = touchdown;
  in_stance_ = in_stance;
  if (patches_) {
    patch_ = patch_index(foot_along_m, ground_.mu_patch_m, patch_);
    current_ = patch_friction(ground_, seed_, patch_);
  } else {
    current_ = touchdown_friction(ground_, seed_, touchdown_);
  }
}

}  // namespace hopslope

#include "hopslope/touchdown_friction.hpp"

#include <algorithm>

#include "hopslope/sensing.hpp"

namespace hopslope {

FrictionPair touchdown_friction(const GroundDef& g, std::uint64_t seed, long long k) {
  if (g.mu_sigma == 0.0) return {g.mu_static, g.mu_kinetic};
  const double z = random_normal(seed, static_cast<std::uint64_t>(NoiseStream::friction), static_cast<std::uint64_t>(k));
  const double mus = std::max(0.0, g.mu_static + g.mu_sigma * z);
  const double muk = g.mu_static > 0.0 ? g.mu_kinetic * (mus / g.mu_static) : 0.0;
  return {mus, std::min(muk, mus)};
}

TouchdownFriction::TouchdownFriction(const GroundDef& g, double seed)
    : ground_(g),
      seed_(static_cast<std::uint64_t>(seed)),
      active_(g.mu_sigma != 0.0),
      current_(touchdown_friction(g, seed_, 0)) {}

void TouchdownFriction::restore(long long touchdown, bool in_stance) {
  if (!active_) return;
  touchdown_ = touchdown;
  in_stance_ = in_stance;
  current_ = touchdown_friction(ground_, seed_, touchdown_);
}

}  // namespace hopslope

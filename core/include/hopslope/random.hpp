#pragma once
// The project's random numbers, below every layer that draws them: the sensing layer
// (sensor noise, latency, contact misses), the per-touchdown friction of the engines and
// the Monte Carlo sweeps.
#include <cstdint>

namespace hopslope {

// Counter-based random numbers: a pure function of (seed, stream, counter), so a draw
// never depends on which thread, shard or case order produced it. SplitMix64's
// finaliser applied to the three words in turn.
std::uint64_t mix64(std::uint64_t x);
std::uint64_t random_bits(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter);
// Uniform in (0, 1): 53 random bits, never 0 or 1.
double random_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter);
// Standard normal (Box–Muller on two uniforms of the same (stream, counter)).
double random_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter);

// The noise streams: one per observed quantity, so adding one knob leaves every other
// quantity's draws as they were.
enum class NoiseStream : std::uint64_t {
  body_x = 1, body_z, foot_x, foot_z, body_vx, body_vz, foot_vx, foot_vz, leg_angle, leg_rate, contact,
  friction,  // per touchdown, not per sample (touchdown_friction.hpp)
  // The lateral components, drawn only for a run in space (so a planar run's streams are
  // those above alone, whatever the build).
  body_y, foot_y, body_vy, foot_vy,
  friction_patch  // per friction patch along the slope, keyed by the patch index
};

}  // namespace hopslope

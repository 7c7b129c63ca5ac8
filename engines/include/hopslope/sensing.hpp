#pragma once
// The sensing and actuation layer between an engine and the compensator (docs/realism.md):
// what the robot measures of the world, and what its actuator does with a command. It
// knows no engine: it transforms an Observation on its way to the compensator and an
// Actuation on its way back. Every buffer is allocated when it is built; sense() and
// actuate() never allocate. With SensingDef::active() false the runner does not build
// one at all (bit-for-bit the runs without it).
#include <cstdint>
#include <vector>

#include "hopslope/hopper.hpp"
#include "hopslope/params.hpp"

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

class SensingLayer {
 public:
  // `three_d`: the run is in space (Model::three_d()); the lateral (y) components get
  // noise too. In a planar run they stay exactly 0.
  SensingLayer(const SensingDef& def, double dt_s, bool three_d = false);

  // The observation the compensator gets at sample n, given the engine's true one:
  // noise, leg-angle and rate noise, contact errors, quantisation, then the delay.
  Observation sense(long long n, const Observation& truth);
  // The actuation the engine gets at sample n, given the compensator's command: the
  // latency, the first-order lag, then quantisation.
  Actuation actuate(const Actuation& command);

  int sense_delay_samples() const { return sense_delay_; }
  int actuator_delay_samples() const { return act_delay_; }

 private:
  Observation measure(long long n, const Observation& truth) const;

  SensingDef def_;
  bool three_d_;
  std::uint64_t seed_;
  double lag_gain_;  // 1 − exp(−2π f_c dt): the lag's step per sample (1 = no lag)
  int sense_delay_;
  int act_delay_;
  std::vector<Observation> obs_ring_;  // sense_delay_ + 1 slots
  std::vector<Actuation> act_ring_;    // act_delay_ + 1 slots
  long long obs_count_ = 0;
  long long act_count_ = 0;
  Vec3 lagged_ = Vec3::Zero();
};

}  // namespace hopslope

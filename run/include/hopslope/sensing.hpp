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
#include "hopslope/random.hpp"

namespace hopslope {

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

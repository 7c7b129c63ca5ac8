// The slope estimator (slope_estimator.hpp, docs/realism.md): it recovers phi from
// synthetic footholds within its own stated uncertainty, it returns its prior exactly
// while it cannot see the slope, and on the core it estimates the slope of a run that was
// not told it.
#include <gtest/gtest.h>

#include <cmath>

#include "hopslope/compensator.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/model.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/sensing.hpp"
#include "hopslope/slope_estimator.hpp"

namespace hopslope {
namespace {

// One stance of `samples` observations with the foot centre at (x, z) (plus per-sample
// noise of sd `noise` on each axis), then the liftoff observation. Returns update()'s
// value at the liftoff.
bool feed_stance(SlopeEstimator& e, double x, double z, int samples, double noise, std::uint64_t& counter,
                 HopEvent end = HopEvent::liftoff) {
  Observation o;
  o.phase = ContactPhase::stance;
  for (int i = 0; i < samples; ++i, ++counter) {
    o.state.foot_pos_m = Vec3{x + noise * random_normal(1, 1, counter), 0.0, z + noise * random_normal(1, 2, counter)};
    EXPECT_FALSE(e.update(o, i == 0 ? HopEvent::touchdown : HopEvent::none, true));
  }
  o.phase = ContactPhase::flight;
  o.state.foot_pos_m = Vec3{x, 0.0, z + 1e-3};
  return e.update(o, end, false);
}

// Footholds on slopes 0-30 deg, their heights scattered by sd 1e-5 m (the stance mean of
// noisy samples), spread 1 mm apart along x as a drifting hop leaves them, and a prior
// that believes the slope flat (sd 30 deg): the estimate is within 4 of its own stated
// sds of the truth, and that sd is below 0.1 deg after 20 footholds.
TEST(SlopeEstimator, RecoversThePhiOfSyntheticFootholds) {
  for (double deg : {0.0, 10.0, 20.0, 30.0}) {
    const double phi = deg_to_rad(deg);
    SlopeEstimator e({0.0, deg_to_rad(30.0), 1e-5});
    std::uint64_t counter = 0;
    for (int i = 0; i < 20; ++i) {
      const double x = 0.3 + 1e-3 * i;
      const double z = x * std::tan(phi) + 0.005 / std::cos(phi) + 1e-5 * random_normal(2, 3, static_cast<std::uint64_t>(i));
      feed_stance(e, x, z, 100, 1e-4, counter);  // the mean of 100 samples of sd 1e-4: sd 1e-5
    }
    EXPECT_EQ(e.footholds(), 20);
    EXPECT_LT(e.sigma_rad(), deg_to_rad(0.1)) << deg;
    EXPECT_NEAR(e.phi_rad(), phi, 4.0 * e.sigma_rad()) << deg;
    EXPECT_GT(e.sigma_rad(), 0.0);
  }
}

// With noise-free footholds 1 cm apart the estimate is the slope to rounding.
TEST(SlopeEstimator, ExactFootholdsGiveTheSlope) {
  const double phi = deg_to_rad(23.0);
  SlopeEstimator e({0.0, deg_to_rad(30.0), 1e-5});
  std::uint64_t counter = 0;
  for (int i = 0; i < 3; ++i) feed_stance(e, -0.01 * i, -0.01 * i * std::tan(phi), 10, 0.0, counter);
  EXPECT_NEAR(e.phi_rad(), phi, 1e-6);
}

// It cannot see the slope with one foothold, with every foothold on one vertical, or from
// bounces: then it returns its prior, bit for bit.
TEST(SlopeEstimator, ReturnsItsPriorWhileItCannotSee) {
  const double prior = deg_to_rad(12.5);
  SlopeEstimator e({prior, deg_to_rad(5.0), 1e-5});
  EXPECT_EQ(e.phi_rad(), prior);
  EXPECT_EQ(e.sigma_rad(), deg_to_rad(5.0));
  std::uint64_t counter = 0;
  EXPECT_FALSE(feed_stance(e, 0.2, 0.1, 50, 0.0, counter));  // one foothold
  EXPECT_FALSE(feed_stance(e, 0.2, 0.4, 50, 0.0, counter));  // the same x: a vertical line
  EXPECT_EQ(e.footholds(), 2);
  EXPECT_EQ(e.phi_rad(), prior);
  EXPECT_FALSE(feed_stance(e, 0.5, 0.0, 5, 0.0, counter, HopEvent::bounce));  // a bounce: no foothold
  EXPECT_EQ(e.footholds(), 2);
  EXPECT_EQ(e.phi_rad(), prior);
  // A third foothold elsewhere lets it see: the estimate moves off the prior.
  EXPECT_TRUE(feed_stance(e, 0.21, 0.1 + 0.01 * std::tan(deg_to_rad(30.0)), 50, 0.0, counter));
  EXPECT_NE(e.phi_rad(), prior);
}

// On the core, a robot that believes a 30 deg slope flat and starts tilted 3 deg (it hops
// along the slope, so its footholds spread by ~1 cm) estimates the slope, and the
// compensator works with the estimate: the run reports it, within 4 of its own stated
// sds of the truth, and holds for 3 s.
TEST(SlopeEstimator, CoreRunEstimatesTheSlopeItWasNotTold) {
  Scenario sc;
  sc.ground.slope_deg = 30.0;
  sc.initial.tilt_deg = 3.0;
  sc.sim.duration_s = 3.0;
  sc.control.mode = ControlMode::both;
  sc.control.assumed_slope_error_deg = -30.0;  // believes flat
  sc.control.slope_estimator = 1.0;
  const RunResult r = run_scenario(sc, "core");
  EXPECT_EQ(r.status, RunStatus::ok);
  EXPECT_FALSE(r.metrics.fell);
  ASSERT_GE(r.control.footholds, 3);
  EXPECT_LT(r.control.slope_sigma_rad, deg_to_rad(1.0));  // it has seen the slope: far below its prior's 30 deg
  EXPECT_NEAR(r.control.slope_rad, deg_to_rad(30.0), 4.0 * r.control.slope_sigma_rad) << rad_to_deg(r.control.slope_rad);
  // Off, the compensator keeps its belief and counts no footholds.
  sc.control.slope_estimator = 0.0;
  const RunResult off = run_scenario(sc, "core");
  EXPECT_EQ(off.control.slope_rad, 0.0);
  EXPECT_EQ(off.control.footholds, 0);
}

}  // namespace
}  // namespace hopslope

// The hop cycle and the metrics built on it, on constructed trajectories whose every
// phase is known; and the compensator fed an observation stream with injected foot
// bounces, which must not change a single command outside them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "hopslope/compensator.hpp"
#include "hopslope/hop_cycle.hpp"
#include "hopslope/metrics.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "scenario_helpers.hpp"

namespace hopslope {
namespace {

constexpr double kDt = 5e-6;

// A scripted trajectory on slope30: the foot at along-slope coordinate s and height h
// above the slope (along n), the body 0.1 m above it along n (the leg on the slope
// normal: no tilt) plus `body_lift` more.
struct Script {
  Slope slope = Slope::from_degrees(30.0);
  std::vector<Observation> obs;
  double s = 0.0;

  void add(double t, bool contact, double foot_h, double body_lift) {
    Observation o;
    o.time_s = t;
    o.phase = contact ? ContactPhase::stance : ContactPhase::flight;
    o.state.foot_pos_m = s * slope.tangent + (0.005 + foot_h) * slope.normal;
    o.state.body_pos_m = o.state.foot_pos_m + (0.1 + body_lift) * slope.normal;
    obs.push_back(o);
  }
  // n samples of one phase; the foot's along-slope coordinate changes by ds each sample.
  void run(int n, bool contact, double ds = 0.0, double foot_h = -1.0, double body_lift = 0.0) {
    for (int i = 0; i < n; ++i) {
      s += ds;
      const double t = static_cast<double>(obs.size()) * kDt;
      add(t, contact, foot_h < 0.0 ? (contact ? 0.0 : 0.01) : foot_h, body_lift);
    }
  }
};

Scenario slope30() { return load_scenario("slope30"); }

TEST(HopCycle, BounceLimitIsAQuarterOfTheBodysHalfPeriodOnTheSpring) {
  const HopCycleDef d = hop_cycle_def(slope30());
  EXPECT_NEAR(d.bounce_max_s, 0.25 * std::numbers::pi * std::sqrt(0.095 / 500.0), 1e-15);
  EXPECT_NEAR(d.bounce_max_s, 0.010826, 1e-6);
}

// The script: a drop, a 4-sample bounce, a 0.98 ms skip, a 40 ms stance, a real flight
// with a mid-air scuff (2 samples), a second 40 ms stance, and a fall 5 ms after its
// liftoff (the body sphere reaches the slope).
Script reference_script() {
  Script sc;
  sc.run(1, false);                           // t = 0
  sc.run(20000 - 1, false);                   // drop to t = 0.1 s
  sc.run(4, true, -2e-6);                     // bounce: 20 µs, slides 8 µm downhill
  sc.run(196, false, -0.5e-6);                // skip: 0.98 ms, footprint moves -98 µm
  sc.run(8000, true, 1e-9);                   // stance 40 ms, creeps +8 µm
  // Real flight: 259 ms; the body rises 0.2 m above its stance height and comes back.
  for (int i = 0; i < 51800; ++i) {
    const double u = static_cast<double>(i) / 51800.0;
    if (i == 20050 || i == 20051) {
      sc.run(1, true, 0.0, 0.0, 0.2 * std::sin(std::numbers::pi * u));  // a 10 µs scuff
    } else {
      sc.run(1, false, 1e-6, 0.01, 0.2 * std::sin(std::numbers::pi * u));
    }
  }
  sc.run(8000, true);                         // stance 40 ms
  sc.run(1000, false, 0.0, 0.01);             // 5 ms of flight ...
  // ... then the body sphere (r = 1 cm) reaches the slope: a fall.
  Observation o = sc.obs.back();
  o.time_s += kDt;
  o.state.body_pos_m = sc.s * sc.slope.tangent + 0.009 * sc.slope.normal;
  sc.obs.push_back(o);
  return sc;
}

TEST(HopCycle, ClassifiesTheScriptedPhases) {
  const Script sc = reference_script();
  HopCycle hc(hop_cycle_def(slope30()));
  int liftoffs = 0, bounces = 0, loaded = 0, falls = 0;
  for (const Observation& o : sc.obs) {
    switch (hc.update(o)) {
      case HopEvent::liftoff: ++liftoffs; break;
      case HopEvent::bounce: ++bounces; break;
      case HopEvent::loaded: ++loaded; break;
      case HopEvent::fall: ++falls; break;
      default: break;
    }
  }
  EXPECT_EQ(liftoffs, 2);
  EXPECT_EQ(bounces, 2);
  EXPECT_EQ(loaded, 2);
  EXPECT_EQ(falls, 1);
  EXPECT_EQ(hc.stances(), 2);
  EXPECT_EQ(hc.contacts(), 4);
  // The second liftoff's flight ended in a fall after 5 ms: not a hop.
  EXPECT_EQ(hc.hops(), 1);
  EXPECT_NEAR(hc.longest_bounce_s(), 4 * kDt, 1e-12);
  EXPECT_TRUE(hc.fell());
  EXPECT_STREQ(hc.fall_reason(), "body touched the slope");
}

TEST(HopCycle, CoarseObservationSeesTheSameStancesAndHops) {
  // A 1 kHz controller sees every 200th sample: the 20 µs bounce and the scuff fall
  // between its ticks, the stances do not.
  const Script sc = reference_script();
  HopCycle hc(hop_cycle_def(slope30()));
  for (std::size_t i = 0; i < sc.obs.size(); i += 200) hc.update(sc.obs[i]);
  hc.update(sc.obs.back());
  EXPECT_EQ(hc.stances(), 2);
  EXPECT_EQ(hc.hops(), 1);
  EXPECT_EQ(hc.bounces(), 0);
}

TEST(HopCycle, AContactSeenOnceAtATickIsABounceNotAStance) {
  // Even at 200 Hz a single tick in contact (5 ms apart) stays below the bounce limit.
  HopCycle hc(hop_cycle_def(slope30()));
  Script sc;
  sc.run(3, false);
  hc.update(sc.obs[0]);
  Observation c = sc.obs[1];
  c.phase = ContactPhase::stance;
  c.time_s = 0.005;
  EXPECT_EQ(hc.update(c), HopEvent::touchdown);
  Observation f = sc.obs[2];
  f.time_s = 0.010;
  EXPECT_EQ(hc.update(f), HopEvent::bounce);
  EXPECT_EQ(hc.stances(), 0);
}

TEST(Metrics, OnTheScriptedTrajectory) {
  const Script sc = reference_script();
  const Scenario s30 = slope30();
  MetricsAccumulator m(make_model(s30), sc.obs.front());
  bool alive = true;
  std::size_t i = 1;
  for (; i < sc.obs.size() && alive; ++i) alive = m.add(sc.obs[i], {}, {});
  EXPECT_FALSE(alive);
  EXPECT_EQ(i, sc.obs.size());  // stopped at the last sample: the fall
  const RunMetrics r = m.finish(sc.obs.back());
  EXPECT_EQ(r.hops, 1);
  EXPECT_EQ(r.stances, 2);
  EXPECT_EQ(r.bounces, 2);
  EXPECT_EQ(r.contacts, 4);
  EXPECT_NEAR(r.longest_bounce_s, 20e-6, 1e-12);
  EXPECT_TRUE(r.fell);
  EXPECT_NEAR(r.fall_time_s, sc.obs.back().time_s, 1e-15);
  EXPECT_NEAR(r.first_touchdown_s, 0.1, 1e-12);
  // Stances: both 40 ms (8000 samples).
  ASSERT_EQ(r.stance_durations_s.size(), 2u);
  EXPECT_NEAR(r.stance_durations_s[0], 0.04, 1e-9);
  EXPECT_NEAR(r.stance_durations_s[1], 0.04, 1e-9);
  // One real flight (the drop is not one; the last flight ended in the fall), the scuff
  // inside it does not split it: its apex is the body's peak, 0.2 m above the stance
  // height, measured vertically above the slope.
  ASSERT_EQ(r.apex_heights_m.size(), 1u);
  const double stance_height = (0.005 + 0.1) / std::cos(deg_to_rad(30.0));
  const double lift_at_apex = (0.01 + 0.2) / std::cos(deg_to_rad(30.0));
  EXPECT_NEAR(r.apex_heights_m[0], stance_height + lift_at_apex, 1e-6);
  EXPECT_NEAR(r.shortest_flight_s, 51800 * kDt, 1e-9);
  // Slip: the bounce's in-contact samples (3 of its 4: the touchdown sample is the
  // impact); the skip's footprint, from the bounce's end sample to the landing sample
  // (196 samples of -0.5 µm, the landing sample's +1 nm); the first stance's creep after
  // its landing sample (7999 samples); nothing of the real flight or the scuff.
  const double bounce_slide = -3 * 2e-6;
  const double skip = -196 * 0.5e-6 + 1e-9;
  const double creep = 7999 * 1e-9;
  EXPECT_NEAR(r.foot_slip_net_m, bounce_slide + skip + creep, 1e-12);
  EXPECT_NEAR(r.foot_slip_path_m, -bounce_slide - skip + creep, 1e-12);
  EXPECT_NEAR(r.foot_skip_path_m, -skip, 1e-12);
  // Travel: first to last sample in contact, both on the slope.
  const double s_first = -2e-6, s_last = -8e-6 - 98e-6 + 8e-6 + (51800 - 2) * 1e-6;
  EXPECT_NEAR(r.foot_travel_m, s_last - s_first, 1e-9);
}

TEST(Metrics, AFlightAfterABounceThatLastsPastTheLimitIsNotSlip) {
  Script sc;
  sc.run(1, false);
  sc.run(1000, false);
  sc.run(2, true);                 // bounce
  sc.run(4000, false, 1e-6);       // 20 ms in the air: a real flight, 4 mm along the slope
  sc.run(3000, true);
  MetricsAccumulator m(make_model(slope30()), sc.obs.front());
  for (std::size_t i = 1; i < sc.obs.size(); ++i) m.add(sc.obs[i], {}, {});
  const RunMetrics r = m.finish(sc.obs.back());
  EXPECT_EQ(r.bounces, 1);
  EXPECT_EQ(r.foot_slip_path_m, 0.0);
  EXPECT_EQ(r.foot_skip_path_m, 0.0);
}

// ---- The compensator under injected bounces. ----

struct Recorded {
  std::vector<Observation> obs;
  std::vector<std::size_t> touchdowns;  // indices of contact starts that became stances
};

Recorded record_core(const char* mode, double duration_s) {
  Scenario sc = slope30();
  set_param(sc, "control", mode);
  set_param(sc, "duration_s", std::to_string(duration_s));
  auto engine = create_engine("core", sc);
  Compensator comp(make_model(sc));
  HopCycle hc(hop_cycle_def(sc));
  Recorded rec;
  const long long n = sample_count(sc);
  rec.obs.reserve(static_cast<std::size_t>(n) + 1);
  for (long long i = 0; i <= n; ++i) {
    const Observation o = engine->observe();
    rec.obs.push_back(o);
    hc.update(o);
    engine->step(comp.update(o));
  }
  // Touchdowns of stances: contact starts followed by >= 20 ms of contact.
  for (std::size_t i = 1; i + 4000 < rec.obs.size(); ++i) {
    if (rec.obs[i].phase == ContactPhase::stance && rec.obs[i - 1].phase == ContactPhase::flight &&
        rec.obs[i + 4000].phase == ContactPhase::stance)
      rec.touchdowns.push_back(i);
  }
  return rec;
}

std::vector<Actuation> commands(const Scenario& sc, const std::vector<Observation>& obs) {
  Compensator comp(make_model(sc));
  std::vector<Actuation> out;
  out.reserve(obs.size());
  for (const Observation& o : obs) out.push_back(comp.update(o));
  return out;
}

void expect_bounces_change_nothing(const char* mode) {
  const Recorded rec = record_core(mode, 1.2);
  ASSERT_GE(rec.touchdowns.size(), 2u) << "the recording needs two landings";
  Scenario sc = slope30();
  set_param(sc, "control", mode);
  const std::vector<Actuation> clean = commands(sc, rec.obs);

  // Inject 1..10-sample contacts (5–50 µs) in the flights: 1.5 ms before each landing
  // (the pattern the rigid engines show) and in mid-flight.
  std::vector<Observation> bouncy = rec.obs;
  std::vector<bool> injected(bouncy.size(), false);
  int k = 1;
  auto inject = [&](std::size_t at, int len) {
    for (int j = 0; j < len; ++j) {
      ASSERT_EQ(bouncy[at + j].phase, ContactPhase::flight);
      bouncy[at + j].phase = ContactPhase::stance;
      injected[at + j] = true;
    }
  };
  for (std::size_t td : rec.touchdowns) {
    inject(td - 300 - k, k);
    inject(td - 20000 - k, k);
    k = std::min(10, k * 3);
  }
  const std::vector<Actuation> with = commands(sc, bouncy);
  int compared = 0, nonzero = 0;
  for (std::size_t i = 0; i < with.size(); ++i) {
    if (injected[i]) continue;
    ASSERT_EQ(with[i].force_on_body_N, clean[i].force_on_body_N) << mode << " sample " << i << " t = " << rec.obs[i].time_s;
    ++compared;
    if (clean[i].force_on_body_N.norm() > 0.0) ++nonzero;
  }
  EXPECT_GT(nonzero, 10000) << "the compensator commanded almost nothing: the comparison proves little";
  EXPECT_GT(compared, 200000);
}

TEST(CompensatorBounces, InjectedBouncesLeaveEveryOtherCommandUnchangedBoth) { expect_bounces_change_nothing("both"); }
TEST(CompensatorBounces, InjectedBouncesLeaveEveryOtherCommandUnchangedStep1) {
  expect_bounces_change_nothing("step1");
}

TEST(CompensatorBounces, ABounceIsNotAFlight) {
  const Recorded rec = record_core("both", 1.2);
  ASSERT_GE(rec.touchdowns.size(), 2u);
  Scenario sc = slope30();
  set_param(sc, "control", "both");
  std::vector<Observation> bouncy = rec.obs;
  bouncy[rec.touchdowns[1] - 400].phase = ContactPhase::stance;
  Compensator a(make_model(sc)), b(make_model(sc));
  for (const Observation& o : rec.obs) a.update(o);
  for (const Observation& o : bouncy) b.update(o);
  EXPECT_EQ(b.telemetry().flights, a.telemetry().flights);
  EXPECT_EQ(b.telemetry().bounces, a.telemetry().bounces + 1);
  EXPECT_EQ(b.telemetry().alpha_target_rad, a.telemetry().alpha_target_rad);
}

}  // namespace
}  // namespace hopslope

namespace hopslope {
namespace {

// LegTilt's shortcut: whenever certainly_below() says a tilt is below a threshold, the exact
// tilt (the old expression, atan2 and all) is below it; and it does say so for tilts clearly
// below, so the atan2 is skipped there. Legs at random angles, many within 1e-9 rad of the
// threshold on either side, on slopes 0-60 deg; thresholds up to 80 deg (tan < 10).
TEST(LegTilt, CertainlyBelowNeverContradictsTheExactTilt) {
  std::uint64_t x = 0x9e3779b97f4a7c15ULL;
  auto uniform = [&x] {  // splitmix64 in [0, 1)
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  int said_below = 0, clearly_below = 0, clearly_below_said = 0, near = 0;
  for (int i = 0; i < 200000; ++i) {
    const Slope slope = Slope::from_degrees(60.0 * uniform());
    const double threshold = 1e-3 + 1.39 * uniform();  // rad, < 80 deg
    // Tilt (angle from the slope normal) near the threshold or anywhere below 1.5 rad.
    const int kind = i % 4;
    double tilt = kind == 0 ? threshold + (uniform() - 0.5) * 2e-9
                  : kind == 1 ? threshold * (1.0 + (uniform() - 0.5) * 1e-6)
                              : 1.5 * uniform();
    if (uniform() < 0.5) tilt = -tilt;
    const double len = 0.05 + 0.2 * uniform();
    const double a = tilt - slope.phi_rad;  // the leg angle from the vertical
    HopperState s{};
    const double fx = uniform() - 0.5;
    const double fz = uniform();
    s.foot_pos_m = Vec3(fx, 0.0, fz);
    s.body_pos_m = s.foot_pos_m + len * Vec3(std::sin(a), 0.0, std::cos(a));
    const LegTilt t(s, slope);
    const double exact = std::abs(leg_angle_rad(s) + slope.phi_rad);
    ASSERT_EQ(t.exact(), exact);  // bit for bit the expression the consumers used
    const bool below = t.certainly_below(std::tan(threshold));
    if (below) {
      ++said_below;
      ASSERT_LT(exact, threshold) << "tilt " << tilt << " threshold " << threshold << " slope " << slope.phi_rad;
    }
    if (kind < 2) ++near;
    if (std::abs(tilt) < 0.999 * threshold) {
      ++clearly_below;
      clearly_below_said += below ? 1 : 0;
    }
    // A tilt's own tangent as the threshold (the metrics' running maximum): below it means
    // below that tilt's exact value.
    HopperState moved = s;
    moved.body_pos_m += Vec3(1e-3 * uniform(), 0.0, 0.0);
    const LegTilt other(moved, slope);
    if (other.certainly_below(t.tan_tilt())) {
      ASSERT_LT(other.exact(), exact);
    }
  }
  EXPECT_GT(near, 90000);
  EXPECT_GT(said_below, 10000);
  EXPECT_EQ(clearly_below_said, clearly_below);  // the shortcut is taken wherever it clearly can be
}

// The metrics' largest tilt with the shortcut equals the maximum of the exact tilt over
// every sample of a run (computed here without it).
TEST(LegTilt, MetricsMaxTiltEqualsTheExactMaximum) {
  Scenario sc = slope30();
  sc.sim.duration_s = 0.6;
  sc.sim.trajectory_decimation = 1;  // every sample
  sc.initial.tilt_deg = 2.0;
  sc.control.mode = ControlMode::step1;
  RunOptions opts;
  opts.record_trajectory = true;
  const RunResult r = run_scenario(sc, "core", opts);
  ASSERT_EQ(static_cast<long long>(r.trajectory.size()), r.metrics.steps + 1);
  const double phi = deg_to_rad(sc.ground.slope_deg);
  double max_deg = 0.0;  // over the samples after the first, as the metrics count them
  for (std::size_t i = 1; i < r.trajectory.size(); ++i)
    max_deg = std::max(max_deg, rad_to_deg(std::abs(r.trajectory[i].leg_angle_rad + phi)));
  EXPECT_EQ(r.metrics.max_tilt_from_normal_deg, max_deg);
  EXPECT_GT(max_deg, 30.0);
}

}  // namespace
}  // namespace hopslope

// The sensing and actuation layer (run/include/hopslope/sensing.hpp): its noise has
// the mean and sigma asked for, its delays and lag are the ones asked for, a seed gives
// one run and another seed another, and every knob is range-checked.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/sensing.hpp"

namespace hopslope {
namespace {

constexpr double kDt = 5e-6;
constexpr int kN = 200000;

Observation truth_at(long long n) {
  Observation o;
  o.time_s = static_cast<double>(n) * kDt;
  o.state.foot_pos_m = Vec3{0.01, 0.0, 0.02};
  o.state.body_pos_m = Vec3{0.03, 0.0, 0.12};
  o.state.body_vel_m_s = Vec3{0.4, 0.0, -0.3};
  o.state.foot_vel_m_s = Vec3{0.1, 0.0, 0.2};
  o.phase = (n / 1000) % 2 == 0 ? ContactPhase::flight : ContactPhase::stance;
  return o;
}

struct Stats {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  void add(double v) { sum += v; sum2 += v * v; ++n; }
  double mean() const { return sum / n; }
  double sigma() const { return std::sqrt(sum2 / n - mean() * mean()); }
};

TEST(Sensing, GeneratorIsAPureFunctionOfSeedStreamAndCounter) {
  EXPECT_EQ(random_bits(1, 2, 3), random_bits(1, 2, 3));
  EXPECT_NE(random_bits(1, 2, 3), random_bits(2, 2, 3));
  EXPECT_NE(random_bits(1, 2, 3), random_bits(1, 3, 3));
  EXPECT_NE(random_bits(1, 2, 3), random_bits(1, 2, 4));
  Stats u, z;
  for (int i = 0; i < kN; ++i) {
    u.add(random_uniform(9, 1, static_cast<std::uint64_t>(i)));
    z.add(random_normal(9, 1, static_cast<std::uint64_t>(i)));
  }
  EXPECT_NEAR(u.mean(), 0.5, 0.005);
  EXPECT_NEAR(u.sigma(), std::sqrt(1.0 / 12.0), 0.005);
  EXPECT_NEAR(z.mean(), 0.0, 0.01);  // 4.5 standard errors at 200000 samples
  EXPECT_NEAR(z.sigma(), 1.0, 0.01);
}

TEST(Sensing, NoiseHasTheRequestedSigmaOnEveryQuantity) {
  SensingDef def;
  def.pos_noise_m = 2e-3;
  def.vel_noise_m_s = 0.05;
  def.seed = 11;
  SensingLayer pv(def, kDt);
  Stats bx, bz, fx, fvz;
  for (int n = 0; n < kN; ++n) {
    const Observation t = truth_at(n);
    const Observation o = pv.sense(n, t);
    bx.add(x_of(o.state.body_pos_m) - x_of(t.state.body_pos_m));
    bz.add(z_of(o.state.body_pos_m) - z_of(t.state.body_pos_m));
    fx.add(x_of(o.state.foot_pos_m) - x_of(t.state.foot_pos_m));
    fvz.add(z_of(o.state.foot_vel_m_s) - z_of(t.state.foot_vel_m_s));
  }
  for (const Stats* s : {&bx, &bz, &fx}) {
    EXPECT_NEAR(s->mean(), 0.0, 0.01 * def.pos_noise_m);
    EXPECT_NEAR(s->sigma() / def.pos_noise_m, 1.0, 0.01);
  }
  EXPECT_NEAR(fvz.mean(), 0.0, 0.01 * def.vel_noise_m_s);
  EXPECT_NEAR(fvz.sigma() / def.vel_noise_m_s, 1.0, 0.01);
  // The four position axes are independent streams.
  double cross = 0.0;
  SensingLayer again(def, kDt);
  for (int n = 0; n < 20000; ++n) {
    const Observation t = truth_at(n);
    const Observation o = again.sense(n, t);
    cross += (x_of(o.state.body_pos_m) - x_of(t.state.body_pos_m)) * (x_of(o.state.foot_pos_m) - x_of(t.state.foot_pos_m));
  }
  EXPECT_NEAR(cross / 20000 / (def.pos_noise_m * def.pos_noise_m), 0.0, 0.05);
}

TEST(Sensing, LateralNoiseOnlyInSpaceAndTheSagittalDrawsUnchanged) {
  SensingDef def;
  def.pos_noise_m = 2e-3;
  def.vel_noise_m_s = 0.05;
  def.seed = 5;
  SensingLayer planar(def, kDt, false);
  SensingLayer space(def, kDt, true);
  Stats by, fvy;
  for (int n = 0; n < kN; ++n) {
    const Observation t = truth_at(n);
    const Observation a = planar.sense(n, t);
    const Observation b = space.sense(n, t);
    // A planar run's y stays exactly as it was (0); x and z get the same draws either way.
    ASSERT_EQ(y_of(a.state.body_pos_m), y_of(t.state.body_pos_m));
    ASSERT_EQ(y_of(a.state.foot_vel_m_s), y_of(t.state.foot_vel_m_s));
    ASSERT_EQ(x_of(a.state.body_pos_m), x_of(b.state.body_pos_m));
    ASSERT_EQ(z_of(a.state.foot_vel_m_s), z_of(b.state.foot_vel_m_s));
    by.add(y_of(b.state.body_pos_m) - y_of(t.state.body_pos_m));
    fvy.add(y_of(b.state.foot_vel_m_s) - y_of(t.state.foot_vel_m_s));
  }
  EXPECT_NEAR(by.sigma() / def.pos_noise_m, 1.0, 0.01);
  EXPECT_NEAR(fvy.sigma() / def.vel_noise_m_s, 1.0, 0.01);
}

TEST(Sensing, LegAngleAndRateNoiseActOnTheLegOnly) {
  SensingDef def;
  def.leg_angle_noise_deg = 0.5;
  def.leg_rate_noise_deg_per_s = 20.0;
  SensingLayer layer(def, kDt);
  Stats da, dr;
  for (int n = 0; n < kN; ++n) {
    const Observation t = truth_at(n);
    const Observation o = layer.sense(n, t);
    da.add(rad_to_deg(leg_angle_rad(o.state) - leg_angle_rad(t.state)));
    dr.add(rad_to_deg(leg_rate_rad_s(o.state) - leg_rate_rad_s(t.state)));
    ASSERT_NEAR((o.state.body_pos_m - o.state.foot_pos_m).norm(), (t.state.body_pos_m - t.state.foot_pos_m).norm(), 1e-15);
    ASSERT_EQ(o.state.foot_pos_m, t.state.foot_pos_m);
    ASSERT_EQ(o.state.foot_vel_m_s, t.state.foot_vel_m_s);
  }
  EXPECT_NEAR(da.mean(), 0.0, 0.01 * def.leg_angle_noise_deg);
  EXPECT_NEAR(da.sigma() / def.leg_angle_noise_deg, 1.0, 0.01);
  EXPECT_NEAR(dr.mean(), 0.0, 0.01 * def.leg_rate_noise_deg_per_s);
  // The rate noise is added to the rate of the turned leg: the rate's error is exactly
  // the draw, not a few % off from the angle noise's change of the leg vector.
  EXPECT_NEAR(dr.sigma() / def.leg_rate_noise_deg_per_s, 1.0, 0.01);
}

TEST(Sensing, ContactErrorsHaveTheRequestedRates) {
  SensingDef def;
  def.contact_miss_prob = 0.05;
  def.contact_false_prob = 0.01;
  SensingLayer layer(def, kDt);
  int stance = 0, missed = 0, flight = 0, falses = 0;
  for (int n = 0; n < kN; ++n) {
    const Observation t = truth_at(n);
    const Observation o = layer.sense(n, t);
    if (t.phase == ContactPhase::stance) {
      ++stance;
      missed += o.phase == ContactPhase::flight ? 1 : 0;
    } else {
      ++flight;
      falses += o.phase == ContactPhase::stance ? 1 : 0;
    }
  }
  const double pm = static_cast<double>(missed) / stance, pf = static_cast<double>(falses) / flight;
  // Binomial standard errors: 0.00069 and 0.00031.
  EXPECT_NEAR(pm, def.contact_miss_prob, 0.003);
  EXPECT_NEAR(pf, def.contact_false_prob, 0.0015);
}

TEST(Sensing, MeasurementDelayAndQuantisation) {
  SensingDef def;
  def.delay_s = 37 * kDt;
  def.pos_quantum_m = 1e-3;
  def.vel_quantum_m_s = 0.25;
  SensingLayer layer(def, kDt);
  ASSERT_EQ(layer.sense_delay_samples(), 37);
  for (int n = 0; n < 200; ++n) {
    const Observation o = layer.sense(n, truth_at(n));
    const long long from = n < 37 ? 0 : n - 37;  // before the first delayed reading: the first one
    EXPECT_EQ(o.time_s, truth_at(from).time_s) << n;
    EXPECT_EQ(o.phase, truth_at(from).phase);
    EXPECT_DOUBLE_EQ(z_of(o.state.body_pos_m), 0.12);
    EXPECT_DOUBLE_EQ(x_of(o.state.foot_pos_m), 0.01);
    EXPECT_DOUBLE_EQ(x_of(o.state.body_vel_m_s), 0.5);   // 0.4 to the nearest 0.25
    EXPECT_DOUBLE_EQ(z_of(o.state.body_vel_m_s), -0.25);  // -0.3
  }
}

TEST(Sensing, ActuatorLatencyLagAndQuantisation) {
  SensingDef def;
  def.actuator_delay_s = 10 * kDt;
  def.actuator_bandwidth_Hz = 100.0;
  SensingLayer layer(def, kDt);
  ASSERT_EQ(layer.actuator_delay_samples(), 10);
  const double g = 1.0 - std::exp(-2.0 * std::numbers::pi * 100.0 * kDt);
  const Actuation step{Vec3{1.0, 0.0, -2.0}};
  for (int n = 0; n < 5000; ++n) {
    const Actuation a = layer.actuate(step);
    // Sample n sees the command of sample n - 10, through the lag started at rest.
    const double expect = n < 10 ? 0.0 : 1.0 - std::pow(1.0 - g, n - 9);
    ASSERT_NEAR(x_of(a.force_on_body_N), expect, 1e-12) << n;
    ASSERT_NEAR(z_of(a.force_on_body_N), -2.0 * expect, 1e-12) << n;
  }
  // The time constant: 63 % of the step after 1/(2 pi f_c) s (+ the latency).
  SensingDef q;
  q.actuator_quantum_N = 0.1;
  SensingLayer ql(q, kDt);
  const Actuation a = ql.actuate({Vec3{0.26, 0.0, -0.04}});
  EXPECT_DOUBLE_EQ(x_of(a.force_on_body_N), 0.3);
  EXPECT_DOUBLE_EQ(z_of(a.force_on_body_N), 0.0);
}

// The bits of a run that noise moves: the final true state, the drift, the samples run.
std::string result_text(const RunResult& r) {
  std::string t = std::to_string(r.metrics.steps) + " " + format_double(r.metrics.drift_m);
  for (const TrajectorySample& s : r.trajectory)
    t += " " + format_double(x_of(s.body_pos_m)) + " " + format_double(z_of(s.body_pos_m)) + " " + format_double(x_of(s.force_on_body_N));
  return t;
}

TEST(Sensing, SameSeedSameRunOtherSeedOtherRun) {
  auto run = [](const std::string& seed) {
    Scenario sc = load_scenario("slope30");
    apply_overrides(sc, {"duration_s=0.6", "dt_s=1e-5", "control=both", "sense_pos_noise_m=2e-4",
                         "sense_vel_noise_m_s=0.02", "seed=" + seed});
    RunOptions o;
    o.record_trajectory = true;
    return run_scenario(sc, "core", o);
  };
  const RunResult a = run("3"), b = run("3"), c = run("4");
  EXPECT_EQ(result_text(a), result_text(b));
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  EXPECT_EQ(a.trajectory.back().body_pos_m, b.trajectory.back().body_pos_m);
  EXPECT_NE(result_text(a), result_text(c));
}

TEST(Sensing, TheSeedAloneDoesNotTurnTheLayerOn) {
  Scenario sc = load_scenario("slope30");
  EXPECT_FALSE(sc.sensing.active());
  set_param(sc, "seed", "12");
  EXPECT_FALSE(sc.sensing.active());
  apply_overrides(sc, {"duration_s=0.5", "control=both"});
  Scenario plain = sc;
  plain.sensing.seed = 0;
  RunOptions o;
  o.record_trajectory = true;
  EXPECT_EQ(result_text(run_scenario(sc, "core", o)), result_text(run_scenario(plain, "core", o)));
  set_param(sc, "actuator_bandwidth_Hz", "1e9");
  EXPECT_TRUE(sc.sensing.active());
}

TEST(Sensing, KnobsAreRangeChecked) {
  const std::vector<std::pair<std::string, std::string>> bad{
      {"sense_pos_noise_m", "-1e-3"}, {"sense_vel_noise_m_s", "nan"}, {"contact_miss_prob", "1.5"},
      {"contact_false_prob", "-0.1"}, {"sense_delay_s", "-1"},        {"actuator_delay_s", "20"},
      {"actuator_bandwidth_Hz", "-5"}, {"actuator_quantum_N", "-1"},   {"seed", "1.5"},
      {"seed", "-1"},                  {"sense_leg_angle_noise_deg", "100"}};
  for (const auto& [key, value] : bad) {
    Scenario sc = load_scenario("slope30");
    set_param(sc, key, value);
    try {
      validate(sc);
      ADD_FAILURE() << key << "=" << value << " was accepted";
    } catch (const ParamError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
    }
  }
  Scenario sc = load_scenario("slope30");
  for (const char* kv : {"dt_s=1e-8", "duration_s=1e-3", "sense_delay_s=0.1"}) {  // 1e7 samples of delay
    const std::string a(kv);
    set_param(sc, a.substr(0, a.find('=')), a.substr(a.find('=') + 1));
  }
  try {
    validate(sc);
    ADD_FAILURE() << "a delay of 1e7 samples was accepted";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "sense_delay_s");
  }
}

}  // namespace
}  // namespace hopslope

namespace hopslope {
namespace {

// The compensator's beliefs: by default the world's values to the bit; when set, the
// compensator acts on them (and only the compensator: the world stays as it was).
TEST(Beliefs, DefaultsAreTheWorldAndEachBeliefChangesTheCommand) {
  Scenario sc = load_scenario("slope30");
  apply_overrides(sc, {"duration_s=0.6", "dt_s=1e-5", "control=both"});
  const ModelPtr m = make_model(sc);
  EXPECT_EQ(m->believed_slope().phi_rad, m->slope().phi_rad);
  EXPECT_EQ(m->believed_slope().normal, m->slope().normal);
  EXPECT_EQ(m->believed_hopper().body_mass_kg, m->hopper().body_mass_kg);
  EXPECT_EQ(m->believed_hopper().spring_k_N_per_m, m->hopper().spring_k_N_per_m);
  RunOptions o;
  o.record_trajectory = true;
  const std::string told = result_text(run_scenario(sc, "core", o));
  for (const char* belief : {"assumed_slope_error_deg=2", "assumed_body_mass_kg=0.1", "assumed_foot_mass_kg=0.006",
                             "assumed_spring_k_N_per_m=550"}) {
    Scenario b = sc;
    apply_overrides(b, {belief});
    const ModelPtr mb = make_model(b);
    EXPECT_EQ(mb->slope().phi_rad, m->slope().phi_rad) << belief;  // the world is unchanged
    EXPECT_EQ(mb->hopper().body_mass_kg, m->hopper().body_mass_kg) << belief;
    EXPECT_NE(result_text(run_scenario(b, "core", o)), told) << belief;
  }
  Scenario b = sc;
  apply_overrides(b, {"assumed_slope_error_deg=-30"});  // believes the slope is flat
  EXPECT_EQ(make_model(b)->believed_slope().phi_rad, 0.0);
  for (const char* bad : {"assumed_slope_error_deg=60", "assumed_body_mass_kg=-1", "assumed_spring_k_N_per_m=-5"}) {
    Scenario x = sc;
    EXPECT_THROW(apply_overrides(x, {bad}), ParamError) << bad;
  }
}

}  // namespace
}  // namespace hopslope

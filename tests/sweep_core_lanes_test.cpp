// The sweep's core batch path: every lane of run_core_lanes() (CoreBatch + a compensator,
// metrics and health monitor per lane) gives the RunResult of run_scenario(sc, "core"), bit
// for bit: the whole run JSON (every metric, the compensator telemetry, the health
// numbers, the status) is compared as text, where doubles are written to round-trip.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <vector>

#include "hopslope/report.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/sweep_core_lanes.hpp"
#include "every_isa.hpp"
#include "sweep_helpers.hpp"

namespace hopslope {
namespace {

std::string result_text(const RunResult& r) {
  nlohmann::json j = run_json(r);
  j.erase("wall_s");
  j.erase("steps_per_s");
  // The compensator's telemetry whole, with what the run JSON leaves out.
  const CompensatorTelemetry& t = r.control;
  j["telemetry"] = {t.alpha_target_rad, t.alpha0_rad,        t.flight_time_s,     t.ab.a_rad_s,
                    t.ab.b_per_s,       t.pre_couple_N_m,    t.friction_scale,    t.flights,
                    t.bounces,          t.stance_ticks,      t.cone_scaled_ticks, t.cone_zeroed_ticks,
                    t.force_limited_ticks, t.slope_rad,      t.slope_sigma_rad,   t.footholds};
  return j.dump();
}

Scenario make(const std::vector<std::string>& sets) {
  Scenario sc = load_scenario("slope30");
  apply_overrides(sc, sets);
  return sc;
}

void expect_lanes_equal_single_runs(const std::vector<Scenario>& cases, SimdIsa isa) {
  std::vector<const Scenario*> lanes;
  for (const Scenario& sc : cases) lanes.push_back(&sc);
  const std::vector<RunResult> batch = run_core_lanes(lanes, nullptr, isa);
  ASSERT_EQ(batch.size(), cases.size());
  int fell = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const RunResult single = run_scenario(cases[i], "core");
    EXPECT_EQ(result_text(batch[i]), result_text(single)) << "lane " << i;
    EXPECT_EQ(batch[i].metrics.steps, single.metrics.steps) << "lane " << i;
    fell += single.metrics.fell ? 1 : 0;
  }
  // The cases are chosen so that some lanes end early (a fall) while others go on.
  EXPECT_GT(fell, 0);
  EXPECT_LT(fell, static_cast<int>(cases.size()));
}

TEST(SweepCoreLanes, EveryModeTiltAndGainEqualsSingleRuns) {
  std::vector<Scenario> cases;
  for (const char* mode : {"none", "step1", "damping", "both"})
    for (const char* tilt : {"0.006", "2"})
      cases.push_back(make({"duration_s=0.55", "dt_s=1e-5", std::string("control=") + mode, std::string("tilt_deg=") + tilt}));
  cases.push_back(make({"duration_s=0.55", "dt_s=1e-5", "control=both", "gamma_kg_per_s=15", "tilt_deg=1"}));
  cases.push_back(make({"duration_s=0.55", "dt_s=1e-5", "control=both", "control_rate_hz=1000", "tilt_deg=0.5"}));
  cases.push_back(make({"duration_s=0.4", "dt_s=1e-5", "control=step1", "drop_height_m=0.4"}));  // a shorter lane
  expect_lanes_equal_single_runs(cases, SimdIsa::best);
}

TEST(SweepCoreLanes, ScalarKernelAndAnotherModelEqualSingleRuns) {
  std::vector<Scenario> cases;
  for (const char* mode : {"none", "both"})
    for (const char* tilt : {"0", "0.006", "3"})
      cases.push_back(make({"duration_s=0.9", "dt_s=2e-5", "slope_deg=20", "mu_static=0.8",
                            std::string("control=") + mode, std::string("tilt_deg=") + tilt}));
  expect_lanes_equal_single_runs(cases, SimdIsa::scalar);
}

// Over a range of models (slope, friction, time step) and long enough for several hops,
// so that apex heights, stance times, slip and the largest tilt are all recorded; on the
// widest vectors and on the scalar lane. The quiet pass must have computed nearly every
// sample (a pass that always handed samples back would also give equal results).
TEST(SweepCoreLanes, HoppingLanesOverARangeOfModelsEqualSingleRuns) {
  struct Model {
    std::vector<std::string> sets;
    SimdIsa isa;
  };
  const std::vector<Model> models = {
      {{"slope_deg=30"}, SimdIsa::best},
      {{"slope_deg=10", "dt_s=1e-5"}, SimdIsa::best},
      {{"slope_deg=20", "mu_static=0.8", "mu_kinetic=0.6"}, SimdIsa::scalar},
      {{"slope_deg=35", "mu_static=1.0", "mu_kinetic=0.8"}, simd_isa_supported(SimdIsa::avx512) ? SimdIsa::avx512 : SimdIsa::sse2},
      {{"slope_deg=30", "mu_static=0.4", "mu_kinetic=0.3"}, SimdIsa::sse2},  // the foot slides
      {{"slope_deg=0"}, SimdIsa::best},
      {{"slope_deg=25", "max_force_N=0.05"}, SimdIsa::best},  // commands clipped to max_force_N
  };
  int apexes = 0, slipping = 0;
  long long scaled = 0, zeroed = 0, limited = 0;
  int mid_stance = 0;
  for (const Model& m : models) {
    std::vector<Scenario> cases;
    const auto add = [&](std::vector<std::string> sets) {
      sets.insert(sets.end(), m.sets.begin(), m.sets.end());
      for (const char* kv : {"duration_s=2.5", "dt_s=2e-5"}) sets.insert(sets.begin(), kv);
      cases.push_back(make(sets));
    };
    for (const char* mode : {"none", "step1", "damping", "both"})
      for (const char* tilt : {"0.006", "1"}) add({std::string("control=") + mode, std::string("tilt_deg=") + tilt});
    // The friction-cone limit scales and zeroes stance commands.
    add({"control=both", "assumed_mu=0.45", "friction_use=0.9"});
    add({"control=both", "assumed_mu=0.2"});
    // Runs that end inside the first stance (the telemetry's last friction scale is then a
    // stance's, not the 0 of the unloading leg before a liftoff).
    add({"control=both", "duration_s=0.37"});
    add({"control=damping", "duration_s=0.38", "assumed_mu=0.45", "friction_use=0.9"});
    std::vector<const Scenario*> lanes;
    for (const Scenario& sc : cases) lanes.push_back(&sc);
    CoreLaneStats stats;
    const std::vector<RunResult> batch = run_core_lanes(lanes, nullptr, m.isa, &stats);
    ASSERT_EQ(batch.size(), cases.size());
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const RunResult single = run_scenario(cases[i], "core");
      EXPECT_EQ(result_text(batch[i]), result_text(single)) << m.sets.front() << ", lane " << i;
      apexes += static_cast<int>(single.metrics.apex_heights_m.size());
      slipping += single.metrics.foot_slip_path_m > 1e-4 ? 1 : 0;
      scaled += single.control.cone_scaled_ticks;
      zeroed += single.control.cone_zeroed_ticks;
      limited += single.control.force_limited_ticks;
      mid_stance += single.control.friction_scale > 0.0 ? 1 : 0;
    }
    EXPECT_GT(stats.lane_samples, 0);
    EXPECT_GT(static_cast<double>(stats.quiet_samples), 0.99 * static_cast<double>(stats.lane_samples)) << m.sets.front();
    EXPECT_GT(static_cast<double>(stats.quiet_commands), 0.99 * static_cast<double>(stats.lane_samples)) << m.sets.front();
  }
  EXPECT_GT(apexes, 20);   // many complete flights were compared
  EXPECT_GT(slipping, 2);  // and lanes whose foot slipped
  EXPECT_GT(scaled, 100);  // commands the friction cone scaled,
  EXPECT_GT(zeroed, 100);  // zeroed,
  EXPECT_GT(limited, 100); // and clipped to max_force_N
  EXPECT_GT(mid_stance, 3);
}

// A stop raised before the run ends every lane at the first stop check, as it ends a
// single run: status interrupted, the metrics to that sample (the lanes' objects are
// brought up to date from the quiet pass first).
TEST(SweepCoreLanes, InterruptedLanesEqualInterruptedSingleRuns) {
  std::vector<Scenario> cases;
  for (const char* mode : {"none", "both"}) cases.push_back(make({"duration_s=1", std::string("control=") + mode}));
  std::vector<const Scenario*> lanes;
  for (const Scenario& sc : cases) lanes.push_back(&sc);
  const std::atomic<int> stop{2};
  const std::vector<RunResult> batch = run_core_lanes(lanes, &stop);
  RunOptions opts;
  opts.stop = &stop;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const RunResult single = run_scenario(cases[i], "core", opts);
    EXPECT_EQ(single.status, RunStatus::interrupted);
    EXPECT_EQ(single.metrics.steps, kStopCheckSamples);
    EXPECT_EQ(result_text(batch[i]), result_text(single)) << "lane " << i;
  }
}

TEST(SweepCoreLanes, LanesOfDifferentModelsAreRefused) {
  const Scenario a = make({"duration_s=0.1"});
  const Scenario b = make({"duration_s=0.1", "slope_deg=20"});
  EXPECT_THROW(run_core_lanes(std::vector<const Scenario*>{&a, &b}), ParamError);
  EXPECT_EQ(core_model_key(a), core_model_key(make({"duration_s=0.2", "tilt_deg=1", "control=both", "gamma_kg_per_s=3"})));
}

}  // namespace
}  // namespace hopslope

namespace hopslope {
namespace {

// Lanes with the sensing layer on (noise, contact errors, delays, lag, quantisation, each
// lane its own seed) still equal their single runs: each lane has its own layer.
TEST(SweepCoreLanes, SensingLayerLanesEqualSingleRuns) {
  std::vector<Scenario> cases;
  const std::vector<std::string> base{"duration_s=0.55", "dt_s=1e-5"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), base.begin(), base.end());
    return make(extra);
  };
  cases.push_back(with({"control=both", "sense_pos_noise_m=1e-4", "seed=1"}));
  cases.push_back(with({"control=both", "sense_pos_noise_m=1e-4", "seed=2"}));
  cases.push_back(with({"control=both", "sense_vel_noise_m_s=0.01", "sense_leg_angle_noise_deg=0.2",
                        "sense_leg_rate_noise_deg_per_s=5", "seed=3"}));
  cases.push_back(with({"control=step1", "contact_miss_prob=0.01", "contact_false_prob=0.001", "seed=4"}));
  cases.push_back(with({"control=both", "sense_delay_s=1e-3", "actuator_delay_s=5e-4", "actuator_bandwidth_Hz=200"}));
  cases.push_back(with({"control=both", "sense_pos_quantum_m=1e-5", "sense_vel_quantum_m_s=1e-3", "actuator_quantum_N=0.01"}));
  cases.push_back(with({"control=none", "tilt_deg=2", "sense_pos_noise_m=1e-3", "seed=5"}));  // falls
  cases.push_back(with({"control=both", "tilt_deg=0.5"}));  // the layer off, in the same batch
  expect_lanes_equal_single_runs(cases, SimdIsa::best);
}

}  // namespace
}  // namespace hopslope

namespace hopslope {
namespace {

// Every instruction set, each forced in turn (every_isa.hpp: one test per ISA, skipped with
// the reason where this run cannot use it): the kernel and the quiet passes compiled for
// that ISA give the single runs' results, on lanes that hop, fall and (second model) slide,
// and the quiet pass computed nearly every sample.
class SweepCoreLanesOnEveryIsa : public EveryIsa {};

TEST_P(SweepCoreLanesOnEveryIsa, HoppingFallingAndSlidingLanesEqualSingleRuns) {
  const std::vector<std::vector<std::string>> models = {{}, {"mu_static=0.4", "mu_kinetic=0.3"}};
  int fell = 0, slipping = 0, lanes_run = 0;
  for (const std::vector<std::string>& model : models) {
    std::vector<Scenario> cases;
    for (const char* mode : {"none", "step1", "damping", "both"})
      for (const char* tilt : {"0.006", "2"}) {
        std::vector<std::string> sets{"duration_s=0.55", "dt_s=1e-5", std::string("control=") + mode,
                                      std::string("tilt_deg=") + tilt};
        sets.insert(sets.end(), model.begin(), model.end());
        cases.push_back(make(sets));
      }
    std::vector<const Scenario*> lanes;
    for (const Scenario& sc : cases) lanes.push_back(&sc);
    CoreLaneStats stats;
    const std::vector<RunResult> batch = run_core_lanes(lanes, nullptr, GetParam(), &stats);
    ASSERT_EQ(batch.size(), cases.size());
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const RunResult single = run_scenario(cases[i], "core");
      EXPECT_EQ(result_text(batch[i]), result_text(single)) << to_string(GetParam()) << ", lane " << i;
      fell += single.metrics.fell ? 1 : 0;
      slipping += single.metrics.foot_slip_path_m > 1e-4 ? 1 : 0;
      ++lanes_run;
    }
    EXPECT_GT(static_cast<double>(stats.quiet_samples), 0.99 * static_cast<double>(stats.lane_samples));
  }
  EXPECT_GT(fell, 0);  // some lanes end early while others go on
  EXPECT_LT(fell, lanes_run);
  EXPECT_GT(slipping, 0);
}

INSTANTIATE_TEST_SUITE_P(EveryIsa, SweepCoreLanesOnEveryIsa, every_isa(), isa_name);

}  // namespace
}  // namespace hopslope

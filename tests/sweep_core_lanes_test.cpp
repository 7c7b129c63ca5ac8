// The sweep's core batch path: every lane of run_core_lanes() (CoreBatch + a compensator,
// metrics and health monitor per lane) gives the RunResult of run_scenario(sc, "core"), bit
// for bit: the whole run JSON (every metric, the compensator telemetry, the health
// numbers, the status) is compared as text, where doubles are written to round-trip.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hopslope/report.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/sweep_core_lanes.hpp"

namespace hopslope {
namespace {

std::string result_text(const RunResult& r) {
  nlohmann::json j = run_json(r);
  j.erase("wall_s");
  j.erase("steps_per_s");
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

TEST(SweepCoreLanes, LanesOfDifferentModelsAreRefused) {
  const Scenario a = make({"duration_s=0.1"});
  const Scenario b = make({"duration_s=0.1", "slope_deg=20"});
  EXPECT_THROW(run_core_lanes({&a, &b}), ParamError);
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

// The sweep's plumbing: which cases share a core batch (core_model_key, from the compiled
// CoreModel), and how often a sweep compiles (validates) a case.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hopslope/report.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/sweep.hpp"
#include "hopslope/sweep_core_lanes.hpp"
#include "hopslope/sweep_run.hpp"

namespace hopslope {
namespace {

Scenario make(const std::vector<std::string>& sets) {
  Scenario sc = load_scenario("slope30");
  apply_overrides(sc, sets);
  return sc;
}

std::string key_of(const std::vector<std::string>& sets) { return core_model_key(*make_model(make(sets))); }

std::string result_text(const RunResult& r) {
  nlohmann::json j = run_json(r);
  j.erase("wall_s");
  j.erase("steps_per_s");
  return j.dump();
}

// Parameters the core's CoreModel is not built from: cases that differ only in them share
// one batch. The slope estimator's three keys, the lean's azimuth and the patch length of
// the friction draw are the ones a hand-kept exclusion list once missed.
TEST(CoreBatchKey, CasesDifferingOutsideTheCoreModelShareOneKey) {
  const std::vector<std::string> base = {"duration_s=0.05"};
  const std::string k = key_of(base);
  for (const char* set : {"slope_estimator=1", "slope_prior_sigma_deg=3", "foothold_sigma_m=0.002", "tilt_azimuth_deg=20",
                          "mu_patch_m=0.5", "tilt_deg=1", "control=both", "gamma_kg_per_s=3", "duration_s=0.2",
                          "fall_tilt_deg=50", "decimation=7", "assumed_mu=0.5", "sense_pos_noise_m=1e-4", "seed=9"}) {
    std::vector<std::string> sets = base;
    sets.emplace_back(set);
    EXPECT_EQ(key_of(sets), k) << set;
  }
}

// Every CoreModel field splits a batch.
TEST(CoreBatchKey, CasesDifferingInTheCoreModelDoNot) {
  const std::string k = key_of({"duration_s=0.05"});
  for (const char* set : {"slope_deg=29", "mu_static=0.61", "mu_kinetic=0.41", "dt_s=1e-5", "gravity_m_s2=9.7",
                          "body_mass_kg=0.1", "foot_mass_kg=0.006", "body_radius_m=0.011", "foot_radius_m=0.006",
                          "spring_k_N_per_m=510", "rest_length_m=0.11", "max_force_N=2.5",
                          "integrator=semi_implicit_euler", "slope_heading_deg=10"}) {
    EXPECT_NE(key_of({"duration_s=0.05", set}), k) << set;
  }
}

// Lanes that differ only outside the CoreModel run as one batch, and each lane is still
// its own single run bit for bit (the slope estimator's lanes go through the objects).
TEST(CoreBatchKey, OneBatchOfThoseCasesEqualsSingleRuns) {
  std::vector<Scenario> cases;
  for (const char* set : {"slope_estimator=0", "slope_estimator=1", "slope_prior_sigma_deg=3", "foothold_sigma_m=0.002",
                          "mu_patch_m=0.5"}) {
    cases.push_back(make({"duration_s=0.4", "control=both", "slope_estimator=1", set}));
  }
  cases.push_back(make({"duration_s=0.4", "control=both"}));
  std::vector<ModelPtr> lanes;
  for (const Scenario& sc : cases) lanes.push_back(make_model(sc));
  const std::vector<RunResult> batch = run_core_lanes(lanes);
  ASSERT_EQ(batch.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i)
    EXPECT_EQ(result_text(batch[i]), result_text(run_scenario(cases[i], "core"))) << "lane " << i;
  lanes.push_back(make_model(make({"duration_s=0.4", "mu_static=0.7"})));
  EXPECT_THROW(run_core_lanes(lanes), ParamError);
}

// A sweep compiles (validates) each case once: at plan time, into the case's model, which
// every run of it (batch lanes and single runs alike) is built from. Lane cases (core, mu_sigma
// 0) and single runs (mu_sigma > 0: no lane) both, each run to the end.
TEST(SweepValidation, OneModelCompiledPerCase) {
  char dir[] = "/tmp/hopslope_sweep_validation_XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string spec = std::string(dir) + "/spec.json";
  {
    std::ofstream f(spec);
    f << R"({"name": "validation_count", "question": "How often is a case validated?", "scenario": "slope30",
             "set": {"duration_s": 0.05}, "engines": ["core"], "controls": ["none", "both"],
             "axes": [{"key": "tilt_deg", "values": [0.01, 0.02, 0.03]},
                      {"key": "mu_sigma", "values": [0, 0.05]}]})";
  }
  const sweep::Spec s = sweep::load_spec(spec, {});
  const std::size_t cases = sweep::make_plan(s, false).cases.size();
  ASSERT_EQ(cases, 12u);
  for (int jobs : {1, 2}) {
    sweep::SweepArgs a;
    a.spec = spec;
    a.jobs = jobs;
    a.json = true;
    a.out = std::string(dir) + "/out" + std::to_string(jobs);
    a.plots = false;
    long long compiled = 0;
    {
      const ModelCompileCounter counter;
      testing::internal::CaptureStdout();
      const int rc = sweep::cmd_sweep(a);
      const std::string out = testing::internal::GetCapturedStdout();
      EXPECT_EQ(rc, 0) << out;
      compiled = counter.count();
    }
    EXPECT_EQ(compiled, static_cast<long long>(cases)) << "jobs " << jobs;
    std::ifstream csv(a.out + "/results/results.csv");
    std::string line;
    long long rows = -1;  // the header
    while (std::getline(csv, line))
      if (line.rfind("#", 0) != 0) ++rows;  // past the provenance lines
    EXPECT_EQ(rows, static_cast<long long>(cases)) << "every case ran, jobs " << jobs;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hopslope

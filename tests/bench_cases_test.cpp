// The benchmark cases' one piece of arithmetic: the dt accuracy study (speed against
// accuracy), on the core model, whose integrator (paper eq. 1) is first order in dt.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "hopslope/bench_cases.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope::bench {
namespace {

Scenario first_flight() {
  Scenario sc = load_scenario("slope30");
  sc.control.mode = ControlMode::both;
  sc.sim.duration_s = 0.3;  // before the first touchdown (~0.348 s): a smooth flight
  validate(sc);
  return sc;
}

TEST(AccuracyStudy, ErrorsAreZeroAtTheReferenceAndShrinkAtFirstOrder) {
  int calls = 0;
  const auto rows = accuracy_study({"core"}, first_flight(), {2e-5, 5e-6, 1e-5},
                                   [&](const std::string&, double) { ++calls; }, nullptr);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(calls, 4);  // core's reference run, then core at each dt
  EXPECT_EQ(rows[0].dt_s, 5e-6);
  EXPECT_EQ(rows[1].dt_s, 1e-5);
  EXPECT_EQ(rows[2].dt_s, 2e-5);
  EXPECT_EQ(rows[0].compared, 301);  // t = 0, 1, ..., 300 ms
  EXPECT_EQ(rows[0].err_self_max_m, 0.0);
  EXPECT_EQ(rows[0].err_core_max_m, 0.0);  // core's own finest run is the common reference
  for (const AccuracyRow& r : rows) {
    EXPECT_EQ(r.status, RunStatus::ok);
    EXPECT_EQ(r.err_self_rms_m, r.err_core_rms_m);  // for core both references are one run
    EXPECT_TRUE(std::isfinite(r.drift_m));
  }
  // First order: e(dt) ~ C (dt - dt_ref), so e(2e-5) / e(1e-5) ~ (2e-5 - 5e-6) / (1e-5 - 5e-6) = 3.
  ASSERT_GT(rows[1].err_self_max_m, 0.0);
  const double ratio = rows[2].err_self_max_m / rows[1].err_self_max_m;
  EXPECT_GT(ratio, 2.5) << rows[1].err_self_max_m << " " << rows[2].err_self_max_m;
  EXPECT_LT(ratio, 3.5) << rows[1].err_self_max_m << " " << rows[2].err_self_max_m;
}

TEST(AccuracyStudy, ABadSampleTimeNamesTheParameter) {
  try {
    accuracy_study({"core"}, first_flight(), {-1e-5}, {}, nullptr);
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "dt_s");
  }
}

TEST(AccuracyStudy, ARaisedStopEndsItWithTheRowsSoFar) {
  const std::atomic<int> stop{15};
  const auto rows = accuracy_study({"core"}, first_flight(), {5e-6, 1e-5}, {}, &stop);
  EXPECT_TRUE(rows.empty());
}

}  // namespace
}  // namespace hopslope::bench

// The docs/definition.md §7 conformance suite against the Bullet adapter, with the tolerances it declares (bullet_tolerances.cpp).
// Bullet integrates semi-implicit Euler, so the integrator's analytic tolerances come from
// semi_implicit_euler_tolerances() (conformance_tolerances.hpp); before the first touchdown the
// adapter is bitwise identical to core with integrator=semi_implicit_euler. Measured
// values are in engines/bullet/ENGINE.md ("Conformance") and docs/results.md.
#include <string>
#include <utility>
#include <vector>

#include "conformance_gtest.hpp"
#include "hopslope/engine.hpp"

namespace hopslope::testing {
INSTANTIATE_TEST_SUITE_P(Bullet, Conformance, ::testing::Values(ConformanceCase{"bullet"}),
                         CaseName);

// Without the cap, Bullet bounds friction by mu times the speculative step's partial normal
// impulse for the whole step: the foot stops uphill of its landing point by an amount that
// grows with mu (ENGINE.md, "Landing"): dt·min(r|v_t|, (1 - r)(mu|v_n| - |v_t|)), r the share
// of the touchdown step still in flight (0.251 here), = 7.27e-8 m at mu = 0.6 and 6.22e-7 m at
// 0.8. Measured: 5.49e-7 m between the two, which the suite's landing check would fail on.
TEST(BulletLanding, WithoutTheArrivalFrictionCapTheLandingPointDependsOnMu) {
  const std::vector<std::pair<std::string, std::string>> plain = {{"bullet.arrival_friction_cap", "0"}};
  const FootLanding a = land_foot_on_slope("bullet", 0.6, plain);
  const FootLanding b = land_foot_on_slope("bullet", 0.8, plain);
  ASSERT_GE(a.touchdown_s, 0.0);
  ASSERT_GE(b.touchdown_s, 0.0);
  EXPECT_GT(b.rest_along_m - a.rest_along_m, 100.0 * find_engine("bullet")->conformance.landing_mu_shift_m)
      << "higher mu should stop the foot further uphill";
  EXPECT_LE(a.moved_after_touchdown_m, find_engine("bullet")->conformance.landing_stop_m) << "it still sticks once landed";
  RecordProperty("landing_mu_shift_without_cap_m", format_double(b.rest_along_m - a.rest_along_m));
}

}  // namespace hopslope::testing

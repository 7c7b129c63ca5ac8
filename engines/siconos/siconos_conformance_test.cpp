// The docs/definition.md §7 conformance suite against the Siconos adapter, with the
// tolerances it declares (siconos_tolerances.cpp). Siconos has no 3-D scene: the suite
// skips the checks in space by its declared capability.
//
// And the target Siconos is the idealised-contact reference for: its first stance on
// slope30 (no control) is core's, run with the same integrator (paper eq. 1 = Moreau-Jean
// theta 0.5): touchdown, liftoff, the shortest leg and the body's next apex within one
// sample and 1e-6 m.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "conformance_gtest.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope::testing {
INSTANTIATE_TEST_SUITE_P(Siconos, Conformance, ::testing::Values(ConformanceCase{"siconos"}), CaseName);

namespace {

// The first stance of a run and the body's apex after it, read from the contact flag.
struct FirstStance {
  long long touchdown = -1, liftoff = -1, shortest_at = -1, apex_at = -1;
  double shortest_leg_m = INFINITY, apex_z_m = -INFINITY;
  double touchdown_foot_x_m = 0.0;
};

FirstStance first_stance(Engine& e) {
  FirstStance f;
  for (long long n = 0; n < 400000; ++n) {
    const Observation o = e.observe();
    const bool stance = o.phase == ContactPhase::stance;
    if (f.touchdown < 0) {
      if (stance) {
        f.touchdown = n;
        f.touchdown_foot_x_m = o.state.foot_pos_m.x();
      }
    } else if (f.liftoff < 0) {
      const double leg = (o.state.body_pos_m - o.state.foot_pos_m).norm();
      if (leg < f.shortest_leg_m) {
        f.shortest_leg_m = leg;
        f.shortest_at = n;
      }
      if (!stance) f.liftoff = n;
    } else {
      if (o.state.body_vel_m_s.z() <= 0.0) {
        f.apex_at = n;
        f.apex_z_m = o.state.body_pos_m.z();
        return f;
      }
    }
    e.step({});
  }
  return f;
}

}  // namespace

TEST(SiconosFirstStance, MatchesCoreWithTheSameIntegrator) {
  const Scenario sc = load_scenario("slope30");
  const ModelPtr model = make_model(sc);
  const auto siconos = conformance_engines().create("siconos", model);
  const auto core = conformance_engines().create("core", model);  // paper_eq1, the default
  const FirstStance s = first_stance(*siconos);
  const FirstStance c = first_stance(*core);
  ASSERT_GT(c.touchdown, 60000);
  ASSERT_GT(c.apex_at, c.liftoff);
  ASSERT_GT(s.apex_at, s.liftoff);
  EXPECT_LE(std::llabs(s.touchdown - c.touchdown), 1);
  EXPECT_LE(std::llabs(s.liftoff - c.liftoff), 1);
  EXPECT_LE(std::llabs(s.shortest_at - c.shortest_at), 1);
  EXPECT_LE(std::llabs(s.apex_at - c.apex_at), 1);
  EXPECT_NEAR(s.touchdown_foot_x_m, c.touchdown_foot_x_m, 1e-6);
  EXPECT_NEAR(s.shortest_leg_m, c.shortest_leg_m, 1e-6);
  EXPECT_NEAR(s.apex_z_m, c.apex_z_m, 1e-6);
  std::printf("first stance, siconos vs core (samples): touchdown %lld/%lld liftoff %lld/%lld shortest %lld/%lld apex %lld/%lld\n"
              "  shortest leg %.12g/%.12g m (diff %.3g), apex z %.12g/%.12g m (diff %.3g)\n",
              s.touchdown, c.touchdown, s.liftoff, c.liftoff, s.shortest_at, c.shortest_at, s.apex_at, c.apex_at,
              s.shortest_leg_m, c.shortest_leg_m, s.shortest_leg_m - c.shortest_leg_m, s.apex_z_m, c.apex_z_m,
              s.apex_z_m - c.apex_z_m);
}

}  // namespace hopslope::testing

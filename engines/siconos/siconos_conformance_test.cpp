// The docs/definition.md §7 conformance suite against the Siconos adapter, with the
// tolerances it declares (siconos_tolerances.cpp), the checks in space on its 3-D scene
// included. The suite's save/restore checks run the planar scene; SiconosInSpace runs them
// on the 3-D one (its snapshot has 18 values, the planar one 12).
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
#include "hopslope/params.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/snapshot.hpp"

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

// slope30 in space: the fall line at a 30 deg heading and the lean at 45 deg, so that every
// coordinate of the 3-D scene moves.
Scenario slope30_in_space() {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "slope_heading_deg", "30");
  set_param(sc, "tilt_azimuth_deg", "45");
  return sc;
}

}  // namespace

TEST(SiconosInSpace, SaveRestoreRepeatsTheRun) {
  const Scenario sc = slope30_in_space();
  const auto e = conformance_engines().create("siconos", make_model(sc));
  for (int i = 0; i < 70000; ++i) e->step({});  // into the first stance
  ASSERT_EQ(e->observe().phase, ContactPhase::stance);
  const EngineSnapshot snap = e->save();
  const Actuation act{Vec3{0.01, 0.005, 0.0}};
  for (int i = 0; i < 5000; ++i) e->step(act);
  const Observation first = e->observe();
  e->restore(snap);
  EXPECT_EQ(e->observe().time_s, snap.time_s);
  for (int i = 0; i < 5000; ++i) e->step(act);
  const Observation second = e->observe();
  const double bound = conformance_engines().find("siconos")->conformance.restore_repeat_m;
  const double body = (first.state.body_pos_m - second.state.body_pos_m).norm();
  const double foot = (first.state.foot_pos_m - second.state.foot_pos_m).norm();
  EXPECT_LE(body, bound);
  EXPECT_LE(foot, bound);
  EXPECT_NE(first.state.foot_pos_m.y(), 0.0);  // the run did leave the x-z plane
  EXPECT_EQ(first.time_s, second.time_s);
  std::printf("in space, save/restore repeat: body %.3g m, foot %.3g m\n", body, foot);
}

TEST(SiconosInSpace, RestoreRefusesABadSnapshot) {
  const Scenario space = slope30_in_space();
  const Scenario plane = load_scenario("slope30");
  const auto e3 = conformance_engines().create("siconos", make_model(space));
  const auto e2 = conformance_engines().create("siconos", make_model(plane));
  for (int i = 0; i < 100; ++i) {
    e3->step({});
    e2->step({});
  }
  const EngineSnapshot good3 = e3->save(), good2 = e2->save();
  ASSERT_GT(good3.data.size(), good2.data.size());
  EngineSnapshot truncated = good3, padded = good3;
  truncated.data.pop_back();
  padded.data.push_back(0.0);
  EXPECT_THROW(e3->restore(truncated), SnapshotError);
  EXPECT_THROW(e3->restore(padded), SnapshotError);
  // A planar run's snapshot in space and the other way round.
  EXPECT_THROW(e3->restore(good2), SnapshotError);
  EXPECT_THROW(e2->restore(good3), SnapshotError);
  e3->restore(good3);
  e2->restore(good2);
  EXPECT_EQ(e3->observe().time_s, good3.time_s);
  EXPECT_EQ(e2->observe().time_s, good2.time_s);
}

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

// Friction that varies per touchdown (touchdown_friction.hpp, docs/realism.md): the draw
// itself, and that every engine really applies the drawn coefficient at each touchdown.
//
// The physical check uses a stick/slip threshold that holds in every engine: the hopper
// lands with its leg vertical and no control, so every force on the foot (its weight, the
// leg's spring and the impact) is vertical, and on a slope phi a vertical force has
// tangential/normal ratio tan phi: the foot sticks if mu >= tan phi and slides if not.
// Seeds are picked (the first that qualifies, from the draw function) so that touchdown
// 0's and 1's coefficients lie 0.1 or more on either side of tan phi.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hopslope/engine.hpp"
#include "hopslope/model.hpp"
#include "hopslope/params.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/touchdown_friction.hpp"

namespace hopslope {
namespace {

constexpr double kSlopeDeg = 30.0;
constexpr double kSigma = 0.25;

Scenario base() {
  Scenario sc;  // default: 30 deg, tilt 0 (vertical leg), drop 0.6 m, no control
  sc.ground.slope_deg = kSlopeDeg;
  sc.ground.mu_static = std::tan(kSlopeDeg * 3.14159265358979323846 / 180.0);
  sc.ground.mu_kinetic = 0.8 * sc.ground.mu_static;
  sc.initial.drop_height_m = 0.1;
  sc.sim.duration_s = 1.0;
  return sc;
}

TEST(TouchdownFriction, ZeroSigmaIsTheGroundsOwn) {
  const Scenario sc = base();
  for (long long k : {0LL, 1LL, 1000LL}) {
    const FrictionPair p = touchdown_friction(sc.ground, 7, k);
    EXPECT_EQ(p.mu_static, sc.ground.mu_static);
    EXPECT_EQ(p.mu_kinetic, sc.ground.mu_kinetic);
  }
  TouchdownFriction f(sc.ground, 7);
  EXPECT_FALSE(f.active());
  EXPECT_FALSE(f.after_sample(true, 0.0));
  EXPECT_FALSE(f.after_sample(false, 1.0));
}

TEST(TouchdownFriction, DrawHasTheRequestedSpreadAndKeepsTheRatio) {
  Scenario sc = base();
  sc.ground.mu_static = 1.0;  // far from 0: the clip at 0 is 4 sigma away
  sc.ground.mu_kinetic = 0.7;
  sc.ground.mu_sigma = 0.25;
  const int n = 100000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const FrictionPair p = touchdown_friction(sc.ground, 3, k);
    ASSERT_GE(p.mu_static, 0.0);
    ASSERT_NEAR(p.mu_kinetic, 0.7 * p.mu_static, 1e-12);
    sum += p.mu_static;
    sum2 += p.mu_static * p.mu_static;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 4 * 0.25 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.25, 0.01 * 0.25);
  // Another seed, other draws; the same seed, the same ones.
  EXPECT_NE(touchdown_friction(sc.ground, 3, 0).mu_static, touchdown_friction(sc.ground, 4, 0).mu_static);
  EXPECT_EQ(touchdown_friction(sc.ground, 3, 5).mu_static, touchdown_friction(sc.ground, 3, 5).mu_static);
}

TEST(TouchdownFriction, NewPairOnlyWhenAStanceEnds) {
  Scenario sc = base();
  sc.ground.mu_sigma = kSigma;
  TouchdownFriction f(sc.ground, 11);
  EXPECT_TRUE(f.active());
  EXPECT_EQ(f.current().mu_static, touchdown_friction(sc.ground, 11, 0).mu_static);
  EXPECT_FALSE(f.after_sample(false, 0.5));
  EXPECT_FALSE(f.after_sample(true, 0.0));   // touchdown: the pair is already in place
  EXPECT_FALSE(f.after_sample(true, 0.0));
  EXPECT_FALSE(f.after_sample(false, 1e-6));  // a flicker: still the same touchdown
  EXPECT_FALSE(f.after_sample(true, 0.0));
  EXPECT_FALSE(f.after_sample(false, kTouchdownClearance_m));
  EXPECT_TRUE(f.after_sample(false, 2 * kTouchdownClearance_m));  // clear: the next touchdown's
  EXPECT_EQ(f.touchdown(), 1);
  EXPECT_EQ(f.current().mu_static, touchdown_friction(sc.ground, 11, 1).mu_static);
  EXPECT_FALSE(f.after_sample(false, 1.0));
}

TEST(FrictionPatches, PatchDrawIsAFunctionOfSeedAndPatch) {
  Scenario sc = base();
  sc.ground.mu_static = 1.0;
  sc.ground.mu_kinetic = 0.7;
  sc.ground.mu_sigma = 0.25;
  sc.ground.mu_patch_m = 0.1;
  const int n = 100000;
  double sum = 0, sum2 = 0;
  int same_as_touchdown = 0;
  for (int j = -n / 2; j < n / 2; ++j) {  // negative patches too: their own counters
    const FrictionPair p = patch_friction(sc.ground, 3, j);
    ASSERT_NEAR(p.mu_kinetic, 0.7 * p.mu_static, 1e-12);
    sum += p.mu_static;
    sum2 += p.mu_static * p.mu_static;
    if (p.mu_static == touchdown_friction(sc.ground, 3, j).mu_static) ++same_as_touchdown;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 4 * 0.25 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.25, 0.01 * 0.25);
  EXPECT_EQ(same_as_touchdown, 0);  // a stream of its own, not the per-touchdown one
  EXPECT_NE(patch_friction(sc.ground, 3, -1).mu_static, patch_friction(sc.ground, 3, 1).mu_static);
  EXPECT_EQ(patch_index(0.25, 0.1, 7), 2);
  EXPECT_EQ(patch_index(-0.05, 0.1, 7), -1);
  EXPECT_EQ(patch_index(std::nan(""), 0.1, 7), 7);
}

TEST(FrictionPatches, PairFollowsTheFootsPatchNotTheTouchdowns) {
  Scenario sc = base();
  sc.ground.mu_sigma = kSigma;
  sc.ground.mu_patch_m = 0.1;
  TouchdownFriction f(sc.ground, 11, 0.25);
  ASSERT_TRUE(f.patches());
  EXPECT_EQ(f.patch(), 2);
  EXPECT_EQ(f.current().mu_static, patch_friction(sc.ground, 11, 2).mu_static);
  EXPECT_FALSE(f.after_sample(false, 0.5, 0.21));  // the same patch: nothing to put in
  EXPECT_FALSE(f.after_sample(true, 0.0, 0.2));
  EXPECT_TRUE(f.after_sample(true, 0.0, 0.1999));  // slid across the border in stance
  EXPECT_EQ(f.patch(), 1);
  EXPECT_EQ(f.current().mu_static, patch_friction(sc.ground, 11, 1).mu_static);
  EXPECT_FALSE(f.after_sample(false, 1.0, 0.15));  // a stance ended: the patch stays
  EXPECT_EQ(f.touchdown(), 1);
  EXPECT_EQ(f.current().mu_static, patch_friction(sc.ground, 11, 1).mu_static);
  // mu_patch_m without a spread changes nothing.
  sc.ground.mu_sigma = 0.0;
  TouchdownFriction off(sc.ground, 11, 0.25);
  EXPECT_FALSE(off.active());
  EXPECT_FALSE(off.after_sample(true, 0.0, 0.05));
}

// The first seed whose touchdown-0 and touchdown-1 draws satisfy `want`.
template <class Want>
std::uint64_t find_seed(const GroundDef& g, Want want) {
  for (std::uint64_t s = 0; s < 10000; ++s)
    if (want(touchdown_friction(g, s, 0).mu_static, touchdown_friction(g, s, 1).mu_static)) return s;
  ADD_FAILURE() << "no seed qualifies";
  return 0;
}

// The foot's displacement along the slope over each of the first `stances` stances, a
// stance counted as the friction draw counts it: from a contact until the foot is
// kTouchdownClearance_m clear (so a contact that flickers while sliding is one stance).
std::vector<double> stance_slides(Engine& e, const Model& m, int stances) {
  std::vector<double> out;
  const Slope& sl = m.slope();
  bool in = false;
  double s0 = 0, last = 0;
  for (long long n = 0; n < m.samples() && static_cast<int>(out.size()) < stances; ++n) {
    e.step(Actuation{});
    const Observation o = e.observe();
    const double s = sl.tangent.dot(o.state.foot_pos_m);
    const bool st = o.phase == ContactPhase::stance;
    if (st && !in) s0 = s;
    if (st) {
      in = true;
      last = s;
    } else if (in && sl.clearance(o.state.foot_pos_m, m.hopper().foot_radius_m) > kTouchdownClearance_m) {
      out.push_back(last - s0);  // to the stance's last contact sample
      in = false;
    }
  }
  return out;
}

class PerEngine : public ::testing::TestWithParam<std::string> {};

// Until the first stance ends, a run with mu_sigma > 0 is the run with a uniform friction
// equal to touchdown 0's draw, bit for bit: the engine starts with the drawn coefficient.
TEST_P(PerEngine, FirstStanceUsesTouchdownZerosDraw) {
  Scenario a = base();
  a.ground.mu_sigma = kSigma;
  a.sensing.seed = 5;
  const FrictionPair p0 = touchdown_friction(a.ground, 5, 0);
  Scenario b = base();
  b.ground.mu_static = p0.mu_static;
  b.ground.mu_kinetic = p0.mu_kinetic;
  const ModelPtr ma = make_model(a), mb = make_model(b);
  auto ea = create_engine(GetParam(), ma), eb = create_engine(GetParam(), mb);
  TouchdownFriction probe(a.ground, 5);  // says when touchdown 0 has ended
  bool ended = false;
  long long n = 0;
  for (; n < ma->samples() && !ended; ++n) {
    ea->step(Actuation{});
    eb->step(Actuation{});
    const Observation oa = ea->observe(), ob = eb->observe();
    ASSERT_EQ(x_of(oa.state.foot_pos_m), x_of(ob.state.foot_pos_m)) << "sample " << n;
    ASSERT_EQ(z_of(oa.state.body_pos_m), z_of(ob.state.body_pos_m)) << "sample " << n;
    ASSERT_EQ(oa.phase, ob.phase) << "sample " << n;
    ended = probe.after_sample(oa.phase == ContactPhase::stance,
                               ma->slope().clearance(oa.state.foot_pos_m, ma->hopper().foot_radius_m));
  }
  EXPECT_TRUE(ended) << "no stance ended within the run";
}

// Stick/slip at tan phi, touchdown by touchdown: the coefficient changes when a stance ends.
TEST_P(PerEngine, EachTouchdownSticksOrSlidesByItsOwnDraw) {
  Scenario sc = base();
  sc.ground.mu_sigma = kSigma;
  const double th = sc.ground.mu_static;  // tan phi
  const double margin = 0.1;
  struct Case {
    const char* what;
    std::uint64_t seed;
    bool slide0, slide1;
  };
  const std::vector<Case> cases{
      {"stick, stick", find_seed(sc.ground, [&](double m0, double m1) { return m0 > th + margin && m1 > th + margin; }), false, false},
      {"stick, slide", find_seed(sc.ground, [&](double m0, double m1) { return m0 > th + margin && m1 < th - margin; }), false, true},
      {"slide", find_seed(sc.ground, [&](double m0, double) { return m0 < th - margin; }), true, false},
  };
  for (const Case& c : cases) {
    Scenario s = sc;
    s.sensing.seed = static_cast<double>(c.seed);
    const ModelPtr m = make_model(s);
    auto e = create_engine(GetParam(), m);
    const int want = c.slide0 ? 1 : 2;  // after a slide the leg tilts: the threshold no longer holds
    const std::vector<double> d = stance_slides(*e, *m, want);
    ASSERT_EQ(static_cast<int>(d.size()), want) << c.what << ": fewer stances than expected";
    const bool slides[2] = {c.slide0, c.slide1};
    for (int k = 0; k < want; ++k) {
      if (slides[k]) EXPECT_LT(d[static_cast<std::size_t>(k)], -1e-3) << c.what << ", stance " << k << " (seed " << c.seed << ")";
      else EXPECT_LT(std::abs(d[static_cast<std::size_t>(k)]), 1e-4) << c.what << ", stance " << k << " (seed " << c.seed << ")";
    }
  }
}

// A snapshot taken after a few touchdowns restores the friction sequence too.
TEST_P(PerEngine, SnapshotKeepsTheTouchdownCount) {
  Scenario sc = base();
  sc.ground.mu_sigma = kSigma;
  sc.ground.mu_static = 0.9;
  sc.ground.mu_kinetic = 0.7;
  sc.sensing.seed = 2;
  const ModelPtr m = make_model(sc);
  auto a = create_engine(GetParam(), m);
  const long long half = m->samples() / 2;
  for (long long n = 0; n < half; ++n) a->step(Actuation{});
  const EngineSnapshot snap = a->save();
  auto b = create_engine(GetParam(), m);
  b->restore(snap);
  for (long long n = half; n < m->samples(); ++n) {
    a->step(Actuation{});
    b->step(Actuation{});
  }
  const Observation oa = a->observe(), ob = b->observe();
  // Bit for bit, or within the restore repeat the engine declares (0 for all but Siconos,
  // whose restarted clock rounds its step otherwise: engines/siconos/ENGINE.md).
  const double tol = find_engine(GetParam())->conformance.restore_repeat_m;
  EXPECT_NEAR(x_of(oa.state.foot_pos_m), x_of(ob.state.foot_pos_m), tol);
  EXPECT_NEAR(z_of(oa.state.body_pos_m), z_of(ob.state.body_pos_m), tol);
}

// Friction patches, per engine. The foot's along-slope coordinate at its first touchdown
// (falling vertically from foot_x) is s = x / cos phi + r tan phi; this puts it mid-patch j.
double foot_x_mid_patch(const Scenario& sc, long long j) {
  const double phi = sc.ground.slope_deg * 3.14159265358979323846 / 180.0;
  return std::cos(phi) * ((static_cast<double>(j) + 0.5) * sc.ground.mu_patch_m - sc.hopper.foot_radius_m * std::tan(phi));
}

// One patch for the whole run (a huge mu_patch_m): the run is, bit for bit, the run with a
// uniform friction equal to that patch's draw, through every stance of 0.4 s.
TEST_P(PerEngine, OnePatchIsUniformFrictionAtItsDraw) {
  Scenario a = base();
  a.ground.mu_sigma = kSigma;
  a.ground.mu_patch_m = 1000.0;
  a.initial.foot_x_m = foot_x_mid_patch(a, 0);  // 500 m from either border
  a.sim.duration_s = 0.4;
  a.sensing.seed = 5;
  const FrictionPair p0 = patch_friction(a.ground, 5, 0);
  ASSERT_NE(p0.mu_static, a.ground.mu_static);
  Scenario b = a;
  b.ground.mu_sigma = 0.0;
  b.ground.mu_static = p0.mu_static;
  b.ground.mu_kinetic = p0.mu_kinetic;
  const ModelPtr ma = make_model(a), mb = make_model(b);
  auto ea = create_engine(GetParam(), ma), eb = create_engine(GetParam(), mb);
  int stances = 0;
  bool was = false;
  for (long long n = 0; n < ma->samples(); ++n) {
    ea->step(Actuation{});
    eb->step(Actuation{});
    const Observation oa = ea->observe(), ob = eb->observe();
    ASSERT_EQ(x_of(oa.state.foot_pos_m), x_of(ob.state.foot_pos_m)) << "sample " << n;
    ASSERT_EQ(z_of(oa.state.body_pos_m), z_of(ob.state.body_pos_m)) << "sample " << n;
    ASSERT_EQ(oa.phase, ob.phase) << "sample " << n;
    const bool st = oa.phase == ContactPhase::stance;
    if (st && !was) ++stances;
    was = st;
  }
  EXPECT_GE(stances, 1);
}

// Two touchdowns on two patches hop on their patches' own coefficients: with one seed,
// a foot that lands mid-patch ja (a draw >= tan phi + 0.1) sticks and one that lands
// mid-patch jb (a draw <= tan phi - 0.1) slides. The patches are 2 cm long, so the foot
// crosses two borders on its way down (its along-slope coordinate falls by
// (drop - r / cos phi) sin phi = 4.7 cm), and the patch it starts over is picked with a
// draw on the other side of tan phi: an engine that kept the start's coefficient, or a
// lookup that ignored where the foot is, fails one of the two.
TEST_P(PerEngine, EachPatchSticksOrSlidesByItsOwnDraw) {
  Scenario sc = base();
  sc.ground.mu_sigma = kSigma;
  sc.ground.mu_patch_m = 0.02;
  sc.sim.duration_s = 0.3;
  const double th = sc.ground.mu_static;  // tan phi
  const auto start_patch = [&](long long j) {
    Scenario s = sc;
    s.initial.foot_x_m = foot_x_mid_patch(s, j);
    return patch_index(make_model(s)->slope().tangent.dot(make_model(s)->start().foot_pos_m), s.ground.mu_patch_m, 0);
  };
  const auto sticks = [&](std::uint64_t seed, long long j) { return patch_friction(sc.ground, seed, j).mu_static > th + 0.1; };
  const auto slides = [&](std::uint64_t seed, long long j) { return patch_friction(sc.ground, seed, j).mu_static < th - 0.1; };
  std::uint64_t seed = 0;
  long long ja = -1, jb = -1;
  for (; seed < 1000; ++seed) {
    ja = jb = -1;
    for (long long j = 2; j < 40; ++j) {
      if (start_patch(j) == j) continue;
      if (ja < 0 && sticks(seed, j) && slides(seed, start_patch(j))) ja = j;
      if (jb < 0 && slides(seed, j) && sticks(seed, start_patch(j))) jb = j;
    }
    if (ja >= 0 && jb >= 0) break;
  }
  ASSERT_TRUE(ja >= 0 && jb >= 0) << "no seed qualifies";
  sc.sensing.seed = static_cast<double>(seed);
  for (const auto& [j, slide] : {std::pair{ja, false}, std::pair{jb, true}}) {
    Scenario s = sc;
    s.initial.foot_x_m = foot_x_mid_patch(s, j);
    const ModelPtr m = make_model(s);
    auto e = create_engine(GetParam(), m);
    const std::vector<double> d = stance_slides(*e, *m, 1);
    ASSERT_EQ(d.size(), 1u) << "patch " << j << ": no stance ended (seed " << seed << ")";
    if (slide) EXPECT_LT(d[0], -1e-3) << "patch " << j << " (seed " << seed << ")";
    else EXPECT_LT(std::abs(d[0]), 1e-4) << "patch " << j << " (seed " << seed << ")";
  }
}

// Seeded and deterministic: the same scenario twice is the same run bit for bit, a snapshot
// mid-run continues it, and another seed (other patch draws) gives another run.
TEST_P(PerEngine, PatchRunsAreSeededAndRestorable) {
  Scenario sc = base();
  sc.ground.mu_sigma = kSigma;
  sc.ground.mu_patch_m = 0.002;  // the foot slides across several patches
  sc.ground.mu_static = 0.5;     // below tan 30: it slides
  sc.ground.mu_kinetic = 0.4;
  sc.sim.duration_s = 0.3;
  sc.sensing.seed = 4;
  const ModelPtr m = make_model(sc);
  auto a = create_engine(GetParam(), m), b = create_engine(GetParam(), m);
  const long long half = m->samples() * 2 / 3;  // in the slide
  for (long long n = 0; n < half; ++n) {
    a->step(Actuation{});
    b->step(Actuation{});
  }
  const EngineSnapshot snap = a->save();
  auto c = create_engine(GetParam(), m);
  c->restore(snap);
  for (long long n = half; n < m->samples(); ++n) {
    a->step(Actuation{});
    b->step(Actuation{});
    c->step(Actuation{});
  }
  const Observation oa = a->observe(), ob = b->observe(), oc = c->observe();
  EXPECT_EQ(x_of(oa.state.foot_pos_m), x_of(ob.state.foot_pos_m));
  // The restored run: bit for bit, or within the engine's declared restore repeat (above).
  const double tol = find_engine(GetParam())->conformance.restore_repeat_m;
  EXPECT_NEAR(x_of(oa.state.foot_pos_m), x_of(oc.state.foot_pos_m), tol);
  EXPECT_NEAR(z_of(oa.state.body_pos_m), z_of(oc.state.body_pos_m), tol);
  Scenario other = sc;
  other.sensing.seed = 5;
  const ModelPtr mo = make_model(other);
  auto o = create_engine(GetParam(), mo);
  for (long long n = 0; n < mo->samples(); ++n) o->step(Actuation{});
  EXPECT_NE(x_of(o->observe().state.foot_pos_m), x_of(oa.state.foot_pos_m));
}

std::vector<std::string> engine_names() {
  std::vector<std::string> v;
  // Not simbody: it refuses mu_sigma > 0 (its friction is fixed in its contact materials).
  for (const EngineInfo& e : engine_registry())
    if (std::string_view(e.name) != "simbody") v.emplace_back(e.name);
  return v;
}

INSTANTIATE_TEST_SUITE_P(Engines, PerEngine, ::testing::ValuesIn(engine_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace hopslope

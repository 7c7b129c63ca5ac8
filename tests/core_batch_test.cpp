// The fast core paths (core_run, CoreBatch on every ISA this CPU has, 1 and 2 threads)
// give bitwise the same trajectories as core_step() on slope30. A correctness test,
// not a timing test: nothing here depends on the machine's speed.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

#include "hopslope/compensator.hpp"
#include "hopslope/core_batch.hpp"
#include "hopslope/core_model.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Every field of the state, compared as bits; returns "" when equal.
std::string diff(const CoreState& a, const CoreState& b) {
  const double av[] = {a.s.body_pos_m.x, a.s.body_pos_m.z, a.s.body_vel_m_s.x, a.s.body_vel_m_s.z,
                       a.s.foot_pos_m.x, a.s.foot_pos_m.z, a.s.foot_vel_m_s.x, a.s.foot_vel_m_s.z,
                       a.normal_force_N, a.time_s};
  const double bv[] = {b.s.body_pos_m.x, b.s.body_pos_m.z, b.s.body_vel_m_s.x, b.s.body_vel_m_s.z,
                       b.s.foot_pos_m.x, b.s.foot_pos_m.z, b.s.foot_vel_m_s.x, b.s.foot_vel_m_s.z,
                       b.normal_force_N, b.time_s};
  const char* names[] = {"body x", "body z", "body vx", "body vz", "foot x", "foot z",
                         "foot vx", "foot vz", "normal force", "time"};
  for (int i = 0; i < 10; ++i)
    if (bits(av[i]) != bits(bv[i]))
      return std::string(names[i]) + ": " + std::to_string(av[i]) + " vs " + std::to_string(bv[i]);
  if (a.phase != b.phase) return "phase";
  if (a.sample != b.sample) return "sample";
  if (a.touchdown != b.touchdown) return "touchdown flag";
  if (a.sliding != b.sliding) return "sliding flag";
  return "";
}

struct Coverage {
  long long touchdowns = 0, sticks = 0, slides = 0, liftoffs = 0;
};

Scenario slope30_with(double tilt_deg, double drop_m, Integrator integ) {
  Scenario sc = load_scenario("slope30");
  sc.initial.tilt_deg = tilt_deg;
  sc.initial.drop_height_m = drop_m;
  sc.sim.integrator = integ;
  validate(sc);
  return sc;
}

// Reference: core_step() one sample at a time; the state after every `chunk` samples.
std::vector<CoreState> reference(const CoreModel& m, CoreState st, long long steps, long long chunk, Coverage* cov) {
  std::vector<CoreState> out;
  for (long long n = 1; n <= steps; ++n) {
    const ContactPhase before = st.phase;
    core_step(m, st, Actuation{});
    if (cov != nullptr) {
      cov->touchdowns += st.touchdown;
      cov->slides += st.sliding;
      cov->sticks += st.phase == ContactPhase::stance && !st.touchdown && !st.sliding;
      cov->liftoffs += before == ContactPhase::stance && st.phase == ContactPhase::flight;
    }
    if (n % chunk == 0) out.push_back(st);
  }
  return out;
}

TEST(CoreBatch, CoreRunIsBitwiseCoreStep) {
  for (Integrator integ : {Integrator::paper_eq1, Integrator::semi_implicit_euler}) {
    for (double tilt : {0.0, 0.006, 1.0, 5.0}) {
      const Scenario sc = slope30_with(tilt, 0.60, integ);
      const CoreModel m = make_core_model(sc);
      const long long steps = std::llround(sc.sim.duration_s / sc.sim.dt_s);
      Coverage cov;
      const std::vector<CoreState> ref = reference(m, make_core_state(m, sc), steps, 1000, &cov);
      // Uneven chunks: 1, 999, then 1000 at a time, so chunk edges fall everywhere.
      CoreState st = make_core_state(m, sc);
      core_run(m, st, Actuation{}, 1);
      core_run(m, st, Actuation{}, 999);
      for (std::size_t i = 0; i < ref.size(); ++i) {
        if (i > 0) core_run(m, st, Actuation{}, 1000);
        const std::string d = diff(st, ref[i]);
        ASSERT_EQ(d, "") << "tilt " << tilt << " integrator " << to_string(integ) << " sample " << st.sample;
      }
      if (tilt == 5.0 && integ == Integrator::paper_eq1) {
        // The runs must have gone through every contact branch.
        EXPECT_GT(cov.touchdowns, 0);
        EXPECT_GT(cov.sticks, 0);
        EXPECT_GT(cov.slides, 0);
        EXPECT_GT(cov.liftoffs, 0);
      }
    }
  }
}

TEST(CoreBatch, BatchIsBitwiseSingleRuns) {
  constexpr std::size_t kLanes = 37;  // not a multiple of any vector width: padding is exercised
  constexpr long long kChunk = 20000;
  constexpr long long kSteps = 300000;  // 1.5 s: touchdowns, stance, slides and liftoffs in every lane set
  for (Integrator integ : {Integrator::paper_eq1, Integrator::semi_implicit_euler}) {
    const Scenario base = slope30_with(0.0, 0.60, integ);
    const CoreModel m = make_core_model(base);
    const long long steps = kSteps;
    std::vector<CoreState> start;
    std::vector<std::vector<CoreState>> ref;
    Coverage cov;
    for (std::size_t i = 0; i < kLanes; ++i) {
      const Scenario sc = slope30_with(0.25 * static_cast<double>(i) - 2.0, 0.3 + 0.01 * static_cast<double>(i), integ);
      start.push_back(make_core_state(m, sc));
      ref.push_back(reference(m, start.back(), steps, kChunk, &cov));
    }
    EXPECT_GT(cov.touchdowns, 0);
    EXPECT_GT(cov.sticks, 0);
    EXPECT_GT(cov.slides, 0);
    EXPECT_GT(cov.liftoffs, 0);
    for (SimdIsa isa : {SimdIsa::scalar, SimdIsa::sse2, SimdIsa::avx2, SimdIsa::avx512}) {
      if (!simd_isa_supported(isa)) {
        std::printf("[   NOTE   ] %s not supported by this CPU: not tested\n", to_string(isa));
        continue;
      }
      for (int threads : {1, 2}) {
        CoreBatch batch(m, kLanes);
        for (std::size_t i = 0; i < kLanes; ++i) batch.set_state(i, start[i]);
        for (std::size_t c = 0; c < ref[0].size(); ++c) {
          batch.run(kChunk, threads, isa);
          for (std::size_t i = 0; i < kLanes; ++i) {
            const std::string d = diff(batch.state(i), ref[i][c]);
            ASSERT_EQ(d, "") << to_string(isa) << ", " << threads << " threads, " << to_string(integ) << ", lane "
                             << i << ", sample " << batch.state(i).sample;
          }
        }
      }
    }
  }
}

TEST(CoreBatch, BatchWithCompensatorIsBitwiseSingleRuns) {
  // Per-lane actuation from the compensator (control both), changed every sample.
  constexpr std::size_t kLanes = 11;
  constexpr long long kSteps = 120000;  // 0.6 s: the first touchdown, stance and takeoff
  Scenario base = slope30_with(0.006, 0.60, Integrator::paper_eq1);
  base.control.mode = ControlMode::both;
  const CoreModel m = make_core_model(base);
  std::vector<Scenario> scs;
  for (std::size_t i = 0; i < kLanes; ++i) {
    Scenario sc = base;
    sc.initial.tilt_deg = 0.5 * static_cast<double>(i);
    sc.initial.drop_height_m = 0.2 + 0.02 * static_cast<double>(i);
    scs.push_back(sc);
  }
  for (SimdIsa isa : {SimdIsa::scalar, SimdIsa::best}) {
    CoreBatch batch(m, kLanes);
    std::vector<CoreState> single;
    std::vector<Compensator> comp_single, comp_batch;
    for (const Scenario& sc : scs) {
      single.push_back(make_core_state(m, sc));
      batch.set_state(single.size() - 1, single.back());
      comp_single.emplace_back(sc);
      comp_batch.emplace_back(sc);
    }
    long long stance_samples = 0;
    for (long long n = 0; n < kSteps; ++n) {
      for (std::size_t i = 0; i < kLanes; ++i) {
        const CoreState& s = single[i];
        core_step(m, single[i], comp_single[i].update({s.time_s, s.s, s.phase, m.slope.phi_rad}));
        const CoreState b = batch.state(i);
        batch.set_actuation(i, comp_batch[i].update({b.time_s, b.s, b.phase, m.slope.phi_rad}));
        stance_samples += single[i].phase == ContactPhase::stance;
      }
      batch.run(1, 1, isa);
      if (n % 1000 == 999) {
        for (std::size_t i = 0; i < kLanes; ++i) {
          ASSERT_EQ(diff(batch.state(i), single[i]), "") << to_string(isa) << ", lane " << i << ", sample " << n + 1;
        }
      }
    }
    EXPECT_GT(stance_samples, 0);
  }
}

}  // namespace
}  // namespace hopslope

// Every core path (core_step, core_run, CoreBatch on every ISA this CPU has, each forced
// in turn as a test of its own, 1 and 2 threads) gives bitwise the same trajectories on
// slope30 as an independent reference: the model's rules written out branch by branch
// below (reference_step). core_step, core_run and CoreBatch share one kernel
// (core/src/core_kernel.hpp), so comparing them only with each other would prove little.
// A correctness test, not a timing test: nothing here depends on the machine's speed.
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
#include "every_isa.hpp"
#include "core_helpers.hpp"

namespace hopslope {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Every field of the state, compared as bits; returns "" when equal.
std::string diff(const CoreState& a, const CoreState& b) {
  const double av[] = {x_of(a.s.body_pos_m), z_of(a.s.body_pos_m), x_of(a.s.body_vel_m_s), z_of(a.s.body_vel_m_s),
                       x_of(a.s.foot_pos_m), z_of(a.s.foot_pos_m), x_of(a.s.foot_vel_m_s), z_of(a.s.foot_vel_m_s),
                       a.normal_force_N, a.time_s};
  const double bv[] = {x_of(b.s.body_pos_m), z_of(b.s.body_pos_m), x_of(b.s.body_vel_m_s), z_of(b.s.body_vel_m_s),
                       x_of(b.s.foot_pos_m), z_of(b.s.foot_pos_m), x_of(b.s.foot_vel_m_s), z_of(b.s.foot_vel_m_s),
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

// ---- TEST-ONLY reference implementation. ----
// One sample of the core model written straightforwardly: vector arithmetic (Vec3, y = 0), one branch
// per contact rule, nothing shared with core/src/core_kernel.hpp except internal_forces()
// (hopper.hpp, the spring of every engine). It must do the kernel's IEEE operations in
// the same order, since the tests compare bits: a deliberate change to the physics is
// made in the kernel and here.
double ref_sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

void reference_step(const CoreModel& m, CoreState& st, const Actuation& act) {
  const HopperDef& h = m.hopper;
  const Slope& sl = m.slope;
  const double dt = m.dt_s;
  const Vec3 gravity{0.0, 0.0, -m.gravity_m_s2};
  HopperState& s = st.s;

  // Stage 1 — forces: gravity, spring (eqs. 2–3), actuator pair.
  const InternalForces f = internal_forces(h, s, act);
  const Vec3 body_a = gravity + f.on_body_N / h.body_mass_kg;
  const Vec3 foot_force = h.foot_mass_kg * gravity + f.on_foot_N;  // F, without the ground
  const Vec3 vf = s.foot_vel_m_s;

  // Stage 2 — contact.
  Vec3 foot_a = Vec3::Zero();
  bool stops = false;
  st.touchdown = false;
  st.sliding = false;
  st.normal_force_N = 0.0;
  if (st.phase == ContactPhase::flight) {
    if (sl.clearance(s.foot_pos_m, h.foot_radius_m) <= 0.0 && sl.normal.dot(vf) < 0.0) {
      // Touchdown, eq. (4): a_f = −v_f/Δt.
      stops = true;
      st.phase = ContactPhase::stance;
      st.touchdown = true;
      st.normal_force_N = -sl.normal.dot(foot_force) - h.foot_mass_kg * sl.normal.dot(vf) / dt;
    } else {
      foot_a = foot_force / h.foot_mass_kg;
    }
  } else {
    const double normal = -sl.normal.dot(foot_force);
    if (normal <= 0.0) {
      // Liftoff: the ground cannot pull.
      foot_a = foot_force / h.foot_mass_kg;
      st.phase = ContactPhase::flight;
    } else {
      st.normal_force_N = normal;
      const double ft = sl.tangent.dot(foot_force);
      const double vt = sl.tangent.dot(vf);
      if (vt == 0.0 && std::abs(ft) <= m.mu_static * normal) {
        stops = true;  // sticks
      } else {
        st.sliding = true;
        const double dir = vt != 0.0 ? ref_sign(vt) : ref_sign(ft);
        const double at = (ft - m.mu_kinetic * normal * dir) / h.foot_mass_kg;
        if (vt != 0.0 && ref_sign(vt + at * dt) != ref_sign(vt)) stops = true;  // slip would reverse
        else foot_a = at * sl.tangent;
      }
    }
  }

  // Stage 3 — integration.
  if (m.integrator == Integrator::paper_eq1) {
    s.body_pos_m += dt * s.body_vel_m_s + (0.5 * dt * dt) * body_a;
    s.body_vel_m_s += dt * body_a;
    if (stops) {
      s.foot_pos_m += (0.5 * dt) * s.foot_vel_m_s;  // eq. (1) with a = −v/Δt
      s.foot_vel_m_s = Vec3::Zero();
    } else {
      s.foot_pos_m += dt * s.foot_vel_m_s + (0.5 * dt * dt) * foot_a;
      s.foot_vel_m_s += dt * foot_a;
    }
  } else {
    s.body_vel_m_s += dt * body_a;
    s.body_pos_m += dt * s.body_vel_m_s;
    if (stops) {
      s.foot_vel_m_s = Vec3::Zero();
    } else {
      s.foot_vel_m_s += dt * foot_a;
      s.foot_pos_m += dt * s.foot_vel_m_s;
    }
  }
  ++st.sample;
  st.time_s = static_cast<double>(st.sample) * dt;
}

struct Coverage {
  long long touchdowns = 0, sticks = 0, slides = 0, liftoffs = 0;
  // Counts what the sample from phase `before` to state `st` exercised.
  void add(ContactPhase before, const CoreState& st) {
    touchdowns += st.touchdown;
    slides += st.sliding;
    sticks += st.phase == ContactPhase::stance && !st.touchdown && !st.sliding;
    liftoffs += before == ContactPhase::stance && st.phase == ContactPhase::flight;
  }
};

Scenario slope30_with(double tilt_deg, double drop_m, Integrator integ) {
  Scenario sc = load_scenario("slope30");
  sc.initial.tilt_deg = tilt_deg;
  sc.initial.drop_height_m = drop_m;
  sc.sim.integrator = integ;
  validate(sc);
  return sc;
}

// The reference one sample at a time; the state after every `chunk` samples.
std::vector<CoreState> reference(const CoreModel& m, CoreState st, long long steps, long long chunk, Coverage* cov) {
  std::vector<CoreState> out;
  for (long long n = 1; n <= steps; ++n) {
    const ContactPhase before = st.phase;
    reference_step(m, st, Actuation{});
    if (cov != nullptr) cov->add(before, st);
    if (n % chunk == 0) out.push_back(st);
  }
  return out;
}

TEST(CoreBatch, CoreStepIsBitwiseReference) {
  for (Integrator integ : {Integrator::paper_eq1, Integrator::semi_implicit_euler}) {
    for (double tilt : {0.0, 0.006, 1.0, 5.0}) {
      const Scenario sc = slope30_with(tilt, 0.60, integ);
      const CoreModel m = make_core_model(sc);
      const long long steps = std::llround(sc.sim.duration_s / sc.sim.dt_s);
      Coverage cov;
      CoreState a = make_core_state(m, sc), b = a;
      for (long long n = 1; n <= steps; ++n) {
        const ContactPhase before = b.phase;
        core_step(m, a, Actuation{});
        reference_step(m, b, Actuation{});
        cov.add(before, b);
        const std::string d = diff(a, b);
        ASSERT_EQ(d, "") << "tilt " << tilt << " integrator " << to_string(integ) << " sample " << n;
      }
      if (tilt == 5.0) {
        EXPECT_GT(cov.touchdowns, 0);
        EXPECT_GT(cov.sticks, 0);
        EXPECT_GT(cov.slides, 0);
        EXPECT_GT(cov.liftoffs, 0);
      }
    }
  }
}

TEST(CoreBatch, ReferenceCatchesAChangedBranch) {
  // The comparison can fail: a reference whose kinetic friction is off by one ulp departs
  // from core_step() within the slide of the first landing.
  Scenario sc = slope30_with(5.0, 0.60, Integrator::paper_eq1);
  CoreModel m = make_core_model(sc);
  CoreModel off = m;
  off.mu_kinetic = std::nextafter(m.mu_kinetic, 1.0);
  CoreState a = make_core_state(m, sc), b = a;
  bool differed = false;
  const long long steps = std::llround(sc.sim.duration_s / sc.sim.dt_s);
  for (long long n = 0; n < steps && !differed; ++n) {
    core_step(m, a, Actuation{});
    reference_step(off, b, Actuation{});
    differed = diff(a, b) != "";
  }
  EXPECT_TRUE(differed);
}

TEST(CoreBatch, CoreRunIsBitwiseReference) {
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

// The batch case: kLanes hoppers of slope30 at different tilts and drops.
constexpr std::size_t kLanes = 37;  // not a multiple of any vector width: padding is exercised
constexpr long long kChunk = 20000;
constexpr long long kSteps = 300000;  // 1.5 s: touchdowns, stance, slides and liftoffs in every lane set

struct BatchCase {
  CoreModel m;
  std::vector<CoreState> start;
};

BatchCase batch_case(Integrator integ) {
  BatchCase c{make_core_model(slope30_with(0.0, 0.60, integ)), {}};
  for (std::size_t i = 0; i < kLanes; ++i) {
    const Scenario sc = slope30_with(0.25 * static_cast<double>(i) - 2.0, 0.3 + 0.01 * static_cast<double>(i), integ);
    c.start.push_back(make_core_state(c.m, sc));
  }
  return c;
}

// Lane i's state after every kChunk samples, by core_run().
std::vector<CoreState> core_run_chunks(const CoreModel& m, CoreState st) {
  std::vector<CoreState> out;
  for (long long n = kChunk; n <= kSteps; n += kChunk) {
    core_run(m, st, Actuation{}, kChunk);
    out.push_back(st);
  }
  return out;
}

// The batch's lanes one at a time: core_run() against the reference. With the next test
// (every ISA's batch against core_run() on the same lanes) every batch lane equals the
// reference; the reference is computed once, not once per instruction set.
TEST(CoreBatch, CoreRunOfTheBatchLanesIsBitwiseReference) {
  for (Integrator integ : {Integrator::paper_eq1, Integrator::semi_implicit_euler}) {
    const BatchCase bc = batch_case(integ);
    Coverage cov;
    for (std::size_t i = 0; i < kLanes; ++i) {
      const std::vector<CoreState> ref = reference(bc.m, bc.start[i], kSteps, kChunk, &cov);
      const std::vector<CoreState> run = core_run_chunks(bc.m, bc.start[i]);
      ASSERT_EQ(ref.size(), run.size());
      for (std::size_t c = 0; c < ref.size(); ++c)
        ASSERT_EQ(diff(run[c], ref[c]), "") << to_string(integ) << ", lane " << i << ", sample " << ref[c].sample;
    }
    EXPECT_GT(cov.touchdowns, 0);
    EXPECT_GT(cov.sticks, 0);
    EXPECT_GT(cov.slides, 0);
    EXPECT_GT(cov.liftoffs, 0);
  }
}

// Every instruction set, each forced in turn (every_isa.hpp: one test per ISA, skipped
// with the reason where this run cannot use it).
class CoreBatchOnEveryIsa : public EveryIsa {};

TEST_P(CoreBatchOnEveryIsa, BatchIsBitwiseSingleRuns) {
  const SimdIsa isa = GetParam();
  for (Integrator integ : {Integrator::paper_eq1, Integrator::semi_implicit_euler}) {
    const BatchCase bc = batch_case(integ);
    std::vector<std::vector<CoreState>> single;
    for (std::size_t i = 0; i < kLanes; ++i) single.push_back(core_run_chunks(bc.m, bc.start[i]));
    for (int threads : {1, 2}) {
      CoreBatch batch(bc.m, kLanes);
      for (std::size_t i = 0; i < kLanes; ++i) batch.set_state(i, bc.start[i]);
      for (std::size_t c = 0; c < single[0].size(); ++c) {
        batch.run(kChunk, threads, isa);
        for (std::size_t i = 0; i < kLanes; ++i) {
          const std::string d = diff(batch.state(i), single[i][c]);
          ASSERT_EQ(d, "") << to_string(isa) << ", " << threads << " threads, " << to_string(integ) << ", lane " << i
                           << ", sample " << batch.state(i).sample;
        }
      }
    }
  }
}

TEST_P(CoreBatchOnEveryIsa, BatchWithCompensatorIsBitwiseSingleRuns) {
  // Per-lane actuation from the compensator (control both), changed every sample.
  constexpr std::size_t kCompLanes = 11;
  constexpr long long kCompSteps = 120000;  // 0.6 s: the first touchdown, stance and takeoff
  Scenario base = slope30_with(0.006, 0.60, Integrator::paper_eq1);
  base.control.mode = ControlMode::both;
  const CoreModel m = make_core_model(base);
  std::vector<Scenario> scs;
  for (std::size_t i = 0; i < kCompLanes; ++i) {
    Scenario sc = base;
    sc.initial.tilt_deg = 0.5 * static_cast<double>(i);
    sc.initial.drop_height_m = 0.2 + 0.02 * static_cast<double>(i);
    scs.push_back(sc);
  }
  {
    const SimdIsa isa = GetParam();
    CoreBatch batch(m, kCompLanes);
    std::vector<CoreState> single;
    std::vector<Compensator> comp_single, comp_batch;
    for (const Scenario& sc : scs) {
      single.push_back(make_core_state(m, sc));
      batch.set_state(single.size() - 1, single.back());
      comp_single.emplace_back(make_model(sc));
      comp_batch.emplace_back(make_model(sc));
    }
    long long stance_samples = 0;
    for (long long n = 0; n < kCompSteps; ++n) {
      for (std::size_t i = 0; i < kCompLanes; ++i) {
        const CoreState& s = single[i];
        reference_step(m, single[i], comp_single[i].update({s.time_s, s.s, s.phase}));
        const CoreState b = batch.state(i);
        batch.set_actuation(i, comp_batch[i].update({b.time_s, b.s, b.phase}));
        stance_samples += single[i].phase == ContactPhase::stance;
      }
      batch.run(1, 1, isa);
      if (n % 1000 == 999) {
        for (std::size_t i = 0; i < kCompLanes; ++i) {
          ASSERT_EQ(diff(batch.state(i), single[i]), "") << to_string(isa) << ", lane " << i << ", sample " << n + 1;
        }
      }
    }
    EXPECT_GT(stance_samples, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryIsa, CoreBatchOnEveryIsa, every_isa(), isa_name);

}  // namespace
}  // namespace hopslope

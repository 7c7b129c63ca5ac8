// Same inputs, same outputs, bit for bit — and a golden hash of the core's final
// state (built with -ffp-contract=off, so it holds across optimisation levels).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "scenario_helpers.hpp"

namespace hopslope {
namespace {

// Measured on x86-64, g++ 12, -ffp-contract=off (Release and Debug alike). Changed
// from 0x598694fafc117dfb when the hop cycle stopped the compensator treating core's
// one-sample foot bounce at the second landing as a stance (which had re-planned the
// flight and opened the next pre-takeoff window at touchdown), and eq. (13)'s estimate
// of the next impact moved from the foot's velocity at the last flight tick to the
// touchdown velocity predicted at liftoff. The model's arithmetic is unchanged (the
// conformance suite and core's no-control runs are bitwise the same).
constexpr std::uint64_t kGoldenCoreBothHash = 0x38663301cdb7dd43ULL;

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

std::uint64_t trajectory_hash(const RunResult& r) {
  std::uint64_t h = 1469598103934665603ULL;
  // Field by field: the struct has padding after `stance`, whose bytes are indeterminate.
  for (const TrajectorySample& s : r.trajectory) {
    const double v[] = {s.t_s,           x_of(s.body_pos_m),   z_of(s.body_pos_m),      x_of(s.foot_pos_m),
                        z_of(s.foot_pos_m),  x_of(s.body_vel_m_s), z_of(s.body_vel_m_s),    s.leg_angle_rad,
                        x_of(s.force_on_body_N), z_of(s.force_on_body_N), s.normal_force_N, static_cast<double>(s.stance)};
    h = fnv1a(v, sizeof v, h);
  }
  return h;
}

TEST(Determinism, TwoIdenticalRunsAreBitwiseIdentical) {
  for (const EngineInfo& info : engine_registry()) {
    Scenario sc = load_scenario("slope30");
    set_param(sc, "control", "both");
    set_param(sc, "duration_s", "1.0");
    RunOptions opts;
    opts.record_trajectory = true;
    const RunResult a = run_scenario(sc, info.name, opts);
    const RunResult b = run_scenario(sc, info.name, opts);
    ASSERT_EQ(a.trajectory.size(), b.trajectory.size()) << info.name;
    EXPECT_EQ(trajectory_hash(a), trajectory_hash(b)) << info.name;
    EXPECT_EQ(std::memcmp(&a.metrics.drift_m, &b.metrics.drift_m, sizeof(double)), 0) << info.name;
  }
}

// slope30, control both, 3 s on the core (`scene_3d` 0: the planar kernel; 1: the 3-D core's
// sample and the compensator's cross section): the golden hash of the final state's x and z,
// in the order (and so the bytes) of the planar state it was first taken of; the y
// components of a planar run are exactly 0.
void expect_golden_core_state(const char* scene_3d) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "control", "both");
  set_param(sc, "scene_3d", scene_3d);
  auto engine = create_engine("core", sc);
  Compensator comp(make_model(sc));
  MetricsAccumulator metrics(make_model(sc), engine->observe());
  run_loop(*engine, comp, metrics, sample_count(sc), {}, nullptr, 1);
  const HopperState s = engine->observe().state;
  const double xz[] = {x_of(s.body_pos_m), z_of(s.body_pos_m), x_of(s.body_vel_m_s), z_of(s.body_vel_m_s),
                       x_of(s.foot_pos_m), z_of(s.foot_pos_m), x_of(s.foot_vel_m_s), z_of(s.foot_vel_m_s)};
  const std::uint64_t h = fnv1a(xz, sizeof xz);
  EXPECT_EQ(h, kGoldenCoreBothHash) << "scene_3d " << scene_3d << ": hash 0x" << std::hex << h;
  for (const Vec3* v : {&s.body_pos_m, &s.body_vel_m_s, &s.foot_pos_m, &s.foot_vel_m_s}) EXPECT_EQ(y_of(*v), 0.0);
}

TEST(Determinism, GoldenCoreState) {
  // If this changes, the core's arithmetic changed: say so in the commit, and update the value.
  expect_golden_core_state("0");
}

TEST(Determinism, GoldenCoreStateThroughTheThreeDPath) {
  // The same planar run in space: the same bits.
  expect_golden_core_state("1");
}

}  // namespace
}  // namespace hopslope

// The 3-D core (core3d.hpp) against the planar core, bit for bit where nothing leaves the
// x–z plane, and against closed-form results where something does: free flight, sticking
// inside the circular friction cone in every direction, sliding at an angle to the fall line.
#include <gtest/gtest.h>

#include <string_view>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <utility>
#include <numbers>
#include <string>

#include "hopslope/compensator.hpp"
#include "hopslope/core3d.hpp"
#include "hopslope/core_model.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "scenario_helpers.hpp"

namespace hopslope {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Sample by sample: the 3-D core's x and z are the planar core's bits, its y exactly 0
// (either sign), the phase and the diagnostics the same. The actuation is the planar
// compensator's command for the planar state, fed to both. Returns the first mismatch.
std::string planar_vs_3d(const Scenario& sc, long long samples, long long* sliding_samples = nullptr) {
  const ModelPtr model = make_model(sc);
  const CoreModel m2 = make_core_model(*model);
  const CoreModel m3 = make_core_model(*model);
  CoreState a = make_core_state(*model);
  CoreState b = make_core_state(*model);
  Compensator comp(model);
  for (long long n = 0; n < samples; ++n) {
    const Actuation act = comp.update({a.time_s, a.s, a.phase});
    core_step(m2, a, act);
    core3_step(m3, b, act.force_on_body_N);
    const Vec3* p2[] = {&a.s.body_pos_m, &a.s.body_vel_m_s, &a.s.foot_pos_m, &a.s.foot_vel_m_s};
    const Vec3* p3[] = {&b.s.body_pos_m, &b.s.body_vel_m_s, &b.s.foot_pos_m, &b.s.foot_vel_m_s};
    for (int i = 0; i < 4; ++i) {
      if (!same_bits(x_of(*p2[i]), p3[i]->x()) || !same_bits(z_of(*p2[i]), p3[i]->z()) || p3[i]->y() != 0.0)
        return "sample " + std::to_string(n) + " vector " + std::to_string(i);
    }
    if (a.phase != b.phase || a.sliding != b.sliding || a.touchdown != b.touchdown ||
        !same_bits(a.normal_force_N, b.normal_force_N))
      return "sample " + std::to_string(n) + " contact";
    if (sliding_samples != nullptr) *sliding_samples += a.sliding;
  }
  return "";
}

TEST(Core3d, PlanarScenarioIsBitwiseThePlanarCore) {
  // slope30 with control both (touchdown, stance, the compensator's force), 1 s.
  Scenario sc = load_scenario("slope30");
  set_param(sc, "control", "both");
  EXPECT_EQ(planar_vs_3d(sc, 200000), "");
  // A foot that slides (low friction) and the semi-implicit integrator.
  Scenario slip = load_scenario("slope30");
  set_param(slip, "mu_static", "0.5");
  set_param(slip, "mu_kinetic", "0.3");
  set_param(slip, "tilt_deg", "2");
  long long slid = 0;
  EXPECT_EQ(planar_vs_3d(slip, 100000, &slid), "");
  EXPECT_GT(slid, 0);  // the case does exercise the sliding rule
  set_param(slip, "integrator", "semi_implicit_euler");
  EXPECT_EQ(planar_vs_3d(slip, 100000), "");
}

TEST(Core3d, RotatedHeadingIsThePlanarRunRotated) {
  // The fall line at heading h and the lean at azimuth h: the planar hop rotated about z.
  // Not bitwise (sin h, cos h enter every dot product), but the same to rounding.
  const double h_deg = 37.0;
  Scenario sc = load_scenario("slope30");
  set_param(sc, "tilt_deg", "1");
  const ModelPtr planar = make_model(sc);
  set_param(sc, "slope_heading_deg", "37");
  set_param(sc, "tilt_azimuth_deg", "37");
  const ModelPtr turned = make_model(sc);
  const CoreModel m2 = make_core_model(*planar);
  const CoreModel m3 = make_core_model(*turned);
  CoreState a = make_core_state(*planar);
  CoreState b = make_core_state(*turned);
  const double h = h_deg * std::numbers::pi / 180.0;
  double worst = 0.0;
  int phase_mismatches = 0;
  for (long long n = 0; n < 100000; ++n) {  // 0.5 s: the drop, touchdown, stance, the first liftoff
    core_step(m2, a, Actuation{});
    core3_step(m3, b, Vec3::Zero());
    const Vec3* p2[] = {&a.s.body_pos_m, &a.s.foot_pos_m};
    const Vec3* p3[] = {&b.s.body_pos_m, &b.s.foot_pos_m};
    for (int i = 0; i < 2; ++i) {
      const Vec3 rotated{std::cos(h) * x_of(*p2[i]), std::sin(h) * x_of(*p2[i]), z_of(*p2[i])};
      worst = std::max(worst, (rotated - *p3[i]).norm());
    }
    phase_mismatches += a.phase != b.phase;
  }
  EXPECT_GT(a.sample, 0);
  EXPECT_LT(worst, 1e-12) << "largest position difference " << worst << " m";
  EXPECT_EQ(phase_mismatches, 0);
}

TEST(Core3d, FreeFlightIsTheParabolaInSpace) {
  // High above the slope, leg at rest length, both masses moving with the same velocity in
  // every direction: the centre of mass follows r0 + v0·t − ½·g·t²·ẑ (eq. 1 is exact for a
  // constant acceleration), and the leg neither stretches nor turns.
  Scenario sc = load_scenario("slope30");
  set_param(sc, "drop_height_m", "5");
  set_param(sc, "slope_heading_deg", "-60");
  const ModelPtr model = make_model(sc);
  const CoreModel m = make_core_model(*model);
  CoreState st = make_core_state(*model);
  const Vec3 v0{0.3, -0.7, 1.2};
  st.s.body_vel_m_s = v0;
  st.s.foot_vel_m_s = v0;
  const HopperDef& hp = m.hopper;
  const double mt = hp.body_mass_kg + hp.foot_mass_kg;
  const Vec3 c0 = (hp.body_mass_kg * st.s.body_pos_m + hp.foot_mass_kg * st.s.foot_pos_m) / mt;
  const Vec3 d0 = st.s.body_pos_m - st.s.foot_pos_m;
  double worst = 0.0;
  for (int n = 1; n <= 40000; ++n) {  // 0.2 s
    core3_step(m, st, Vec3::Zero());
    ASSERT_EQ(st.phase, ContactPhase::flight) << n;
    const double t = st.time_s;
    const Vec3 c = (hp.body_mass_kg * st.s.body_pos_m + hp.foot_mass_kg * st.s.foot_pos_m) / mt;
    const Vec3 exact = c0 + t * v0 + Vec3{0.0, 0.0, -0.5 * m.gravity_m_s2 * t * t};
    worst = std::max(worst, (c - exact).norm());
  }
  EXPECT_LT(worst, 1e-10) << worst;  // rounding over 40 000 samples at 5 m
  EXPECT_LT((st.s.body_pos_m - st.s.foot_pos_m - d0).norm(), 1e-10);
}

// A foot resting in stance on a slope at heading 30°, the body at rest length along the
// normal (no spring force), and an actuator force chosen so that the foot's non-contact
// force is F = −N·n + T·(cos θ·t1 + sin θ·t2): T/N is the fraction of the cone used.
struct ConeCase {
  CoreModel m;
  CoreState st;
  Vec3 act;
  Vec3 tangential;  // T·(cos θ·t1 + sin θ·t2)
  double normal_N;
};
ConeCase cone_case(double theta_rad, double cone_fraction) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "slope_deg", "20");
  set_param(sc, "slope_heading_deg", "30");
  const ModelPtr model = make_model(sc);
  ConeCase c{make_core_model(*model), {}, Vec3::Zero(), Vec3::Zero(), 0.2};
  const Slope& sl = c.m.slope;
  c.st.phase = ContactPhase::stance;
  c.st.s.foot_pos_m = c.m.hopper.foot_radius_m * sl.normal + 0.3 * sl.tangent - 0.1 * sl.across;
  c.st.s.body_pos_m = c.st.s.foot_pos_m + c.m.hopper.rest_length_m * sl.normal;
  const double t_mag = cone_fraction * c.m.mu_static * c.normal_N;
  c.tangential = t_mag * (std::cos(theta_rad) * sl.tangent + std::sin(theta_rad) * sl.across);
  const Vec3 f_foot = -c.normal_N * sl.normal + c.tangential;
  const Vec3 gf{0.0, 0.0, -c.m.hopper.foot_mass_kg * c.m.gravity_m_s2};
  c.act = gf - f_foot;  // F = m_f·g − P (no spring force)
  return c;
}

TEST(Core3d, SticksInsideTheConeInEveryDirection) {
  for (int k = 0; k < 36; ++k) {
    const double theta = k * std::numbers::pi / 18.0;
    ConeCase c = cone_case(theta, 0.97);
    const Vec3 foot0 = c.st.s.foot_pos_m;
    for (int n = 0; n < 20; ++n) {
      core3_step(c.m, c.st, c.act);
      ASSERT_EQ(c.st.phase, ContactPhase::stance) << k;
      ASSERT_FALSE(c.st.sliding) << "theta " << k * 10 << " deg, sample " << n;
    }
    EXPECT_EQ(c.st.s.foot_vel_m_s, Vec3::Zero()) << k;
    EXPECT_EQ(c.st.s.foot_pos_m, foot0) << k;
  }
}

TEST(Core3d, JustOutsideTheConeSlipsAlongThePull) {
  // From rest, kinetic friction opposes the pull: a = (|F_t| − mu_k·N)/m_f along F_t.
  for (int k = 0; k < 36; ++k) {
    const double theta = k * std::numbers::pi / 18.0;
    ConeCase c = cone_case(theta, 1.03);
    core3_step(c.m, c.st, c.act);
    ASSERT_TRUE(c.st.sliding) << k;
    const Vec3 v = c.st.s.foot_vel_m_s;
    const Vec3 pull = c.tangential.normalized();
    const double expect = (c.tangential.norm() - c.m.mu_kinetic * c.normal_N) / c.m.hopper.foot_mass_kg * c.m.dt_s;
    EXPECT_NEAR(v.norm(), expect, 1e-12 * expect) << k;
    EXPECT_LT(std::acos(std::min(1.0, v.normalized().dot(pull))), 1e-7) << k;  // radians
  }
}

TEST(Core3d, SlidesAgainstItsVelocityAtAnAngleToTheFallLine) {
  // A foot sliding at 0.5 m/s at 60° to the fall line, gravity only (spring at rest
  // length, no actuation): a = −g·sin(phi)·t1 − mu_k·g·cos(phi)·v̂ — the friction part
  // exactly against the velocity, not along the fall line.
  Scenario sc = load_scenario("slope30");
  set_param(sc, "slope_heading_deg", "20");
  const ModelPtr model = make_model(sc);
  const CoreModel m = make_core_model(*model);
  const Slope& sl = m.slope;
  const double phi = sl.phi_rad, g = m.gravity_m_s2;
  for (double angle_deg : {60.0, 135.0, -100.0}) {
    const double a = angle_deg * std::numbers::pi / 180.0;
    CoreState st;
    st.phase = ContactPhase::stance;
    st.s.foot_pos_m = m.hopper.foot_radius_m * sl.normal;
    st.s.body_pos_m = st.s.foot_pos_m + m.hopper.rest_length_m * sl.normal;
    const Vec3 vhat = std::cos(a) * sl.tangent + std::sin(a) * sl.across;
    st.s.foot_vel_m_s = 0.5 * vhat;
    st.s.body_vel_m_s = st.s.foot_vel_m_s;
    const Vec3 v0 = st.s.foot_vel_m_s;
    core3_step(m, st, Vec3::Zero());
    ASSERT_TRUE(st.sliding);
    const Vec3 accel = (st.s.foot_vel_m_s - v0) / m.dt_s;
    const Vec3 expect = -g * std::sin(phi) * sl.tangent - m.mu_kinetic * g * std::cos(phi) * vhat;
    EXPECT_LT((accel - expect).norm(), 1e-6 * expect.norm()) << angle_deg;
    // The friction part alone: its direction against v̂ (degrees) and its magnitude.
    const Vec3 friction = accel + g * std::sin(phi) * sl.tangent;
    const double off_deg = std::acos(std::min(1.0, -friction.normalized().dot(vhat))) * 180.0 / std::numbers::pi;
    EXPECT_LT(off_deg, 1e-6) << angle_deg;
    EXPECT_NEAR(friction.norm(), m.mu_kinetic * g * std::cos(phi), 1e-6) << angle_deg;
    // It stays on the plane.
    EXPECT_NEAR(sl.normal.dot(accel), 0.0, 1e-9) << angle_deg;
  }
}

// Runs that leave the x–z plane, hashed sample by sample (every component of the state,
// the phase, the normal force and the flags): the bits of the 3-D sample as it was first
// written (a Vec3 step of its own), before it became the shared kernel's three-dimensional
// instantiation (core/src/core_kernel.hpp). If a hash changes, the 3-D core's arithmetic
// changed: say so in the commit, and update the value.
struct OutOfPlaneRun {
  std::uint64_t hash = 1469598103934665603ULL;
  long long touchdowns = 0, sticks = 0, slides_across = 0, liftoffs = 0;
};

OutOfPlaneRun out_of_plane_run(Integrator integ, long long samples) {
  Scenario sc = load_scenario("slope30");
  set_param(sc, "slope_deg", "20");
  set_param(sc, "slope_heading_deg", "30");
  set_param(sc, "tilt_deg", "3");
  set_param(sc, "tilt_azimuth_deg", "70");
  set_param(sc, "mu_static", "0.45");
  set_param(sc, "mu_kinetic", "0.3");
  set_param(sc, "integrator", to_string(integ));
  const ModelPtr model = make_model(sc);
  const CoreModel m = make_core_model(*model);
  CoreState st = make_core_state(*model);
  OutOfPlaneRun r;
  for (long long n = 0; n < samples; ++n) {
    // A piecewise-constant actuator pair in every direction (exact arithmetic only).
    const Vec3 act{0.8 * static_cast<double>((n / 997) % 5 - 2), 0.6 * static_cast<double>((n / 1301) % 3 - 1),
                   0.25 * static_cast<double>((n / 701) % 4)};
    const ContactPhase before = st.phase;
    core3_step(m, st, act);
    const HopperState& s = st.s;
    const double v[] = {s.body_pos_m.x(),   s.body_pos_m.y(),   s.body_pos_m.z(),   s.body_vel_m_s.x(),
                        s.body_vel_m_s.y(), s.body_vel_m_s.z(), s.foot_pos_m.x(),   s.foot_pos_m.y(),
                        s.foot_pos_m.z(),   s.foot_vel_m_s.x(), s.foot_vel_m_s.y(), s.foot_vel_m_s.z(),
                        st.normal_force_N,  st.time_s,
                        static_cast<double>(st.phase == ContactPhase::stance) + 2.0 * st.touchdown + 4.0 * st.sliding};
    for (double x : v) {
      std::uint64_t b;
      std::memcpy(&b, &x, sizeof b);
      for (int k = 0; k < 8; ++k) r.hash = (r.hash ^ ((b >> (8 * k)) & 0xFFU)) * 1099511628211ULL;
    }
    r.touchdowns += st.touchdown;
    r.liftoffs += before == ContactPhase::stance && st.phase == ContactPhase::flight;
    r.sticks += st.phase == ContactPhase::stance && !st.touchdown && !st.sliding;
    r.slides_across += st.sliding && m.slope.across.dot(s.foot_vel_m_s) != 0.0;
  }
  return r;
}

TEST(Core3d, OutOfPlaneRunsAreBitwiseTheFirstThreeDSample) {
  // 0.8 s at 5 us: the drop, touchdown, stance with sticking and sliding across the fall
  // line, liftoff and the next touchdowns.
  const std::pair<Integrator, std::uint64_t> golden[] = {{Integrator::paper_eq1, 0xfcb0bfb32ac1984fULL},
                                                         {Integrator::semi_implicit_euler, 0xbd0eccc7a6247fa6ULL}};
  for (const auto& [integ, want] : golden) {
    const OutOfPlaneRun r = out_of_plane_run(integ, 160000);
    EXPECT_EQ(r.hash, want) << to_string(integ) << ": hash 0x" << std::hex << r.hash;
    EXPECT_GT(r.touchdowns, 1) << to_string(integ);
    EXPECT_GT(r.liftoffs, 0) << to_string(integ);
    EXPECT_GT(r.sticks, 0) << to_string(integ);
    EXPECT_GT(r.slides_across, 0) << to_string(integ);
    std::printf("[   NOTE   ] %s: %lld touchdowns, %lld liftoffs, %lld stick and %lld cross-slope slide samples\n",
                to_string(integ), r.touchdowns, r.liftoffs, r.sticks, r.slides_across);
  }
}

TEST(Core3d, SpatialScenariosThroughTheEngineAreBitwiseTheFirstThreeDSample) {
  // The two spatial scenarios on the core engine (its 3-D sample), with the compensator's
  // command (control both), 3 s: the final state's twelve components.
  const std::pair<const char*, std::uint64_t> golden[] = {{"slope30_3d", 0x208bcabb78749361ULL},
                                                          {"cross_slope", 0x43b5fb8b19f574bcULL}};
  for (const auto& [name, want] : golden) {
    Scenario sc = load_scenario(name);
    set_param(sc, "control", "both");
    const ModelPtr model = make_model(sc);
    auto engine = create_engine("core", model);
    Compensator comp(model);
    MetricsAccumulator metrics(model, engine->observe());
    const long long taken = run_loop(*engine, comp, metrics, model->samples(), {}, nullptr, 1);
    EXPECT_EQ(taken, model->samples()) << name;
    const HopperState s = engine->observe().state;
    std::uint64_t h = 1469598103934665603ULL;
    for (const Vec3* p : {&s.body_pos_m, &s.body_vel_m_s, &s.foot_pos_m, &s.foot_vel_m_s})
      for (int i = 0; i < 3; ++i) {
        std::uint64_t b;
        const double x = (*p)[i];
        std::memcpy(&b, &x, sizeof b);
        for (int k = 0; k < 8; ++k) h = (h ^ ((b >> (8 * k)) & 0xFFU)) * 1099511628211ULL;
      }
    EXPECT_EQ(h, want) << name << ": hash 0x" << std::hex << h;
    EXPECT_NE(y_of(s.body_pos_m), 0.0) << name;  // the run did leave the x–z plane
  }
}

TEST(Core3d, EveryBuiltInEngineHasAThreeDScene) {
  for (const EngineInfo& info : engine_registry()) {
    // Siconos too (its 3-D scene: engines/siconos/ENGINE.md); the next test checks how an
    // engine without a 3-D scene (a plugin may declare one) refuses one.
    EXPECT_TRUE(info.capabilities.three_d) << info.name;
    Scenario sc = load_scenario("slope30");
    set_param(sc, "slope_heading_deg", "45");
    EXPECT_NO_THROW((void)create_engine(info.name, sc)) << info.name;
  }
}

TEST(Core3d, AnEngineWithoutAThreeDSceneRefusesAThreeDScenario) {
  // A planar-only engine (a plugin may declare one): the core's entry with three_d = false.
  EngineInfo planar = *find_engine("core");
  planar.name = "planar_only";
  planar.capabilities.three_d = false;
  EngineSet set(engine_registry());
  set.add(planar, "test", "--plugin");
  Scenario sc = load_scenario("slope30");
  set_param(sc, "slope_heading_deg", "45");
  try {
    (void)set.create("planar_only", make_model(sc));
    ADD_FAILURE() << "accepted slope_heading_deg = 45";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "slope_heading_deg");
    EXPECT_NE(std::string(e.what()).find("three_d"), std::string::npos) << e.what();
  }
  Scenario lean = load_scenario("slope30");
  set_param(lean, "tilt_azimuth_deg", "45");
  try {
    (void)set.create("planar_only", make_model(lean));
    ADD_FAILURE() << "accepted tilt_azimuth_deg = 45";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "tilt_azimuth_deg");
  }
  Scenario forced = load_scenario("slope30");
  set_param(forced, "scene_3d", "1");
  EXPECT_THROW((void)set.create("planar_only", make_model(forced)), ParamError);
  // An azimuth of a vertical leg changes nothing: planar, accepted.
  Scenario upright = load_scenario("slope30");
  set_param(upright, "tilt_deg", "0");
  set_param(upright, "tilt_azimuth_deg", "45");
  EXPECT_NO_THROW((void)set.create("planar_only", make_model(upright)));
}

}  // namespace
}  // namespace hopslope

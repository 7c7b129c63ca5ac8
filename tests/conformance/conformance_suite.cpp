// The conformance suite: docs/definition.md §7's analytic checks and the cross-engine match,
// run against whichever engine the instantiating file names, with its tolerances.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "conformance.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/snapshot.hpp"

namespace hopslope::testing {
namespace {

Scenario base() { return load_scenario("slope30"); }

void set(Scenario& sc, const char* key, double v) { set_param(sc, key, format_double(v)); }

struct Series {
  std::vector<Observation> obs;
};

// Steps `engine` n samples with no actuation, recording every observation.
Series record(Engine& engine, long long n) {
  Series s;
  s.obs.reserve(static_cast<std::size_t>(n) + 1);
  s.obs.push_back(engine.observe());
  for (long long i = 0; i < n; ++i) {
    engine.step({});
    s.obs.push_back(engine.observe());
  }
  return s;
}

// ---- Free flight: no contact anywhere near. ----
Scenario free_flight() {
  Scenario sc = base();
  set(sc, "slope_deg", 0.0);
  set(sc, "drop_height_m", 50.0);
  set(sc, "duration_s", 0.2);
  set(sc, "tilt_deg", 3.0);
  set(sc, "leg_stretch_m", 0.01);  // excite the internal oscillation
  return sc;
}

TEST_P(Conformance, FreeFlightCentreOfMassOnTheParabola) {
  const Scenario sc = free_flight();
  auto engine = create_engine(GetParam().engine, sc);
  const auto n = std::llround(sc.sim.duration_s / sc.sim.dt_s);
  const Series s = record(*engine, n);
  const Vec2 c0 = com_pos(sc.hopper, s.obs.front().state);
  double worst = 0.0;
  for (const Observation& o : s.obs) {
    ASSERT_EQ(o.phase, ContactPhase::flight) << "contact at t = " << o.time_s;
    const double t = o.time_s;
    const Vec2 exact = c0 + Vec2{0.0, -0.5 * sc.sim.gravity_m_s2 * t * t};
    worst = std::max(worst, norm(com_pos(sc.hopper, o.state) - exact));
  }
  EXPECT_LE(worst, GetParam().tol.flight_com_m) << "worst |com - parabola| over 0.2 s";
  RecordProperty("flight_com_error_m", format_double(worst));
}

TEST_P(Conformance, FreeFlightSpringFrequencyAndEnergy) {
  const Scenario sc = free_flight();
  auto engine = create_engine(GetParam().engine, sc);
  const auto n = std::llround(sc.sim.duration_s / sc.sim.dt_s);
  const Series s = record(*engine, n);
  const HopperDef& h = sc.hopper;
  // Upward crossings of |d| − d0 through zero, linearly interpolated.
  std::vector<double> crossings;
  for (std::size_t i = 1; i < s.obs.size(); ++i) {
    const double a = norm(s.obs[i - 1].state.body_pos_m - s.obs[i - 1].state.foot_pos_m) - h.rest_length_m;
    const double b = norm(s.obs[i].state.body_pos_m - s.obs[i].state.foot_pos_m) - h.rest_length_m;
    if (a < 0.0 && b >= 0.0) crossings.push_back(s.obs[i - 1].time_s + (s.obs[i].time_s - s.obs[i - 1].time_s) * (-a / (b - a)));
  }
  ASSERT_GE(crossings.size(), 5u);
  const double measured = 2.0 * std::numbers::pi * static_cast<double>(crossings.size() - 1) /
                          (crossings.back() - crossings.front());
  const double exact = std::sqrt(h.spring_k_N_per_m * (h.body_mass_kg + h.foot_mass_kg) / (h.body_mass_kg * h.foot_mass_kg));
  EXPECT_NEAR(measured / exact, 1.0, GetParam().tol.spring_omega_rel) << "omega " << measured << " vs " << exact;

  const double e0 = mechanical_energy_J(h, sc.sim.gravity_m_s2, s.obs.front().state);
  double worst = 0.0;
  for (const Observation& o : s.obs) worst = std::max(worst, std::abs(mechanical_energy_J(h, sc.sim.gravity_m_s2, o.state) - e0));
  // Relative to the energy that moves: the oscillation's plus the fall's kinetic energy.
  const double scale = 0.5 * h.spring_k_N_per_m * 0.01 * 0.01 +
                       0.5 * (h.body_mass_kg + h.foot_mass_kg) * std::pow(sc.sim.gravity_m_s2 * sc.sim.duration_s, 2);
  EXPECT_LE(worst / scale, GetParam().tol.flight_energy_rel);
  RecordProperty("spring_omega_rel_error", format_double(measured / exact - 1.0));
  RecordProperty("flight_energy_rel_error", format_double(worst / scale));
}

// ---- Drop on flat ground. ----
TEST_P(Conformance, FlatDropTouchdownTimeAndStanceDuration) {
  Scenario sc = base();
  set(sc, "slope_deg", 0.0);
  set(sc, "tilt_deg", 0.0);
  set(sc, "drop_height_m", 0.2);
  auto engine = create_engine(GetParam().engine, sc);
  const HopperDef& h = sc.hopper;
  const double g = sc.sim.gravity_m_s2;
  double t_td = -1.0, t_lo = -1.0;
  const auto n = std::llround(0.4 / sc.sim.dt_s);
  ContactPhase prev = engine->observe().phase;
  for (long long i = 0; i < n && t_lo < 0.0; ++i) {
    engine->step({});
    const Observation o = engine->observe();
    if (prev == ContactPhase::flight && o.phase == ContactPhase::stance && t_td < 0.0) t_td = o.time_s;
    if (prev == ContactPhase::stance && o.phase == ContactPhase::flight && t_td >= 0.0) t_lo = o.time_s;
    prev = o.phase;
  }
  ASSERT_GT(t_td, 0.0) << "no touchdown";
  ASSERT_GT(t_lo, t_td) << "no liftoff";
  const double td_exact = std::sqrt(2.0 * (sc.initial.drop_height_m - h.foot_radius_m) / g);
  EXPECT_NEAR(t_td, td_exact, GetParam().tol.touchdown_time_s);

  // Body on the pinned spring: u = z_b − z_eq, z_eq = d0 − m_b g/k measured from the
  // foot; u0 = m_b g/k, u̇0 = −v; the foot lifts when the spring pulls up more than its
  // weight, u = (m_b + m_f) g/k.
  const double w = std::sqrt(h.spring_k_N_per_m / h.body_mass_kg);
  const double v = g * td_exact;
  const double u0 = h.body_mass_kg * g / h.spring_k_N_per_m;
  const double u_lo = (h.body_mass_kg + h.foot_mass_kg) * g / h.spring_k_N_per_m;
  auto u = [&](double t) { return u0 * std::cos(w * t) - (v / w) * std::sin(w * t); };
  // After the first minimum (t = quarter period or so) u rises through u_lo once.
  double lo = std::numbers::pi / (2.0 * w), hi = 2.0 * std::numbers::pi / w;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (u(mid) < u_lo ? lo : hi) = mid;
  }
  const double stance_exact = 0.5 * (lo + hi);
  EXPECT_NEAR((t_lo - t_td) / stance_exact, 1.0, GetParam().tol.stance_duration_rel)
      << "stance " << (t_lo - t_td) << " s vs analytic " << stance_exact << " s";
  RecordProperty("touchdown_time_error_s", format_double(t_td - td_exact));
  RecordProperty("stance_duration_rel_error", format_double((t_lo - t_td) / stance_exact - 1.0));
}

// ---- The foot alone on the slope (no spring; the body far above, falling freely). ----
// The foot starts `clearance_m` vertically above the slope, at rest (default: resting, 1 µm clear).
Scenario foot_alone(double mu, double clearance_m = 1e-6) {
  Scenario sc = base();
  set(sc, "spring_k_N_per_m", 0.0);
  set(sc, "rest_length_m", 0.4);
  set(sc, "tilt_deg", 0.0);
  set(sc, "mu_static", mu);
  set(sc, "mu_kinetic", mu);
  const double phi = deg_to_rad(sc.ground.slope_deg);
  set(sc, "drop_height_m", sc.hopper.foot_radius_m / std::cos(phi) + clearance_m);
  return sc;
}

// Foot displacement along the slope tangent over `seconds`, after it settles.
double slide_distance(Engine& engine, const Scenario& sc, double settle_s, double seconds, double* t_settled) {
  const Slope sl = Slope::from_degrees(sc.ground.slope_deg);
  const auto n_settle = std::llround(settle_s / sc.sim.dt_s);
  for (long long i = 0; i < n_settle; ++i) engine.step({});
  const Observation a = engine.observe();
  *t_settled = a.time_s;
  const auto n = std::llround(seconds / sc.sim.dt_s);
  for (long long i = 0; i < n; ++i) engine.step({});
  const Observation b = engine.observe();
  EXPECT_EQ(b.phase, ContactPhase::stance) << "foot left the slope";
  return dot(sl.tangent, b.state.foot_pos_m - a.state.foot_pos_m);
}

TEST_P(Conformance, FootHoldsWhenMuAtLeastTanPhi) {
  const Scenario sc = foot_alone(0.7);  // tan 30° = 0.577
  auto engine = create_engine(GetParam().engine, sc);
  double t0 = 0.0;
  const double slip = slide_distance(*engine, sc, 0.005, 0.1, &t0);
  EXPECT_LE(std::abs(slip), GetParam().tol.hold_slip_m) << "foot slipped " << slip << " m in 0.1 s";
  RecordProperty("hold_slip_m", format_double(slip));
}

TEST_P(Conformance, FootSlidesAtTheCoulombAcceleration) {
  const double mu = 0.3;
  const Scenario sc = foot_alone(mu);
  auto engine = create_engine(GetParam().engine, sc);
  const double phi = deg_to_rad(sc.ground.slope_deg);
  const double a_exact = sc.sim.gravity_m_s2 * (std::sin(phi) - mu * std::cos(phi));
  // Velocity along the slope at two times, so that the start of the slide does not matter.
  const Slope sl = Slope::from_degrees(sc.ground.slope_deg);
  for (long long i = 0; i < std::llround(0.01 / sc.sim.dt_s); ++i) engine->step({});
  const Observation a = engine->observe();
  for (long long i = 0; i < std::llround(0.1 / sc.sim.dt_s); ++i) engine->step({});
  const Observation b = engine->observe();
  ASSERT_EQ(b.phase, ContactPhase::stance);
  const double accel = -(dot(sl.tangent, b.state.foot_vel_m_s) - dot(sl.tangent, a.state.foot_vel_m_s)) / (b.time_s - a.time_s);
  EXPECT_NEAR(accel / a_exact, 1.0, GetParam().tol.slide_accel_rel) << "downhill accel " << accel << " vs " << a_exact;
  RecordProperty("slide_accel_rel_error", format_double(accel / a_exact - 1.0));
}

}  // namespace

// ---- A landing inside the friction cone (declared in conformance.hpp). ----
// The foot alone falls 5 cm straight down onto the slope: it arrives at about 1 m/s with
// |v_t|/|v_n| = tan φ (0.577 at 30°), so a contact impulse that stops it has the same
// tangential/normal ratio, inside the cone for μ > tan φ. The body hangs 0.4 m above on
// a spring of stiffness 0 and lands much later (0.3 s).
FootLanding land_foot_on_slope(const std::string& engine_name, double mu,
                               const std::vector<std::pair<std::string, std::string>>& overrides) {
  Scenario sc = foot_alone(mu, 0.05);
  for (const auto& [key, value] : overrides) set_param(sc, key, value);
  auto engine = create_engine(engine_name, sc);
  const Slope sl = Slope::from_degrees(sc.ground.slope_deg);
  const auto n_fall = std::llround(0.2 / sc.sim.dt_s);
  FootLanding out;
  for (long long i = 0; i < n_fall && engine->observe().phase == ContactPhase::flight; ++i) engine->step({});
  const Observation td = engine->observe();
  if (td.phase != ContactPhase::stance) return out;  // never landed: touchdown_s stays < 0
  out.touchdown_s = td.time_s;
  const double x_td = dot(sl.tangent, td.state.foot_pos_m);
  out.stayed_in_stance = true;
  const auto n_after = std::llround(0.05 / sc.sim.dt_s);
  for (long long i = 0; i < n_after; ++i) {
    engine->step({});
    const Observation o = engine->observe();
    out.stayed_in_stance = out.stayed_in_stance && o.phase == ContactPhase::stance;
    out.rest_along_m = dot(sl.tangent, o.state.foot_pos_m);
    out.moved_after_touchdown_m = std::max(out.moved_after_touchdown_m, std::abs(out.rest_along_m - x_td));
  }
  return out;
}

namespace {

TEST_P(Conformance, FootLandingInsideTheConeStopsWhereItLands) {
  const double tan_phi = std::tan(deg_to_rad(base().ground.slope_deg));
  const FootLanding a = land_foot_on_slope(GetParam().engine, 0.6);
  const FootLanding b = land_foot_on_slope(GetParam().engine, 0.8);
  ASSERT_GT(0.6, tan_phi) << "both landings must be inside the friction cone";
  for (const FootLanding* l : {&a, &b}) {
    ASSERT_GE(l->touchdown_s, 0.0) << "the foot never landed";
    EXPECT_TRUE(l->stayed_in_stance) << "the foot left the slope after landing";
    EXPECT_LE(l->moved_after_touchdown_m, GetParam().tol.landing_stop_m)
        << "moved along the slope after its touchdown sample (mu = " << (l == &a ? 0.6 : 0.8) << ")";
  }
  EXPECT_LE(std::abs(b.rest_along_m - a.rest_along_m), GetParam().tol.landing_mu_shift_m)
      << "the landing point depends on mu inside the cone";
  RecordProperty("landing_moved_after_touchdown_m",
                 format_double(std::max(a.moved_after_touchdown_m, b.moved_after_touchdown_m)));
  RecordProperty("landing_mu_shift_m", format_double(b.rest_along_m - a.rest_along_m));
}

// ---- slope30: every engine matches core until the first touchdown. ----
// Steps `engine` and core side by side until either touches down; the worst position gap.
double worst_gap_before_touchdown(const std::string& engine_name, const char* core_integrator, long long* steps_out) {
  const Scenario sc = base();
  auto engine = create_engine(engine_name, sc);
  Scenario core_sc = sc;
  set_param(core_sc, "integrator", core_integrator);
  auto core = create_engine("core", core_sc);
  double worst = 0.0;
  long long steps = 0;
  for (; steps < 200000; ++steps) {
    const Observation a = engine->observe();
    const Observation b = core->observe();
    if (a.phase == ContactPhase::stance || b.phase == ContactPhase::stance) break;
    worst = std::max({worst, norm(a.state.body_pos_m - b.state.body_pos_m), norm(a.state.foot_pos_m - b.state.foot_pos_m)});
    engine->step({});
    core->step({});
  }
  *steps_out = steps;
  return worst;
}

TEST_P(Conformance, MatchesCoreWithTheSameIntegratorBeforeFirstTouchdown) {
  long long steps = 0;
  const char* integrator = to_string(find_engine(GetParam().engine)->capabilities.integrator);
  const double worst = worst_gap_before_touchdown(GetParam().engine, integrator, &steps);
  EXPECT_GT(steps, 60000) << "touchdown came too early";
  EXPECT_LE(worst, GetParam().tol.pre_touchdown_same_integrator_m) << "core integrator " << integrator;
  RecordProperty("pre_touchdown_vs_core_same_integrator_m", format_double(worst));
}

TEST_P(Conformance, MatchesCoreBeforeFirstTouchdown) {
  long long steps = 0;
  const double worst = worst_gap_before_touchdown(GetParam().engine, "paper_eq1", &steps);
  EXPECT_GT(steps, 60000) << "touchdown came too early";
  EXPECT_LE(worst, GetParam().tol.pre_touchdown_vs_core_m);
  RecordProperty("pre_touchdown_vs_core_m", format_double(worst));
}

// ---- save/restore: the same steps after a restore give the same states. ----
TEST_P(Conformance, SaveRestoreRepeatsTheRun) {
  Scenario sc = base();
  auto engine = create_engine(GetParam().engine, sc);
  // Into the first stance, where the contact state matters.
  for (int i = 0; i < 70000; ++i) engine->step({});
  const EngineSnapshot snap = engine->save();
  const Actuation act{{0.01, 0.0}};
  for (int i = 0; i < 5000; ++i) engine->step(act);
  const Observation first = engine->observe();
  engine->restore(snap);
  EXPECT_EQ(engine->observe().time_s, snap.time_s);
  for (int i = 0; i < 5000; ++i) engine->step(act);
  const Observation second = engine->observe();
  EXPECT_LE(norm(first.state.body_pos_m - second.state.body_pos_m), GetParam().tol.restore_repeat_m);
  EXPECT_LE(norm(first.state.foot_pos_m - second.state.foot_pos_m), GetParam().tol.restore_repeat_m);
  EXPECT_EQ(first.time_s, second.time_s);
}

// ---- One snapshot format: anything else is refused with SnapshotError. ----
TEST_P(Conformance, RestoreRefusesABadSnapshot) {
  const Scenario sc = base();
  auto engine = create_engine(GetParam().engine, sc);
  for (int i = 0; i < 100; ++i) engine->step({});
  const EngineSnapshot good = engine->save();
  EngineSnapshot truncated = good;
  truncated.data.pop_back();
  EXPECT_THROW(engine->restore(truncated), SnapshotError);
  EngineSnapshot padded = good;
  padded.data.push_back(0.0);
  EXPECT_THROW(engine->restore(padded), SnapshotError);
  EngineSnapshot late = good;
  late.time_s += sc.sim.dt_s;
  EXPECT_THROW(engine->restore(late), SnapshotError);
  EXPECT_THROW(engine->restore(EngineSnapshot{}), SnapshotError);
  // Another engine's snapshot (core's for a rigid engine, bullet's for core).
  const char* other = GetParam().engine == "core" ? "bullet" : "core";
  if (find_engine(other) != nullptr) {
    EXPECT_THROW(engine->restore(create_engine(other, sc)->save()), SnapshotError);
  }
  // The engine is unchanged by the refused restores and takes its own snapshot.
  engine->restore(good);
  EXPECT_EQ(engine->observe().time_s, good.time_s);
}

// ---- Determinism: two fresh engines, same inputs, bitwise-equal states. ----
TEST_P(Conformance, DeterministicAcrossInstances) {
  const Scenario sc = base();
  auto a = create_engine(GetParam().engine, sc);
  auto b = create_engine(GetParam().engine, sc);
  for (int i = 0; i < 100000; ++i) {
    const Actuation act{{1e-3 * std::sin(i * 1e-3), 0.0}};
    a->step(act);
    b->step(act);
  }
  const Observation oa = a->observe(), ob = b->observe();
  EXPECT_EQ(oa.state.body_pos_m, ob.state.body_pos_m);
  EXPECT_EQ(oa.state.foot_pos_m, ob.state.foot_pos_m);
  EXPECT_EQ(oa.state.body_vel_m_s, ob.state.body_vel_m_s);
}

TEST_P(Conformance, ReportsItsSettings) {
  const Scenario sc = base();
  auto engine = create_engine(GetParam().engine, sc);
  const auto settings = engine->settings();
  EXPECT_FALSE(settings.empty());
  for (const EngineSetting& s : settings) {
    EXPECT_EQ(s.key.rfind(GetParam().engine + ".", 0), 0u) << s.key << " should start with the engine name";
    EXPECT_FALSE(s.value.empty()) << s.key;
  }
}

// The declared capabilities are what the engine does: a restitution other than 0 is
// accepted exactly when declared, and a single-Coulomb engine offers use_kinetic_mu (and
// uses mu_kinetic with it), a static/kinetic one does not.
TEST_P(Conformance, DeclaredCapabilitiesHold) {
  const EngineCapabilities& caps = find_engine(GetParam().engine)->capabilities;
  Scenario bouncy = base();
  set(bouncy, "restitution", 0.3);
  if (caps.restitution) {
    EXPECT_NO_THROW(create_engine(GetParam().engine, bouncy));
  } else {
    try {
      create_engine(GetParam().engine, bouncy);
      ADD_FAILURE() << "restitution 0.3 accepted though not declared";
    } catch (const ParamError& e) {
      EXPECT_EQ(e.key(), "restitution");
      EXPECT_NE(std::string(e.what()).find(caps.no_restitution_why), std::string::npos) << e.what();
    }
  }
  Scenario kinetic = base();
  set_param(kinetic, GetParam().engine + ".use_kinetic_mu", "1");
  if (caps.friction == FrictionModel::single_coulomb) {
    // Foot alone on the slope with mu_static above tan(phi) and mu_kinetic below it:
    // it holds with the default coefficient and slides with use_kinetic_mu.
    Scenario hold = foot_alone(0.7);
    set(hold, "mu_kinetic", 0.3);
    Scenario slide = hold;
    set_param(slide, GetParam().engine + ".use_kinetic_mu", "1");
    auto a = create_engine(GetParam().engine, hold);
    auto b = create_engine(GetParam().engine, slide);
    double t = 0.0;
    EXPECT_LE(std::abs(slide_distance(*a, hold, 0.005, 0.05, &t)), 1e-6) << "mu_static 0.7 should hold";
    EXPECT_LT(slide_distance(*b, slide, 0.005, 0.05, &t), -1e-3) << "mu_kinetic 0.3 should slide";
  } else {
    EXPECT_THROW(create_engine(GetParam().engine, kinetic), ParamError);
  }
}

TEST_P(Conformance, RejectsUnknownEngineOption) {
  Scenario sc = base();
  set_param(sc, GetParam().engine + ".no_such_setting", "1");
  EXPECT_THROW(create_engine(GetParam().engine, sc), ParamError);
}

}  // namespace
}  // namespace hopslope::testing

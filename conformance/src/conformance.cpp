// The conformance suite: docs/definition.md §7's analytic checks and the cross-engine match,
// run against one engine of an EngineSet with the tolerances it declares.
#include "hopslope/conformance.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <new>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "hopslope/scenario_io.hpp"
#include "hopslope/snapshot.hpp"

namespace hopslope::conformance {
namespace {

Scenario base() { return load_scenario("slope30"); }

void set(Scenario& sc, const char* key, double v) { set_param(sc, key, format_double(v)); }

std::string num(double v) { return format_double(v); }

// Collects a check's measures and failed conditions.
class Recorder {
 public:
  explicit Recorder(const char* name) { r_.name = name; }
  // |value| <= tolerance (a NaN fails).
  void within(const std::string& quantity, double value, double tolerance, const std::string& what = "") {
    const bool ok = std::abs(value) <= tolerance;
    r_.measures.push_back({quantity, value, tolerance, ok});
    if (!ok) fail(quantity + " = " + num(value) + ", |.| > tolerance " + num(tolerance) + (what.empty() ? "" : " (" + what + ")"));
  }
  // A condition; false adds `why` to the failures.
  bool require(bool condition, const std::string& why) {
    if (!condition) fail(why);
    return condition;
  }
  void fail(const std::string& why) { r_.failures.push_back(why); }
  void skip(const std::string& why) { r_.skipped = why; }
  CheckResult take() { return std::move(r_); }

 private:
  CheckResult r_;
};

// The engine under test for `sc`, with the target's settings (Target::settings) put in.
std::unique_ptr<Engine> create(const Target& t, Scenario sc) {
  for (const auto& [key, value] : t.settings) set_param(sc, key, value);
  return t.engines->create(t.engine, make_model(sc));
}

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

CheckResult free_flight_com(const Target& t) {
  Recorder rec("FreeFlightCentreOfMassOnTheParabola");
  const Scenario sc = free_flight();
  auto engine = create(t, sc);
  const auto n = std::llround(sc.sim.duration_s / sc.sim.dt_s);
  const Series s = record(*engine, n);
  const Vec3 c0 = com_pos(sc.hopper, s.obs.front().state);
  double worst = 0.0;
  for (const Observation& o : s.obs) {
    if (!rec.require(o.phase == ContactPhase::flight, "contact at t = " + num(o.time_s) + " s in free flight")) return rec.take();
    const double tt = o.time_s;
    const Vec3 exact = c0 + Vec3{0.0, 0.0, -0.5 * sc.sim.gravity_m_s2 * tt * tt};
    worst = std::max(worst, (com_pos(sc.hopper, o.state) - exact).norm());
  }
  rec.within("flight_com_error_m", worst, t.tol.flight_com_m, "worst |com - parabola| over 0.2 s");
  return rec.take();
}

CheckResult free_flight_spring(const Target& t) {
  Recorder rec("FreeFlightSpringFrequencyAndEnergy");
  const Scenario sc = free_flight();
  auto engine = create(t, sc);
  const auto n = std::llround(sc.sim.duration_s / sc.sim.dt_s);
  const Series s = record(*engine, n);
  const HopperDef& h = sc.hopper;
  // Upward crossings of |d| − d0 through zero, linearly interpolated.
  std::vector<double> crossings;
  for (std::size_t i = 1; i < s.obs.size(); ++i) {
    const double a = (s.obs[i - 1].state.body_pos_m - s.obs[i - 1].state.foot_pos_m).norm() - h.rest_length_m;
    const double b = (s.obs[i].state.body_pos_m - s.obs[i].state.foot_pos_m).norm() - h.rest_length_m;
    if (a < 0.0 && b >= 0.0) crossings.push_back(s.obs[i - 1].time_s + (s.obs[i].time_s - s.obs[i - 1].time_s) * (-a / (b - a)));
  }
  if (!rec.require(crossings.size() >= 5u, "only " + std::to_string(crossings.size()) + " leg oscillations in 0.2 s (need 5)"))
    return rec.take();
  const double measured = 2.0 * std::numbers::pi * static_cast<double>(crossings.size() - 1) /
                          (crossings.back() - crossings.front());
  const double exact = std::sqrt(h.spring_k_N_per_m * (h.body_mass_kg + h.foot_mass_kg) / (h.body_mass_kg * h.foot_mass_kg));
  rec.within("spring_omega_rel_error", measured / exact - 1.0, t.tol.spring_omega_rel,
             "omega " + num(measured) + " vs " + num(exact) + " rad/s");

  const double e0 = mechanical_energy_J(h, sc.sim.gravity_m_s2, s.obs.front().state);
  double worst = 0.0;
  for (const Observation& o : s.obs) worst = std::max(worst, std::abs(mechanical_energy_J(h, sc.sim.gravity_m_s2, o.state) - e0));
  // Relative to the energy that moves: the oscillation's plus the fall's kinetic energy.
  const double scale = 0.5 * h.spring_k_N_per_m * 0.01 * 0.01 +
                       0.5 * (h.body_mass_kg + h.foot_mass_kg) * std::pow(sc.sim.gravity_m_s2 * sc.sim.duration_s, 2);
  rec.within("flight_energy_rel_error", worst / scale, t.tol.flight_energy_rel, "worst |E - E0| over the energy scale");
  return rec.take();
}

// ---- Drop on flat ground. ----
CheckResult flat_drop(const Target& t) {
  Recorder rec("FlatDropTouchdownTimeAndStanceDuration");
  Scenario sc = base();
  set(sc, "slope_deg", 0.0);
  set(sc, "tilt_deg", 0.0);
  set(sc, "drop_height_m", 0.2);
  auto engine = create(t, sc);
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
  if (!rec.require(t_td > 0.0, "no touchdown within 0.4 s")) return rec.take();
  if (!rec.require(t_lo > t_td, "no liftoff within 0.4 s")) return rec.take();
  const double td_exact = std::sqrt(2.0 * (sc.initial.drop_height_m - h.foot_radius_m) / g);
  rec.within("touchdown_time_error_s", t_td - td_exact, t.tol.touchdown_time_s, "touchdown at " + num(t_td) + " s");

  // Body on the pinned spring: u = z_b − z_eq, z_eq = d0 − m_b g/k measured from the
  // foot; u0 = m_b g/k, u̇0 = −v; the foot lifts when the spring pulls up more than its
  // weight, u = (m_b + m_f) g/k.
  const double w = std::sqrt(h.spring_k_N_per_m / h.body_mass_kg);
  const double v = g * td_exact;
  const double u0 = h.body_mass_kg * g / h.spring_k_N_per_m;
  const double u_lo = (h.body_mass_kg + h.foot_mass_kg) * g / h.spring_k_N_per_m;
  auto u = [&](double tt) { return u0 * std::cos(w * tt) - (v / w) * std::sin(w * tt); };
  // After the first minimum (t = quarter period or so) u rises through u_lo once.
  double lo = std::numbers::pi / (2.0 * w), hi = 2.0 * std::numbers::pi / w;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (u(mid) < u_lo ? lo : hi) = mid;
  }
  const double stance_exact = 0.5 * (lo + hi);
  rec.within("stance_duration_rel_error", (t_lo - t_td) / stance_exact - 1.0, t.tol.stance_duration_rel,
             "stance " + num(t_lo - t_td) + " s vs analytic " + num(stance_exact) + " s");
  return rec.take();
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

// Foot displacement along the slope tangent over `seconds`, after it settles; `in_stance`
// says whether it was still on the slope at the end.
double slide_distance(Engine& engine, const Scenario& sc, double settle_s, double seconds, bool* in_stance) {
  const Slope sl = Slope::from_degrees(sc.ground.slope_deg);
  const auto n_settle = std::llround(settle_s / sc.sim.dt_s);
  for (long long i = 0; i < n_settle; ++i) engine.step({});
  const Observation a = engine.observe();
  const auto n = std::llround(seconds / sc.sim.dt_s);
  for (long long i = 0; i < n; ++i) engine.step({});
  const Observation b = engine.observe();
  *in_stance = b.phase == ContactPhase::stance;
  return sl.tangent.dot(b.state.foot_pos_m - a.state.foot_pos_m);
}

CheckResult foot_holds(const Target& t) {
  Recorder rec("FootHoldsWhenMuAtLeastTanPhi");
  const Scenario sc = foot_alone(0.7);  // tan 30° = 0.577
  auto engine = create(t, sc);
  bool in_stance = false;
  const double slip = slide_distance(*engine, sc, 0.005, 0.1, &in_stance);
  rec.require(in_stance, "the foot left the slope");
  rec.within("hold_slip_m", slip, t.tol.hold_slip_m, "slip along the slope in 0.1 s at mu = 0.7");
  return rec.take();
}

CheckResult foot_slides(const Target& t) {
  Recorder rec("FootSlidesAtTheCoulombAcceleration");
  const double mu = 0.3;
  const Scenario sc = foot_alone(mu);
  auto engine = create(t, sc);
  const double phi = deg_to_rad(sc.ground.slope_deg);
  const double a_exact = sc.sim.gravity_m_s2 * (std::sin(phi) - mu * std::cos(phi));
  // Velocity along the slope at two times, so that the start of the slide does not matter.
  const Slope sl = Slope::from_degrees(sc.ground.slope_deg);
  for (long long i = 0; i < std::llround(0.01 / sc.sim.dt_s); ++i) engine->step({});
  const Observation a = engine->observe();
  for (long long i = 0; i < std::llround(0.1 / sc.sim.dt_s); ++i) engine->step({});
  const Observation b = engine->observe();
  if (!rec.require(b.phase == ContactPhase::stance, "the foot left the slope")) return rec.take();
  const double accel = -(sl.tangent.dot(b.state.foot_vel_m_s) - sl.tangent.dot(a.state.foot_vel_m_s)) / (b.time_s - a.time_s);
  rec.within("slide_accel_rel_error", accel / a_exact - 1.0, t.tol.slide_accel_rel,
             "downhill accel " + num(accel) + " vs " + num(a_exact) + " m/s^2");
  return rec.take();
}

CheckResult foot_landing(const Target& t) {
  Recorder rec("FootLandingInsideTheConeStopsWhereItLands");
  const double tan_phi = std::tan(deg_to_rad(base().ground.slope_deg));
  if (!rec.require(0.6 > tan_phi, "both landings must be inside the friction cone")) return rec.take();
  const FootLanding a = land_foot_on_slope(*t.engines, t.engine, 0.6, t.settings);
  const FootLanding b = land_foot_on_slope(*t.engines, t.engine, 0.8, t.settings);
  for (const FootLanding* l : {&a, &b}) {
    const std::string mu = l == &a ? "0.6" : "0.8";
    if (!rec.require(l->touchdown_s >= 0.0, "the foot never landed (mu = " + mu + ")")) return rec.take();
    rec.require(l->stayed_in_stance, "the foot left the slope after landing (mu = " + mu + ")");
  }
  rec.within("landing_moved_after_touchdown_m", std::max(a.moved_after_touchdown_m, b.moved_after_touchdown_m),
             t.tol.landing_stop_m, "moved along the slope after its touchdown sample, worst of mu = 0.6 and 0.8");
  rec.within("landing_mu_shift_m", b.rest_along_m - a.rest_along_m, t.tol.landing_mu_shift_m,
             "rest point at mu = 0.8 minus mu = 0.6");
  return rec.take();
}

// ---- slope30: every engine matches core until the first touchdown. ----
// Steps the engine and core side by side until either touches down; the worst position gap.
double worst_gap_before_touchdown(const Target& t, const char* core_integrator, long long* steps_out) {
  const Scenario sc = base();
  auto engine = create(t, sc);
  Scenario core_sc = sc;
  set_param(core_sc, "integrator", core_integrator);
  auto core = t.engines->create("core", make_model(core_sc));
  double worst = 0.0;
  long long steps = 0;
  for (; steps < 200000; ++steps) {
    const Observation a = engine->observe();
    const Observation b = core->observe();
    if (a.phase == ContactPhase::stance || b.phase == ContactPhase::stance) break;
    worst = std::max({worst, (a.state.body_pos_m - b.state.body_pos_m).norm(), (a.state.foot_pos_m - b.state.foot_pos_m).norm()});
    engine->step({});
    core->step({});
  }
  *steps_out = steps;
  return worst;
}

CheckResult matches_core_same_integrator(const Target& t) {
  Recorder rec("MatchesCoreWithTheSameIntegratorBeforeFirstTouchdown");
  long long steps = 0;
  const char* integrator = to_string(t.engines->find(t.engine)->capabilities.integrator);
  const double worst = worst_gap_before_touchdown(t, integrator, &steps);
  rec.require(steps > 60000, "touchdown came too early (after " + std::to_string(steps) + " samples)");
  rec.within("pre_touchdown_vs_core_same_integrator_m", worst, t.tol.pre_touchdown_same_integrator_m,
             std::string("against core with integrator ") + integrator);
  return rec.take();
}

CheckResult matches_core(const Target& t) {
  Recorder rec("MatchesCoreBeforeFirstTouchdown");
  long long steps = 0;
  const double worst = worst_gap_before_touchdown(t, "paper_eq1", &steps);
  rec.require(steps > 60000, "touchdown came too early (after " + std::to_string(steps) + " samples)");
  rec.within("pre_touchdown_vs_core_m", worst, t.tol.pre_touchdown_vs_core_m, "against core with paper_eq1");
  return rec.take();
}

// ---- save/restore: the same steps after a restore give the same states. ----
CheckResult save_restore(const Target& t) {
  Recorder rec("SaveRestoreRepeatsTheRun");
  Scenario sc = base();
  auto engine = create(t, sc);
  // Into the first stance, where the contact state matters.
  for (int i = 0; i < 70000; ++i) engine->step({});
  const EngineSnapshot snap = engine->save();
  const Actuation act{Vec3{0.01, 0.0, 0.0}};
  for (int i = 0; i < 5000; ++i) engine->step(act);
  const Observation first = engine->observe();
  engine->restore(snap);
  rec.require(engine->observe().time_s == snap.time_s, "time after restore() is not the snapshot's");
  for (int i = 0; i < 5000; ++i) engine->step(act);
  const Observation second = engine->observe();
  rec.within("restore_repeat_body_m", (first.state.body_pos_m - second.state.body_pos_m).norm(), t.tol.restore_repeat_m);
  rec.within("restore_repeat_foot_m", (first.state.foot_pos_m - second.state.foot_pos_m).norm(), t.tol.restore_repeat_m);
  rec.require(first.time_s == second.time_s, "the repeated run ends at another time");
  return rec.take();
}

// ---- One snapshot format: anything else is refused with SnapshotError. ----
CheckResult restore_refuses(const Target& t) {
  Recorder rec("RestoreRefusesABadSnapshot");
  const Scenario sc = base();
  auto engine = create(t, sc);
  for (int i = 0; i < 100; ++i) engine->step({});
  const EngineSnapshot good = engine->save();
  auto refused = [&](const EngineSnapshot& bad, const std::string& what) {
    try {
      engine->restore(bad);
      rec.fail("restore() accepted " + what);
    } catch (const SnapshotError&) {
    } catch (const std::exception& e) {
      rec.fail("restore() of " + what + " threw another error than SnapshotError: " + e.what());
    }
  };
  EngineSnapshot truncated = good;
  if (!truncated.data.empty()) truncated.data.pop_back();
  refused(truncated, "a truncated snapshot");
  EngineSnapshot padded = good;
  padded.data.push_back(0.0);
  refused(padded, "a padded snapshot");
  EngineSnapshot late = good;
  late.time_s += sc.sim.dt_s;
  refused(late, "a snapshot with an inconsistent time");
  refused(EngineSnapshot{}, "an empty snapshot");
  // Another engine's snapshot (core's for any other engine, bullet's for core).
  const char* other = t.engine == "core" ? "bullet" : "core";
  if (t.engines->find(other) != nullptr) refused(t.engines->create(other, make_model(sc))->save(), std::string("engine ") + other + "'s snapshot");
  // The engine is unchanged by the refused restores and takes its own snapshot.
  engine->restore(good);
  rec.require(engine->observe().time_s == good.time_s, "after the refusals, restore() of its own snapshot did not restore its time");
  return rec.take();
}

// ---- Determinism: two fresh engines, same inputs, bitwise-equal states. ----
CheckResult deterministic(const Target& t) {
  Recorder rec("DeterministicAcrossInstances");
  const Scenario sc = base();
  auto a = create(t, sc);
  auto b = create(t, sc);
  for (int i = 0; i < 100000; ++i) {
    const Actuation act{Vec3{1e-3 * std::sin(i * 1e-3), 0.0, 0.0}};
    a->step(act);
    b->step(act);
  }
  const Observation oa = a->observe(), ob = b->observe();
  const bool same = oa.state.body_pos_m == ob.state.body_pos_m && oa.state.foot_pos_m == ob.state.foot_pos_m &&
                    oa.state.body_vel_m_s == ob.state.body_vel_m_s;
  rec.within("instance_difference_m", std::max((oa.state.body_pos_m - ob.state.body_pos_m).norm(),
                                               (oa.state.foot_pos_m - ob.state.foot_pos_m).norm()),
             0.0, "two instances after 100000 samples");
  rec.require(same, "two instances with the same inputs differ (bitwise) after 100000 samples");
  return rec.take();
}

CheckResult reports_settings(const Target& t) {
  Recorder rec("ReportsItsSettings");
  auto engine = create(t, base());
  const auto settings = engine->settings();
  rec.require(!settings.empty(), "settings() is empty");
  for (const EngineSetting& s : settings) {
    rec.require(s.key.rfind(t.engine + ".", 0) == 0, s.key + " should start with '" + t.engine + ".'");
    rec.require(!s.value.empty(), s.key + " has no value");
  }
  return rec.take();
}

// The declared capabilities are what the engine does: a restitution other than 0 is
// accepted exactly when declared, and a single-Coulomb engine offers use_kinetic_mu (and
// uses mu_kinetic with it), a static/kinetic one does not.
CheckResult declared_capabilities(const Target& t) {
  Recorder rec("DeclaredCapabilitiesHold");
  const EngineCapabilities& caps = t.engines->find(t.engine)->capabilities;
  Scenario bouncy = base();
  set(bouncy, "restitution", 0.3);
  if (caps.restitution) {
    try {
      create(t, bouncy);
    } catch (const ParamError& e) {
      rec.fail(std::string("restitution 0.3 refused though declared: ") + e.what());
    }
  } else {
    try {
      create(t, bouncy);
      rec.fail("restitution 0.3 accepted though not declared");
    } catch (const ParamError& e) {
      rec.require(e.key() == "restitution", "refused with key '" + e.key() + "', not 'restitution'");
      const char* why = caps.no_restitution_why == nullptr ? "" : caps.no_restitution_why;
      rec.require(std::string(e.what()).find(why) != std::string::npos,
                  std::string("the refusal does not give the declared reason: ") + e.what());
    }
  }
  Scenario kinetic = base();
  set_param(kinetic, t.engine + ".use_kinetic_mu", "1");
  if (caps.friction == FrictionModel::single_coulomb) {
    // Foot alone on the slope with mu_static above tan(phi) and mu_kinetic below it:
    // it holds with the default coefficient and slides with use_kinetic_mu.
    Scenario hold = foot_alone(0.7);
    set(hold, "mu_kinetic", 0.3);
    Scenario slide = hold;
    set_param(slide, t.engine + ".use_kinetic_mu", "1");
    auto a = create(t, hold);
    auto b = create(t, slide);
    bool in_stance = false;
    rec.within("hold_with_mu_static_m", slide_distance(*a, hold, 0.005, 0.05, &in_stance), 1e-6,
               "mu_static 0.7 should hold");
    const double slid = slide_distance(*b, slide, 0.005, 0.05, &in_stance);
    rec.require(slid < -1e-3, "mu_kinetic 0.3 with use_kinetic_mu should slide more than 1 mm downhill in 0.05 s; moved " +
                                  num(slid) + " m");
  } else {
    try {
      create(t, kinetic);
      rec.fail(t.engine + ".use_kinetic_mu accepted by an engine that declares static and kinetic friction");
    } catch (const ParamError&) {
    }
  }
  return rec.take();
}

CheckResult rejects_unknown_option(const Target& t) {
  Recorder rec("RejectsUnknownEngineOption");
  Scenario sc = base();
  set_param(sc, t.engine + ".no_such_setting", "1");
  try {
    create(t, sc);
    rec.fail(t.engine + ".no_such_setting=1 was accepted");
  } catch (const ParamError&) {
  }
  return rec.take();
}


// ---- In space: engines with a 3-D scene (EngineCapabilities::three_d). ----
// The fall line of the slope in these checks is at this heading: along neither x nor y.
constexpr double kHeadingDeg = 30.0;

// True (and the check skipped, saying why) if the engine has no 3-D scene.
bool skip_unless_3d(const Target& t, Recorder& rec) {
  const EngineInfo* info = t.engines->find(t.engine);
  if (info != nullptr && info->capabilities.three_d) return false;
  rec.skip("engine '" + t.engine + "' has no 3-D scene (EngineCapabilities::three_d is false): the check in space does not apply");
  return true;
}

Slope slope_of(const Scenario& sc) { return Slope::from_degrees(sc.ground.slope_deg, sc.ground.slope_heading_deg); }

// The angle between two vectors, degrees (0 for a zero vector: the caller checks sizes).
double angle_deg(const Vec3& a, const Vec3& b) { return rad_to_deg(std::atan2(a.cross(b).norm(), a.dot(b))); }

// The part of v in the slope's plane.
Vec3 in_plane(const Slope& sl, const Vec3& v) { return v - sl.normal.dot(v) * sl.normal; }

// The hopper thrown off a slope whose fall line is at kHeadingDeg: the leg starts 4 cm
// compressed, leaning 20° at azimuth 250° (19° from the slope normal, inside the friction
// cone of mu 0.9 and of its pyramid), with the foot resting 1 µm above the slope; the spring
// launches it with a velocity along the fall line, across it and up.
Scenario launch_in_space() {
  Scenario sc = base();
  set(sc, "slope_heading_deg", kHeadingDeg);
  set(sc, "tilt_deg", 20.0);
  set(sc, "tilt_azimuth_deg", 250.0);
  set(sc, "leg_stretch_m", -0.04);
  set(sc, "mu_static", 0.9);
  set(sc, "mu_kinetic", 0.9);
  set(sc, "drop_height_m", sc.hopper.foot_radius_m / std::cos(deg_to_rad(sc.ground.slope_deg)) + 1e-6);
  return sc;
}

CheckResult free_flight_3d(const Target& t) {
  Recorder rec("FreeFlightInSpaceCentreOfMassOnTheParabola");
  if (skip_unless_3d(t, rec)) return rec.take();
  const Scenario sc = launch_in_space();
  auto engine = create(t, sc);
  const Slope sl = slope_of(sc);
  const HopperDef& h = sc.hopper;
  const double g = sc.sim.gravity_m_s2;
  // The launch: stance, then the foot in flight 1 mm clear of the slope (within 0.1 s).
  bool touched = false, launched = false;
  const auto n_launch = std::llround(0.1 / sc.sim.dt_s);
  for (long long i = 0; i < n_launch && !launched; ++i) {
    engine->step({});
    const Observation o = engine->observe();
    touched = touched || o.phase == ContactPhase::stance;
    launched = touched && o.phase == ContactPhase::flight && sl.clearance(o.state.foot_pos_m, h.foot_radius_m) > 1e-3;
  }
  if (!rec.require(touched, "the foot never touched the slope: no launch")) return rec.take();
  if (!rec.require(launched, "the hopper did not leave the slope within 0.1 s")) return rec.take();
  const Observation o0 = engine->observe();
  const Vec3 c0 = com_pos(h, o0.state), v0 = com_vel(h, o0.state);
  // In space: the centre of mass moves along the fall line's heading, across it and up.
  if (!rec.require(std::abs(sl.along_h(v0)) > 0.1 && std::abs(sl.across_h(v0)) > 0.1 && z_of(v0) > 0.1,
                   "the launch velocity is not in space: along " + num(sl.along_h(v0)) + ", across " +
                       num(sl.across_h(v0)) + ", up " + num(z_of(v0)) + " m/s (each must exceed 0.1)"))
    return rec.take();
  Vec3 worst = Vec3::Zero();
  const auto n = std::llround(0.2 / sc.sim.dt_s);
  for (long long i = 0; i < n; ++i) {
    engine->step({});
    const Observation o = engine->observe();
    if (!rec.require(o.phase == ContactPhase::flight && !engine->contact().body_touched_ground,
                     "contact at t = " + num(o.time_s) + " s in the flight"))
      return rec.take();
    const double tt = o.time_s - o0.time_s;
    const Vec3 exact = c0 + tt * v0 + Vec3{0.0, 0.0, -0.5 * g * tt * tt};
    worst = worst.cwiseMax((com_pos(h, o.state) - exact).cwiseAbs());
  }
  const std::string what = "worst over 0.2 s after the launch, launched at (" + num(x_of(v0)) + ", " + num(y_of(v0)) + ", " +
                           num(z_of(v0)) + ") m/s";
  rec.within("flight3d_com_error_x_m", x_of(worst), t.tol.flight_com_m, what);
  rec.within("flight3d_com_error_y_m", y_of(worst), t.tol.flight_com_m, what);
  rec.within("flight3d_com_error_z_m", z_of(worst), t.tol.flight_com_m, what);
  return rec.take();
}

// The foot alone (foot_alone()) on the slope with its fall line at kHeadingDeg.
Scenario foot_alone_in_space(double mu, double clearance_m = 1e-6) {
  Scenario sc = foot_alone(mu, clearance_m);
  set(sc, "slope_heading_deg", kHeadingDeg);
  return sc;
}

CheckResult cone_hold_3d(const Target& t) {
  Recorder rec("FootSticksInsideTheConeInEveryDirection");
  if (skip_unless_3d(t, rec)) return rec.take();
  const double mu = 0.6, load_share = 0.8;
  const int directions = 16;
  const Scenario sc = foot_alone_in_space(mu);
  auto engine = create(t, sc);
  const Slope sl = slope_of(sc);
  const HopperDef& h = sc.hopper;
  const double g = sc.sim.gravity_m_s2;
  // At rest first (mu 0.6 > tan 30°: gravity alone does not move it).
  for (long long i = 0; i < std::llround(0.005 / sc.sim.dt_s); ++i) engine->step({});
  if (!rec.require(engine->observe().phase == ContactPhase::stance, "the foot is not resting on the slope after 5 ms")) return rec.take();
  const EngineSnapshot rest = engine->save();
  const Vec3 p0 = engine->observe().state.foot_pos_m;
  const double normal = h.foot_mass_kg * g * std::cos(sl.phi_rad);
  const Vec3 gravity_t = -(h.foot_mass_kg * g * std::sin(sl.phi_rad)) * sl.tangent;  // gravity's part in the plane
  const auto n = std::llround(0.02 / sc.sim.dt_s);
  double worst = 0.0, worst_theta = 0.0;
  for (int k = 0; k < directions; ++k) {
    // The net tangential load (gravity plus pull) at theta from downhill toward `across`.
    const double theta = 2.0 * std::numbers::pi * k / directions;
    const Vec3 load = (load_share * mu * normal) * (std::cos(theta) * -sl.tangent + std::sin(theta) * sl.across);
    const Actuation act{-(load - gravity_t)};  // the pair puts −force_on_body_N on the foot
    engine->restore(rest);
    bool stance = true;
    double moved = 0.0;
    for (long long i = 0; i < n; ++i) {
      engine->step(act);
      const Observation o = engine->observe();
      stance = stance && o.phase == ContactPhase::stance;
      moved = std::max(moved, in_plane(sl, o.state.foot_pos_m - p0).norm());
    }
    rec.require(stance, "the foot left the slope under the load at theta = " + num(rad_to_deg(theta)) + " deg");
    if (moved > worst || k == 0) {
      worst = moved;
      worst_theta = rad_to_deg(theta);
    }
  }
  rec.within("cone_hold_displacement_m", worst, t.tol.cone_hold_m,
             "worst over " + std::to_string(directions) + " load directions at 0.8 mu N, 0.02 s each; at theta = " +
                 num(worst_theta) + " deg from downhill");
  return rec.take();
}

}  // namespace

// ---- The foot sliding at an angle to the fall line. ----
SlideMeasure measure_slide(const EngineSet& engines, const std::string& engine_name, double angle_deg_from_downhill,
                           const std::vector<std::pair<std::string, std::string>>& overrides) {
  const double mu = kSlideMu, speed = 0.5;
  Scenario sc = foot_alone_in_space(mu);
  for (const auto& [key, value] : overrides) set_param(sc, key, value);
  auto engine = engines.create(engine_name, make_model(sc));
  const Slope sl = slope_of(sc);
  const HopperDef& h = sc.hopper;
  const double g = sc.sim.gravity_m_s2, dt = sc.sim.dt_s;
  const double beta = deg_to_rad(angle_deg_from_downhill);
  const Vec3 downhill = -sl.tangent;
  const Vec3 v_target = speed * (std::cos(beta) * downhill + std::sin(beta) * sl.across);
  SlideMeasure out;
  // Onto the slope first (5 ms; it starts sliding downhill, mu < tan 30°).
  for (long long i = 0; i < std::llround(0.005 / dt); ++i) engine->step({});
  // The push: 15 ms of a pull in the slope's plane on the foot that drives its tangential
  // velocity to v_target (time constant 0.5 ms, at most 0.25 N).
  for (long long i = 0; i < std::llround(0.015 / dt); ++i) {
    const Vec3 v_t = in_plane(sl, engine->observe().state.foot_vel_m_s);
    Vec3 pull = (h.foot_mass_kg / 5e-4) * (v_target - v_t);
    if (pull.norm() > 0.25) pull *= 0.25 / pull.norm();
    engine->step(Actuation{-pull});
  }
  // Released: 1 ms for the contact to settle, then 2 ms measured.
  for (long long i = 0; i < std::llround(0.001 / dt); ++i) engine->step({});
  const auto n = std::llround(0.002 / dt);
  Observation prev = engine->observe();
  const Observation first = prev;
  Vec3 exact_sum = Vec3::Zero();
  out.in_stance = prev.phase == ContactPhase::stance;
  for (long long i = 0; i < n; ++i) {
    engine->step({});
    const Observation o = engine->observe();
    out.in_stance = out.in_stance && o.phase == ContactPhase::stance;
    out.flight_samples += o.phase == ContactPhase::flight ? 1 : 0;
    out.max_clearance_m = std::max(out.max_clearance_m, sl.clearance(o.state.foot_pos_m, h.foot_radius_m));
    // The exact Coulomb acceleration at the sample's mean velocity.
    const Vec3 v_mid = in_plane(sl, 0.5 * (prev.state.foot_vel_m_s + o.state.foot_vel_m_s));
    const Vec3 v_hat = v_mid / v_mid.norm();
    exact_sum += -(g * std::sin(sl.phi_rad)) * sl.tangent - (mu * g * std::cos(sl.phi_rad)) * v_hat;
    prev = o;
  }
  const Vec3 v_a = in_plane(sl, first.state.foot_vel_m_s), v_b = in_plane(sl, prev.state.foot_vel_m_s);
  const Vec3 v_mean = 0.5 * (v_a + v_b);
  out.speed_m_s = v_mean.norm();
  out.angle_deg = rad_to_deg(std::atan2(sl.across.dot(v_mean), downhill.dot(v_mean)));
  const Vec3 a_meas = (v_b - v_a) / (prev.time_s - first.time_s);
  const Vec3 a_exact = exact_sum / static_cast<double>(n);
  const Vec3 gravity_t = -(g * std::sin(sl.phi_rad)) * sl.tangent;
  // Friction per unit mass, measured and exact (−mu g cos(phi) along the mean −v̂).
  const Vec3 f_meas = a_meas - gravity_t, f_exact = a_exact - gravity_t;
  out.direction_error_deg = angle_deg(f_meas, f_exact);
  // Signed: + when the measured friction is turned from −v̂ toward the slope's normal × −v̂
  // (counter-clockwise seen from above the slope).
  if (sl.normal.dot(f_exact.cross(f_meas)) < 0.0) out.direction_error_deg = -out.direction_error_deg;
  out.decel_rel_error = (a_meas - a_exact).norm() / a_exact.norm();
  out.friction_rel_error = f_meas.norm() / f_exact.norm() - 1.0;
  return out;
}

namespace {

CheckResult slide_3d(const Target& t) {
  Recorder rec("FootSlidesAtAnAngleToTheFallLine");
  if (skip_unless_3d(t, rec)) return rec.take();
  for (double angle : kSlideAnglesDeg) {
    const std::string at = "_at_" + num(angle) + "deg";
    const SlideMeasure m = measure_slide(*t.engines, t.engine, angle, t.settings);
    rec.require(m.in_stance, "the foot left the slope while sliding at " + num(angle) + " deg: " +
                                 std::to_string(m.flight_samples) + " of the 400 measured samples in flight, clearance up to " +
                                 num(m.max_clearance_m) + " m (its measures are taken all the same)");
    // The set-up: sliding at the angle it was pushed to (within 2°), at about 0.5 m/s.
    if (!rec.require(std::abs(m.angle_deg - angle) < 2.0 && m.speed_m_s > 0.4,
                     "the push did not set the slide up: " + num(m.speed_m_s) + " m/s at " + num(m.angle_deg) +
                         " deg from downhill, wanted 0.5 m/s at " + num(angle) + " deg"))
      continue;
    rec.within("slide_direction_error_deg" + at, m.direction_error_deg, t.tol.slide_direction_deg,
               "friction force against the exact -v_hat, sliding at " + num(m.angle_deg) + " deg from downhill");
    rec.within("slide_decel_rel_error" + at, m.decel_rel_error, t.tol.slide_decel_rel,
               "|a - a_Coulomb| / |a_Coulomb|; friction magnitude " + num(m.friction_rel_error) + " rel");
  }
  return rec.take();
}

}  // namespace

// ---- A landing inside the friction cone. ----
// The foot alone falls 5 cm straight down onto the slope: it arrives at about 1 m/s with
// |v_t|/|v_n| = tan φ (0.577 at 30°), so a contact impulse that stops it has the same
// tangential/normal ratio, inside the cone for μ > tan φ. The body hangs 0.4 m above on
// a spring of stiffness 0 and lands much later (0.3 s).
FootLanding land_foot_on_slope(const EngineSet& engines, const std::string& engine_name, double mu,
                               const std::vector<std::pair<std::string, std::string>>& overrides) {
  Scenario sc = foot_alone(mu, 0.05);
  for (const auto& [key, value] : overrides) set_param(sc, key, value);
  auto engine = engines.create(engine_name, make_model(sc));
  const Slope sl = Slope::from_degrees(sc.ground.slope_deg);
  const auto n_fall = std::llround(0.2 / sc.sim.dt_s);
  FootLanding out;
  for (long long i = 0; i < n_fall && engine->observe().phase == ContactPhase::flight; ++i) engine->step({});
  const Observation td = engine->observe();
  if (td.phase != ContactPhase::stance) return out;  // never landed: touchdown_s stays < 0
  out.touchdown_s = td.time_s;
  const double x_td = sl.tangent.dot(td.state.foot_pos_m);
  out.stayed_in_stance = true;
  const auto n_after = std::llround(0.05 / sc.sim.dt_s);
  for (long long i = 0; i < n_after; ++i) {
    engine->step({});
    const Observation o = engine->observe();
    out.stayed_in_stance = out.stayed_in_stance && o.phase == ContactPhase::stance;
    out.rest_along_m = sl.tangent.dot(o.state.foot_pos_m);
    out.moved_after_touchdown_m = std::max(out.moved_after_touchdown_m, std::abs(out.rest_along_m - x_td));
  }
  return out;
}

Target target_for(const EngineSet& engines, const std::string& engine) {
  const EngineInfo* info = engines.find(engine);
  if (info == nullptr) engines.create(engine, ModelPtr());  // throws, listing the engines
  return {&engines, engine, info->conformance, {}};
}

const std::vector<Check>& checks() {
  static const std::vector<Check> all{
      {"FreeFlightCentreOfMassOnTheParabola", "free flight: centre of mass on the exact parabola for 0.2 s", &free_flight_com},
      {"FreeFlightSpringFrequencyAndEnergy", "free flight: leg oscillation frequency and mechanical energy", &free_flight_spring},
      {"FlatDropTouchdownTimeAndStanceDuration", "drop on flat ground: touchdown time and stance duration", &flat_drop},
      {"FootHoldsWhenMuAtLeastTanPhi", "foot alone on the slope, mu 0.7 > tan 30 deg: it holds", &foot_holds},
      {"FootSlidesAtTheCoulombAcceleration", "foot alone on the slope, mu 0.3: Coulomb sliding acceleration", &foot_slides},
      {"FootLandingInsideTheConeStopsWhereItLands", "foot lands inside the friction cone: stops, rest point independent of mu",
       &foot_landing},
      {"MatchesCoreWithTheSameIntegratorBeforeFirstTouchdown", "slope30: matches core (same integrator) before touchdown",
       &matches_core_same_integrator},
      {"MatchesCoreBeforeFirstTouchdown", "slope30: matches core (paper eq. 1) before touchdown", &matches_core},
      {"SaveRestoreRepeatsTheRun", "save(), 5000 steps, restore(), the same steps: the same states", &save_restore},
      {"RestoreRefusesABadSnapshot", "restore() refuses a truncated, padded, mistimed, empty or other engine's snapshot",
       &restore_refuses},
      {"DeterministicAcrossInstances", "two instances, same inputs: bitwise-equal states", &deterministic},
      {"ReportsItsSettings", "settings() lists '<engine>.<key>' settings with values", &reports_settings},
      {"DeclaredCapabilitiesHold", "declared restitution and friction model hold", &declared_capabilities},
      {"RejectsUnknownEngineOption", "an unknown '<engine>.<key>' setting is refused", &rejects_unknown_option},
      {"FreeFlightInSpaceCentreOfMassOnTheParabola",
       "in space: thrown off a slope at a 30 deg heading, centre of mass on the exact parabola in x, y, z for 0.2 s",
       &free_flight_3d},
      {"FootSticksInsideTheConeInEveryDirection",
       "in space: the foot resting on a slope at a 30 deg heading sticks under a load of 0.8 mu N in 16 directions",
       &cone_hold_3d},
      {"FootSlidesAtAnAngleToTheFallLine",
       "in space: the foot sliding at 0-135 deg to the fall line: friction direction and deceleration against Coulomb",
       &slide_3d},
  };
  return all;
}

const Check* find_check(const std::string& name) {
  for (const Check& c : checks())
    if (name == c.name) return &c;
  return nullptr;
}

CheckResult run_check(const Check& check, const Target& t) {
  try {
    return check.run(t);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    CheckResult r;
    r.name = check.name;
    r.failures.push_back(std::string("threw: ") + e.what());
    return r;
  }
}

}  // namespace hopslope::conformance

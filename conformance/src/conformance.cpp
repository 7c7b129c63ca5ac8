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
  CheckResult take() { return std::move(r_); }

 private:
  CheckResult r_;
};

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
  auto engine = t.engines->create(t.engine, sc);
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
  auto engine = t.engines->create(t.engine, sc);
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
  auto engine = t.engines->create(t.engine, sc);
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
  auto engine = t.engines->create(t.engine, sc);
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
  auto engine = t.engines->create(t.engine, sc);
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
  const FootLanding a = land_foot_on_slope(*t.engines, t.engine, 0.6);
  const FootLanding b = land_foot_on_slope(*t.engines, t.engine, 0.8);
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
  auto engine = t.engines->create(t.engine, sc);
  Scenario core_sc = sc;
  set_param(core_sc, "integrator", core_integrator);
  auto core = t.engines->create("core", core_sc);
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
  auto engine = t.engines->create(t.engine, sc);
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
  auto engine = t.engines->create(t.engine, sc);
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
  if (t.engines->find(other) != nullptr) refused(t.engines->create(other, sc)->save(), std::string("engine ") + other + "'s snapshot");
  // The engine is unchanged by the refused restores and takes its own snapshot.
  engine->restore(good);
  rec.require(engine->observe().time_s == good.time_s, "after the refusals, restore() of its own snapshot did not restore its time");
  return rec.take();
}

// ---- Determinism: two fresh engines, same inputs, bitwise-equal states. ----
CheckResult deterministic(const Target& t) {
  Recorder rec("DeterministicAcrossInstances");
  const Scenario sc = base();
  auto a = t.engines->create(t.engine, sc);
  auto b = t.engines->create(t.engine, sc);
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
  auto engine = t.engines->create(t.engine, base());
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
      t.engines->create(t.engine, bouncy);
    } catch (const ParamError& e) {
      rec.fail(std::string("restitution 0.3 refused though declared: ") + e.what());
    }
  } else {
    try {
      t.engines->create(t.engine, bouncy);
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
    auto a = t.engines->create(t.engine, hold);
    auto b = t.engines->create(t.engine, slide);
    bool in_stance = false;
    rec.within("hold_with_mu_static_m", slide_distance(*a, hold, 0.005, 0.05, &in_stance), 1e-6,
               "mu_static 0.7 should hold");
    const double slid = slide_distance(*b, slide, 0.005, 0.05, &in_stance);
    rec.require(slid < -1e-3, "mu_kinetic 0.3 with use_kinetic_mu should slide more than 1 mm downhill in 0.05 s; moved " +
                                  num(slid) + " m");
  } else {
    try {
      t.engines->create(t.engine, kinetic);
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
    t.engines->create(t.engine, sc);
    rec.fail(t.engine + ".no_such_setting=1 was accepted");
  } catch (const ParamError&) {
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
  auto engine = engines.create(engine_name, sc);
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
  return {&engines, engine, info->conformance};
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

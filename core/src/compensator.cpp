#include "hopslope/compensator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

namespace hopslope {

ImpactCoefficients impact_coefficients(ImpactModel model, double alpha_rad, Vec2 foot_vel, Vec2 normal,
                                       double restitution, double rest_length_m) {
  // ΔL_impact = (r_f − r_c) × J with r_f − r_c = −(m_b/M)·d and d = d0·(sin α, cos α):
  // ΔL = mu·d0·(ê × v) for the sticking impact, so ΔL/I = (ê × v)/d0 with I = mu·d0².
  const Vec2 e{std::sin(alpha_rad), std::cos(alpha_rad)};
  const Vec2 de{std::cos(alpha_rad), -std::sin(alpha_rad)};  // d ê / d α
  if (model == ImpactModel::sticking) {
    return {cross(e, foot_vel) / rest_length_m, cross(de, foot_vel) / rest_length_m};
  }
  // Eq. (10): J = −m_f(1+e)(n·v)·n, so ΔL/I = (1+e)(n·v)(ê × n)/d0 — the slope enters
  // through ê × n = −sin(α + φ).
  const double vn = normal.dot(foot_vel);
  return {(1.0 + restitution) * vn * cross(e, normal) / rest_length_m,
          (1.0 + restitution) * vn * cross(de, normal) / rest_length_m};
}

double touchdown_angle_eq11(double alpha_d, double alpha0, double flight_time_s, ImpactCoefficients ab) {
  // Eq. (11): α* = [α_d·B − A + α0/T] / [B + 1/T]. With B ≤ 0 the quadratic has no
  // minimum; the only sane answer then is the desired angle itself.
  const double inv_t = 1.0 / std::max(flight_time_s, 1e-9);  // 1/inf = 0: no flight term
  if (!(ab.b_per_s > 0.0)) return alpha_d;
  return (alpha_d * ab.b_per_s - ab.a_rad_s + alpha0 * inv_t) / (ab.b_per_s + inv_t);
}

namespace {
// The compensator's constants as its per-sample functions read them (lanes::CompensatorFrame).
lanes::CompensatorFrame<lanes::ScalarOps> compensator_frame(const HopperDef& h, double gravity_m_s2, const Slope& sl,
                                                            const ControlDef& d, const HopCycle& cy) {
  lanes::CompensatorFrame<lanes::ScalarOps> c{};
  c.reduced_mass_kg = reduced_mass_kg(h);
  c.foot_radius_m = h.foot_radius_m;
  c.mass_kg = h.body_mass_kg + h.foot_mass_kg;
  c.body_mass_kg = h.body_mass_kg;
  c.foot_mass_kg = h.foot_mass_kg;
  c.spring_k_N_per_m = h.spring_k_N_per_m;
  c.rest_length_m = h.rest_length_m;
  c.gravity_m_s2 = gravity_m_s2;
  c.gravity_normal_m_s2 = gravity_m_s2 * z_of(sl.normal);
  c.arrive_early_s = d.arrive_early_s;
  c.min_horizon_s = d.min_horizon_s;
  c.servo_time_s = d.servo_time_s;
  c.max_force_N = h.max_force_N;
  c.gamma_kg_per_s = d.gamma_kg_per_s;
  c.stance_window_s = d.stance_window_s;
  c.friction_c = d.friction_use * d.assumed_mu;
  const lanes::SlopeFrame<double> f = lanes::slope_frame(sl);
  c.nx = f.nx, c.ny = f.ny, c.nz = f.nz, c.tx = f.tx, c.ty = f.ty, c.tz = f.tz, c.ax = f.ax, c.ay = f.ay, c.az = f.az;
  c.bounce_max_s = cy.def().bounce_max_s;
  c.body_radius_m = cy.def().body_radius_m;
  c.tan_fall_tilt = cy.tan_fall_tilt();
  c.flight = control_mode(d.mode).flight;
  c.stance = control_mode(d.mode).stance;
  c.both = control_mode(d.mode).window;
  return c;
}
}  // namespace

double predict_flight_time_s(const Observation& obs, const HopperDef& hopper, double gravity_m_s2, const Slope& slope) {
  const lanes::CompensatorFrame<lanes::ScalarOps> c =
      compensator_frame(hopper, gravity_m_s2, slope, ControlDef{}, HopCycle(HopCycleDef{}));
  return lanes::flight_time_lanes<lanes::ScalarOps, false>(c, lanes::hopper_lane(obs.state));
}

namespace {
// One vertical section of the hopper as a planar state: (horizontal coordinate, z) of the
// leg d = r_b − r_f and its rate, and of the centre of mass's velocity. The fall-line
// section's horizontal coordinate is Slope::along_h (x for a planar slope), the cross
// section's Slope::across_h (y).
struct Section {
  Vec2 d = Vec2::Zero();
  Vec2 dd = Vec2::Zero();
  double angle() const { return atan2_dd(x_of(d), z_of(d)); }              // leg_angle_rad() in it
  double rate() const { return cross(d, dd) / d.dot(d); }                  // leg_rate_rad_s() in it
};
[[gnu::always_inline]] inline Section fall_line_section(const Slope& sl, const HopperState& s) {
  const Vec3 d = s.body_pos_m - s.foot_pos_m;
  const Vec3 dd = s.body_vel_m_s - s.foot_vel_m_s;
  return {Vec2{sl.along_h(d), z_of(d)}, Vec2{sl.along_h(dd), z_of(dd)}};
}
[[gnu::always_inline]] inline Section cross_section(const Slope& sl, const HopperState& s) {
  const Vec3 d = s.body_pos_m - s.foot_pos_m;
  const Vec3 dd = s.body_vel_m_s - s.foot_vel_m_s;
  return {Vec2{sl.across_h(d), z_of(d)}, Vec2{sl.across_h(dd), z_of(dd)}};
}
// A section's (horizontal, z) force, and the force in space from the two sections'.
Vec3 in_space(const Slope& sl, Vec2 along, Vec2 across) {
  return sl.from_h(x_of(along), x_of(across), z_of(along) + z_of(across));
}

// The compensator's hop cycle reads phases with what it believes: hop_cycle_def() of the
// world, with the believed slope and the bounce time of the believed body and spring
// (the same expression as hop_cycle_def's, so by default the same bits).
HopCycleDef believed_cycle_def(const Model& m) {
  HopCycleDef d = hop_cycle_def(m.scenario());
  const HopperDef& h = m.believed_hopper();
  d.bounce_max_s = 0.25 * std::numbers::pi * std::sqrt(h.body_mass_kg / h.spring_k_N_per_m);
  d.slope = m.believed_slope();
  return d;
}
}  // namespace

Compensator::Compensator(ModelPtr model)
    : model_(std::move(model)),
      def_(model_->control()),
      hopper_(model_->believed_hopper()),  // what the robot believes, not the world
      slope_(model_->believed_slope()),
      estimate_slope_(def_.slope_estimator != 0.0),
      gravity_m_s2_(model_->gravity_m_s2()),
      restitution_(model_->ground().restitution),
      control_period_s_(def_.rate_hz > 0.0 ? 1.0 / def_.rate_hz : 0.0),
      three_d_(model_->three_d()),
      cycle_(believed_cycle_def(*model_)),
      frame_(compensator_frame(hopper_, gravity_m_s2_, slope_, def_, cycle_)) {
  // Half a period of the body on the pinned spring: the stance time of an ideal hop,
  // used until the first stance has been measured.
  lane_.predicted_stance_s = std::numbers::pi * std::sqrt(hopper_.body_mass_kg / std::max(hopper_.spring_k_N_per_m, 1e-12));
  tele_.slope_rad = slope_.phi_rad;
  if (estimate_slope_) {
    estimator_ = SlopeEstimator({slope_.phi_rad, deg_to_rad(def_.slope_prior_sigma_deg), def_.foothold_sigma_m, slope_.heading_rad});
    tele_.slope_sigma_rad = estimator_.sigma_rad();
  }
}

Actuation Compensator::update(const Observation& obs) {
  if (def_.mode == ControlMode::none) return {};
  if (control_period_s_ == 0.0) return held_ = control_tick(obs);
  // Zero-order hold at the control rate. The small tolerance keeps the tick
  // schedule from slipping a sample through rounding of t = n·Δt.
  if (!started_ || obs.time_s + 1e-12 >= next_tick_s_) {
    held_ = control_tick(obs);
    next_tick_s_ += control_period_s_;
    if (next_tick_s_ <= obs.time_s) next_tick_s_ = obs.time_s + control_period_s_;
  }
  return held_;
}

const CompensatorTelemetry& Compensator::telemetry() const {
  // The numbers a tick writes live in lane_ (shared with the sweep's lanes).
  tele_.alpha_target_rad = lane_.alpha_target_rad;
  tele_.pre_couple_N_m = lane_.pre_couple_N_m;
  tele_.stance_ticks = static_cast<long long>(lane_.stance_ticks);
  tele_.cone_scaled_ticks = static_cast<long long>(lane_.cone_scaled_ticks);
  tele_.cone_zeroed_ticks = static_cast<long long>(lane_.cone_zeroed_ticks);
  tele_.force_limited_ticks = static_cast<long long>(lane_.force_limited_ticks);
  tele_.friction_scale = lane_.friction_scale;
  return tele_;
}

Actuation Compensator::control_tick(const Observation& obs) {
  // The hop cycle decides what a contact is: a bounce (a contact too short to carry the
  // body) neither ends the flight nor predicts the next stance; the flight's plan of
  // eq. (11) and its servo go on as if the foot had not touched.
  const bool first = !started_;
  started_ = true;
  const HopEvent event = cycle_.update(obs);
  // The estimator sees the same observations and events; a new estimate (at a liftoff)
  // is in place before that liftoff's flight is planned.
  if (estimate_slope_) {
    if (estimator_.update(obs, event, cycle_.in_contact())) {
      slope_ = Slope::from_degrees(rad_to_deg(estimator_.phi_rad()), rad_to_deg(slope_.heading_rad));
      frame_ = compensator_frame(hopper_, gravity_m_s2_, slope_, def_, cycle_);
      tele_.slope_rad = slope_.phi_rad;
      tele_.slope_sigma_rad = estimator_.sigma_rad();
    }
    tele_.footholds = estimator_.footholds();
  }
  switch (event) {
    case HopEvent::touchdown:
      lane_.touchdown_time_s = obs.time_s;
      lane_.window_started = false;
      lane_.pre_couple_N_m = 0.0;
      break;
    case HopEvent::liftoff:
      // The stance that ended predicts the next one.
      lane_.predicted_stance_s = cycle_.last_contact_s();
      begin_flight(obs);
      break;
    case HopEvent::bounce:
      ++tele_.bounces;
      lane_.window_started = false;
      lane_.pre_couple_N_m = 0.0;
      break;
    default:
      break;
  }
  if (first) {
    if (cycle_.in_contact()) lane_.touchdown_time_s = obs.time_s;
    else begin_flight(obs);
  }
  if (!cycle_.in_contact()) return flight_command(obs);
  return stance_command(obs);
}

void Compensator::begin_flight(const Observation& obs) {
  ++tele_.flights;
  const Section along = fall_line_section(slope_, obs.state);
  const double alpha0 = along.angle();
  const double t_flight =
      std::max(lanes::flight_time_lanes<lanes::ScalarOps, false>(frame_, lanes::hopper_lane(obs.state)),
               def_.min_horizon_s);
  // The foot's velocity at the predicted touchdown: ballistic at the centre of mass's velocity.
  const Vec3 v_com = com_vel(hopper_, obs.state);
  const Vec2 v_td{slope_.along_h(v_com), z_of(v_com) + -gravity_m_s2_ * t_flight};
  const double alpha_d = deg_to_rad(def_.touchdown_angle_deg);
  tele_.alpha0_rad = alpha0;
  tele_.flight_time_s = t_flight;
  tele_.ab = impact_coefficients(def_.impact_model, alpha_d, v_td, fall_line_normal(slope_), restitution_,
                                 hopper_.rest_length_m);
  // The weight scales 1/T, i.e. divides the flight time seen by eq. (11).
  const double t_eff = def_.eq11_flight_weight > 0.0 ? t_flight / def_.eq11_flight_weight : 1e300;
  lane_.alpha_target_rad = touchdown_angle_eq11(alpha_d, alpha0, t_eff, tele_.ab);
  if (three_d_) {
    // The cross section: the slope is level in it, and the leg should land upright (0).
    const Section across = cross_section(slope_, obs.state);
    const Vec2 v_td_c{slope_.across_h(v_com), z_of(v_td)};
    tele_.alpha0_across_rad = across.angle();
    tele_.ab_across = impact_coefficients(def_.impact_model, 0.0, v_td_c, Vec2{0.0, 1.0}, restitution_,
                                          hopper_.rest_length_m);
    tele_.alpha_target_across_rad = touchdown_angle_eq11(0.0, tele_.alpha0_across_rad, t_eff, tele_.ab_across);
  }
}

namespace {
// The rate servo of eqs. (7)–(8) in one section: the couple that turns the section's leg
// angle toward `target` over t_rem, as a force across the section's leg.
[[gnu::always_inline]] inline Vec2 section_servo(const Section& sec, double target_rad, double t_rem_s, double reduced_mass, double servo_time_s) {
  const double omega_cmd = (target_rad - sec.angle()) / t_rem_s;
  const double inertia = reduced_mass * sec.d.dot(sec.d);
  const double couple = inertia * (omega_cmd - sec.rate()) / servo_time_s;
  return (couple / sec.d.norm()) * leg_normal(sec.d);
}
}  // namespace

Actuation Compensator::flight_command(const Observation& obs) {
  if (!control_mode(def_.mode).flight) return {};
  // Step 1, eqs. (7)–(8): the spin rate that reaches alpha_d*, ω0 = (α* − α)/T,
  // recomputed every tick over the remaining time (a shrinking horizon), and a rate
  // servo that realises it with the hip couple. T ends arrive_early_s before the
  // predicted touchdown: eq. (8) taken literally lands the leg still spinning at ω0,
  // and that spin becomes a tipping rate in stance.
  const HopperState& s = obs.state;
  const lanes::HopperLane<lanes::ScalarOps> hs = lanes::hopper_lane(s);
  const double t_rem = lanes::flight_horizon_lanes<lanes::ScalarOps, false>(frame_, hs);
  if (!three_d_) {
    const lanes::ForceLane<lanes::ScalarOps> f = lanes::flight_servo_lanes<lanes::ScalarOps>(
        frame_, hs, lane_.alpha_target_rad, t_rem, fall_line_section(slope_, s).angle());
    return limit(Vec3{f.x, f.y, f.z});
  }
  const double mu = reduced_mass_kg(hopper_);
  const Vec2 f_along = section_servo(fall_line_section(slope_, s), lane_.alpha_target_rad, t_rem, mu, def_.servo_time_s);
  const Vec2 f_across =
      section_servo(cross_section(slope_, s), tele_.alpha_target_across_rad, t_rem, mu, def_.servo_time_s);
  return limit(in_space(slope_, f_along, f_across));
}

Actuation Compensator::stance_command(const Observation& obs) {
  if (!control_mode(def_.mode).stance) return {};
  const HopperState& s = obs.state;
  if (control_mode(def_.mode).window) {
    // Step 2, eqs. (12)–(13): over the last t_s of the predicted stance, a constant
    // couple τ = ΔL_pre/t_s with ΔL_pre = −L⁻ − ΔL_impact(next landing): cancel the
    // present spin and pre-load the opposite of the next impact's angular impulse — in
    // each section.
    const double since_td = obs.time_s - lane_.touchdown_time_s;
    const double mu = reduced_mass_kg(hopper_);
    const Section along = fall_line_section(slope_, s);
    if (!lane_.window_started && since_td >= lane_.predicted_stance_s - def_.stance_window_s) {
      lane_.window_started = true;
      const double l_now = mu * cross(along.d, along.dd);
      const double inertia0 = mu * hopper_.rest_length_m * hopper_.rest_length_m;
      // The next landing's impact is estimated as this flight's: A at alpha_d for the
      // touchdown velocity predicted at liftoff (the estimate eq. (11) used), so it
      // depends on the compensator's model alone, not on how the foot bounced.
      const double dl_impact = inertia0 * tele_.ab.a_rad_s;
      lane_.pre_couple_N_m = (-l_now - dl_impact) / def_.stance_window_s;
      if (three_d_) {
        const Section across = cross_section(slope_, s);
        tele_.pre_couple_across_N_m =
            (-(mu * cross(across.d, across.dd)) - inertia0 * tele_.ab_across.a_rad_s) / def_.stance_window_s;
      }
    }
  }
  lane_.stance_ticks = lane_.stance_ticks + 1.0;
  // Eq. (14) (lanes::eq14_lanes()); in space the horizontal velocity as a vector. With
  // step 2's window open, plus its couple across the leg in each section.
  const bool pre = control_mode(def_.mode).window && lane_.window_started;
  if (!three_d_) {
    const lanes::ForceLane<lanes::ScalarOps> f =
        lanes::stance_push_lanes<lanes::ScalarOps>(frame_, lanes::hopper_lane(s), lane_.pre_couple_N_m, pre);
    return limit(within_friction_cone(s, Vec3{f.x, f.y, f.z}));
  }
  const lanes::ForceLane<lanes::ScalarOps> push = lanes::eq14_lanes<lanes::ScalarOps>(frame_, lanes::hopper_lane(s));
  Vec3 force{push.x, push.y, 0.0};
  if (pre) {
    const Section along = fall_line_section(slope_, s);
    const Section across = cross_section(slope_, s);
    const Vec2 f_along = (lane_.pre_couple_N_m / along.d.norm()) * leg_normal(along.d);
    const Vec2 f_across = (tele_.pre_couple_across_N_m / across.d.norm()) * leg_normal(across.d);
    force += in_space(slope_, f_along, f_across);
  }
  return limit(within_friction_cone(s, force));
}

Vec3 Compensator::within_friction_cone(const HopperState& s, Vec3 force) {
  // The foot's non-contact force with the command scaled by k in [0, 1]:
  // F(k) = F0 − k·P, F0 = m_f·g + spring. Keep |F_t(k)| ≤ c·N(k), c = use·mu, with
  // N(k) = −n·F(k) and F_t its part in the slope's plane (components along the fall line
  // and across it); take the largest k in [0, 1] that meets it.
  const lanes::ConeTerms<lanes::ScalarOps> terms = lanes::cone_terms_lanes<lanes::ScalarOps, false>(
      frame_, lanes::hopper_lane(s), lanes::ForceLane<lanes::ScalarOps>{x_of(force), y_of(force), z_of(force)});
  const double c = frame_.friction_c;
  const double n0 = terms.n0, t0 = terms.t0;
  const double a = terms.a;  // N(k) = n0 + k·a
  const double b = terms.b;  // T(k) = t0 − k·b (along the fall line)
  const double t0c = three_d_ ? slope_.across.dot(Vec3{terms.f0x, terms.f0y, terms.f0z}) : 0.0;  // ... and across it
  const double bc = three_d_ ? slope_.across.dot(force) : 0.0;
  double k = 1.0;
  if (t0c == 0.0 && bc == 0.0) {
    // No force across the fall line: the cone's section is |T| ≤ c·N.
    k = lanes::cone_scale_lanes<lanes::ScalarOps>(terms, c);
  } else {
    // The circular cone: h(k) = c·N(k) − |T(k)| is concave in k, so the k that keep F(k)
    // inside form an interval from 0; its end is a root of
    // g(k) = |T(k)|² − c²·N(k)² = qa·k² − 2·qb·k + qc.
    const auto inside = [&](double kk) {
      const double n = n0 + kk * a, t1 = t0 - kk * b, t2 = t0c - kk * bc;
      return n >= 0.0 && std::sqrt(t1 * t1 + t2 * t2) <= c * n;
    };
    if (!inside(0.0)) {
      k = 0.0;
    } else if (!inside(1.0)) {
      const double qa = (b * b + bc * bc) - c * c * a * a;
      const double qb = (t0 * b + t0c * bc) + c * c * n0 * a;
      const double qc = (t0 * t0 + t0c * t0c) - c * c * n0 * n0;
      const double disc = qb * qb - qa * qc;
      // The crossing in (0, 1), in closed form; rounding may leave it just outside, so it
      // steps back a little, and bisection takes over if the closed form fails.
      double root = -1.0;
      if (qa != 0.0 && disc >= 0.0) {
        const double sq = std::sqrt(disc);
        const double r1 = (qb - sq) / qa, r2 = (qb + sq) / qa;
        const double lo_r = std::min(r1, r2), hi_r = std::max(r1, r2);
        root = (lo_r > 0.0 && lo_r < 1.0) ? lo_r : hi_r;
      } else if (qa == 0.0 && qb != 0.0) {
        root = 0.5 * qc / qb;
      }
      for (int i = 0; i < 3 && root > 0.0 && root < 1.0 && !inside(root); ++i) root *= 1.0 - 1e-12 * std::pow(1e3, i);
      if (root > 0.0 && root < 1.0 && inside(root)) {
        k = root;
      } else {
        double lo = 0.0, hi = 1.0;
        for (int i = 0; i < 60; ++i) {
          const double mid = 0.5 * (lo + hi);
          if (inside(mid)) lo = mid; else hi = mid;
        }
        k = lo;
      }
    }
  }
  lane_.friction_scale = k;
  const lanes::ConeCounts<lanes::ScalarOps> counts = lanes::cone_counts<lanes::ScalarOps>(k);
  if (counts.zeroed) lane_.cone_zeroed_ticks = lane_.cone_zeroed_ticks + 1.0;
  if (counts.scaled) lane_.cone_scaled_ticks = lane_.cone_scaled_ticks + 1.0;
  return k * force;
}

Actuation Compensator::limit(Vec3 force) {
  lanes::ForceLane<lanes::ScalarOps> f{x_of(force), y_of(force), z_of(force)};
  if (lanes::limit_lanes<lanes::ScalarOps>(frame_, f, true)) lane_.force_limited_ticks = lane_.force_limited_ticks + 1.0;
  return {Vec3{f.x, f.y, f.z}};
}

std::string compensator_blocked_reason(const CompensatorTelemetry& t, const ControlDef& def, double slope_deg) {
  if (!control_mode(def.mode).stance) return "";
  if (t.stance_ticks == 0 || t.cone_zeroed_ticks < t.stance_ticks) return "";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "the friction-cone limit zeroed every stance command (%lld ticks): the foot's passive force "
                "was outside friction_use x assumed_mu = %.3f of its cone (tan(slope) = %.3f), so step 2 "
                "could not act",
                t.stance_ticks, def.friction_use * def.assumed_mu, std::tan(deg_to_rad(slope_deg)));
  return buf;
}

}  // namespace hopslope

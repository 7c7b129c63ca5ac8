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
// predict_flight_time_s()'s body, inlined into the compensator's per-sample path.
[[gnu::always_inline]] inline double flight_time_s(const Observation& obs, const HopperDef& hopper, double gravity_m_s2,
                                                   const Slope& slope) {
  // Clearance of the foot on a ballistic arc at the centre-of-mass velocity:
  // c(τ) = c0 + (n·v)τ − ½·g·cos φ·τ²; the positive root.
  const HopperState& s = obs.state;
  const double c0 = slope.clearance(s.foot_pos_m, hopper.foot_radius_m);
  // The centre of mass's velocity, not the foot's: at liftoff the foot is still at
  // rest, and in flight it oscillates about the centre of mass on the spring.
  const Vec3 v = com_vel(hopper, s);
  const double vn = slope.normal.dot(v);
  const double gn = gravity_m_s2 * z_of(slope.normal);
  // At liftoff the foot is still on (or a few µm into) the surface, c0 ≤ 0, and the
  // centre of mass moves away from it: the positive root is the whole flight.
  const double disc = vn * vn + 2.0 * gn * c0;
  if (disc <= 0.0) return 0.0;
  return std::max(0.0, (vn + std::sqrt(disc)) / gn);
}
}  // namespace

double predict_flight_time_s(const Observation& obs, const HopperDef& hopper, double gravity_m_s2, const Slope& slope) {
  return flight_time_s(obs, hopper, gravity_m_s2, slope);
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
Vec3 in_space(const Slope& sl, Vec2 along) { return sl.from_h(x_of(along), 0.0, z_of(along)); }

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
      cycle_(believed_cycle_def(*model_)) {
  // Half a period of the body on the pinned spring: the stance time of an ideal hop,
  // used until the first stance has been measured.
  predicted_stance_s_ = std::numbers::pi * std::sqrt(hopper_.body_mass_kg / std::max(hopper_.spring_k_N_per_m, 1e-12));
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

Compensator::QuietLane Compensator::quiet_lane() const {
  QuietLane q;
  q.capable = !three_d_ && !estimate_slope_ && control_period_s_ == 0.0;
  q.started = started_;
  q.in_contact = cycle_.in_contact();
  q.in_stance = cycle_.in_stance();
  q.hop_pending = cycle_.hop_pending();
  q.window_started = window_started_;
  q.contact_start_s = cycle_.contact_start_s();
  q.liftoff_s = cycle_.liftoff_s();
  q.touchdown_time_s = touchdown_time_s_;
  q.predicted_stance_s = predicted_stance_s_;
  q.alpha_target_rad = tele_.alpha_target_rad;
  q.pre_couple_N_m = tele_.pre_couple_N_m;
  q.stance_ticks = tele_.stance_ticks;
  q.cone_scaled_ticks = tele_.cone_scaled_ticks;
  q.cone_zeroed_ticks = tele_.cone_zeroed_ticks;
  q.force_limited_ticks = tele_.force_limited_ticks;
  q.friction_scale = tele_.friction_scale;
  return q;
}

void Compensator::set_quiet_lane(const QuietLane& q) {
  tele_.stance_ticks = q.stance_ticks;
  tele_.cone_scaled_ticks = q.cone_scaled_ticks;
  tele_.cone_zeroed_ticks = q.cone_zeroed_ticks;
  tele_.force_limited_ticks = q.force_limited_ticks;
  tele_.friction_scale = q.friction_scale;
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
      tele_.slope_rad = slope_.phi_rad;
      tele_.slope_sigma_rad = estimator_.sigma_rad();
    }
    tele_.footholds = estimator_.footholds();
  }
  switch (event) {
    case HopEvent::touchdown:
      touchdown_time_s_ = obs.time_s;
      window_started_ = false;
      tele_.pre_couple_N_m = 0.0;
      break;
    case HopEvent::liftoff:
      // The stance that ended predicts the next one.
      predicted_stance_s_ = cycle_.last_contact_s();
      begin_flight(obs);
      break;
    case HopEvent::bounce:
      ++tele_.bounces;
      window_started_ = false;
      tele_.pre_couple_N_m = 0.0;
      break;
    default:
      break;
  }
  if (first) {
    if (cycle_.in_contact()) touchdown_time_s_ = obs.time_s;
    else begin_flight(obs);
  }
  if (!cycle_.in_contact()) return flight_command(obs);
  return stance_command(obs);
}

void Compensator::begin_flight(const Observation& obs) {
  ++tele_.flights;
  const Section along = fall_line_section(slope_, obs.state);
  const double alpha0 = along.angle();
  const double t_flight = std::max(flight_time_s(obs, hopper_, gravity_m_s2_, slope_),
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
  tele_.alpha_target_rad = touchdown_angle_eq11(alpha_d, alpha0, t_eff, tele_.ab);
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

// The sweep's SIMD lanes repeat this function's arithmetic for quiet samples
// (tools/src/sweep_core_lanes.cpp): a change here needs the same change there
// (tests/sweep_core_lanes_test.cpp fails on any bit that differs).
Actuation Compensator::flight_command(const Observation& obs) {
  if (!control_mode(def_.mode).flight) return {};
  // Step 1, eqs. (7)–(8): the spin rate that reaches alpha_d*, ω0 = (α* − α)/T,
  // recomputed every tick over the remaining time (a shrinking horizon), and a rate
  // servo that realises it with the hip couple. T ends arrive_early_s before the
  // predicted touchdown: eq. (8) taken literally lands the leg still spinning at ω0,
  // and that spin becomes a tipping rate in stance.
  const HopperState& s = obs.state;
  const double t_rem = std::max(flight_time_s(obs, hopper_, gravity_m_s2_, slope_) - def_.arrive_early_s,
                                def_.min_horizon_s);
  const double mu = reduced_mass_kg(hopper_);
  const Vec2 f_along = section_servo(fall_line_section(slope_, s), tele_.alpha_target_rad, t_rem, mu, def_.servo_time_s);
  if (!three_d_) return limit(in_space(slope_, f_along));
  const Vec2 f_across =
      section_servo(cross_section(slope_, s), tele_.alpha_target_across_rad, t_rem, mu, def_.servo_time_s);
  return limit(in_space(slope_, f_along, f_across));
}

// The sweep's SIMD lanes repeat this function's arithmetic for quiet samples
// (tools/src/sweep_core_lanes.cpp): a change here needs the same change there
// (tests/sweep_core_lanes_test.cpp fails on any bit that differs).
Actuation Compensator::stance_command(const Observation& obs) {
  if (!control_mode(def_.mode).stance) return {};
  const HopperState& s = obs.state;
  // Eq. (14): F = −γ·v_horiz on the body, through the actuator pair (the reaction goes
  // through the foot into the ground); in space the horizontal velocity as a vector.
  Vec3 force{-def_.gamma_kg_per_s * x_of(s.body_vel_m_s), three_d_ ? -def_.gamma_kg_per_s * y_of(s.body_vel_m_s) : 0.0,
             0.0};
  if (control_mode(def_.mode).window) {
    // Step 2, eqs. (12)–(13): over the last t_s of the predicted stance, a constant
    // couple τ = ΔL_pre/t_s with ΔL_pre = −L⁻ − ΔL_impact(next landing): cancel the
    // present spin and pre-load the opposite of the next impact's angular impulse — in
    // each section.
    const double since_td = obs.time_s - touchdown_time_s_;
    const double mu = reduced_mass_kg(hopper_);
    const Section along = fall_line_section(slope_, s);
    if (!window_started_ && since_td >= predicted_stance_s_ - def_.stance_window_s) {
      window_started_ = true;
      const double l_now = mu * cross(along.d, along.dd);
      const double inertia0 = mu * hopper_.rest_length_m * hopper_.rest_length_m;
      // The next landing's impact is estimated as this flight's: A at alpha_d for the
      // touchdown velocity predicted at liftoff (the estimate eq. (11) used), so it
      // depends on the compensator's model alone, not on how the foot bounced.
      const double dl_impact = inertia0 * tele_.ab.a_rad_s;
      tele_.pre_couple_N_m = (-l_now - dl_impact) / def_.stance_window_s;
      if (three_d_) {
        const Section across = cross_section(slope_, s);
        tele_.pre_couple_across_N_m =
            (-(mu * cross(across.d, across.dd)) - inertia0 * tele_.ab_across.a_rad_s) / def_.stance_window_s;
      }
    }
    if (window_started_) {
      const Vec2 f_along = (tele_.pre_couple_N_m / along.d.norm()) * leg_normal(along.d);
      if (!three_d_) {
        force += in_space(slope_, f_along);
      } else {
        const Section across = cross_section(slope_, s);
        const Vec2 f_across = (tele_.pre_couple_across_N_m / across.d.norm()) * leg_normal(across.d);
        force += in_space(slope_, f_along, f_across);
      }
    }
  }
  ++tele_.stance_ticks;
  return limit(within_friction_cone(s, force));
}

// The sweep's SIMD lanes repeat this function's arithmetic for quiet samples
// (tools/src/sweep_core_lanes.cpp): a change here needs the same change there
// (tests/sweep_core_lanes_test.cpp fails on any bit that differs).
Vec3 Compensator::within_friction_cone(const HopperState& s, Vec3 force) {
  // The foot's non-contact force with the command scaled by k in [0, 1]:
  // F(k) = F0 − k·P, F0 = m_f·g + spring. Keep |F_t(k)| ≤ c·N(k), c = use·mu, with
  // N(k) = −n·F(k) and F_t its part in the slope's plane (components along the fall line
  // and across it); take the largest k in [0, 1] that meets it.
  const Vec3 gravity{0.0, 0.0, -gravity_m_s2_};
  const Vec3 f0 = hopper_.foot_mass_kg * gravity + internal_forces(hopper_, s, {}).on_foot_N;
  const double c = def_.friction_use * def_.assumed_mu;
  const double n0 = -slope_.normal.dot(f0);
  const double t0 = slope_.tangent.dot(f0);
  const double a = slope_.normal.dot(force);   // N(k) = n0 + k·a
  const double b = slope_.tangent.dot(force);  // T(k) = t0 − k·b (along the fall line)
  const double t0c = three_d_ ? slope_.across.dot(f0) : 0.0;     // ... and across it
  const double bc = three_d_ ? slope_.across.dot(force) : 0.0;
  double k = 1.0;
  if (t0c == 0.0 && bc == 0.0) {
    // No force across the fall line: the cone's section is |T| ≤ c·N, two linear
    // inequalities p + k·q ≤ 0.
    const double ps[2] = {t0 - c * n0, -t0 - c * n0};
    const double qs[2] = {-b - c * a, b - c * a};
    for (int i = 0; i < 2; ++i) {
      if (ps[i] > 0.0) { k = 0.0; break; }  // the passive force alone is outside the cone
      if (qs[i] > 0.0) k = std::min(k, -ps[i] / qs[i]);
    }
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
  tele_.friction_scale = k;
  if (k == 0.0) ++tele_.cone_zeroed_ticks;
  else if (k < 1.0) ++tele_.cone_scaled_ticks;
  return k * force;
}

// The sweep's SIMD lanes repeat this function's arithmetic for quiet samples
// (tools/src/sweep_core_lanes.cpp): a change here needs the same change there
// (tests/sweep_core_lanes_test.cpp fails on any bit that differs).
Actuation Compensator::limit(Vec3 force) {
  const double mag = force.norm();
  if (mag > hopper_.max_force_N && mag > 0.0) {
    force *= hopper_.max_force_N / mag;
    ++tele_.force_limited_ticks;
  }
  return {force};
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

#pragma once
// The compensator's per-sample arithmetic (Compensator, compensator.hpp), written once
// over the lane type O (lane_ops.hpp): the flight time, step 1's servo in the fall-line
// section, eq. (14) and step 2's pre-couple in stance, the friction cone's planar branch
// and the force limit. Compensator calls these on ScalarOps, the sweep's lanes on vectors
// for ticks without a hop-cycle event or a stance window opening.
//
// kPlanarState: the state's y components are known to be +0 (the sweep's planar lanes), so
// the terms they enter are +0 and are not computed. The objects pass false and compute
// them; both give the same bits for such a state.
#include "hopslope/detail/hop_cycle_lane.hpp"

namespace hopslope::lanes {

// What a tick reads and writes besides the hop cycle.
template <class O>
struct CompensatorLane {
  typename O::M window_started;  // step 2's pre-couple window of this stance has opened
  typename O::V touchdown_time_s, predicted_stance_s, alpha_target_rad, pre_couple_N_m;
  // Counts (exact below 2^53) and the last stance command's friction-cone scale.
  typename O::V stance_ticks, cone_scaled_ticks, cone_zeroed_ticks, force_limited_ticks, friction_scale;
  template <class F, class... S>
  static void fields(F&& f, S&&... s) {
    (f(s.window_started...), f(s.touchdown_time_s...), f(s.predicted_stance_s...), f(s.alpha_target_rad...),
     f(s.pre_couple_N_m...));
    (f(s.stance_ticks...), f(s.cone_scaled_ticks...), f(s.cone_zeroed_ticks...), f(s.force_limited_ticks...),
     f(s.friction_scale...));
  }
};
// Its constants: the believed hopper and slope, the control's settings, its hop cycle's.
template <class O>
struct CompensatorFrame {
  using V = typename O::V;
  V reduced_mass_kg, foot_radius_m, mass_kg, body_mass_kg, foot_mass_kg, spring_k_N_per_m, rest_length_m;
  V gravity_m_s2, gravity_normal_m_s2;  // g, and g·n_z
  V arrive_early_s, min_horizon_s, servo_time_s, max_force_N, gamma_kg_per_s, stance_window_s, friction_c;
  V nx, ny, nz, tx, ty, tz, ax, ay, az;           // the believed slope
  V bounce_max_s, body_radius_m, tan_fall_tilt;   // its hop cycle's
  typename O::M flight, stance, both;             // the mode: step 1 in flight, a stance command, step 2
  template <class F, class... S>
  static void fields(F&& f, S&&... s) {
    (f(s.reduced_mass_kg...), f(s.foot_radius_m...), f(s.mass_kg...), f(s.body_mass_kg...), f(s.foot_mass_kg...),
     f(s.spring_k_N_per_m...), f(s.rest_length_m...), f(s.gravity_m_s2...), f(s.gravity_normal_m_s2...));
    (f(s.arrive_early_s...), f(s.min_horizon_s...), f(s.servo_time_s...), f(s.max_force_N...),
     f(s.gamma_kg_per_s...), f(s.stance_window_s...), f(s.friction_c...));
    (f(s.nx...), f(s.ny...), f(s.nz...), f(s.tx...), f(s.ty...), f(s.tz...), f(s.ax...), f(s.ay...), f(s.az...));
    (f(s.bounce_max_s...), f(s.body_radius_m...), f(s.tan_fall_tilt...), f(s.flight...), f(s.stance...),
     f(s.both...));
  }
  SlopeFrame<V> slope() const { return {nx, ny, nz, tx, ty, tz, ax, ay, az}; }
  HopCycleFrame<V> cycle() const { return {slope(), bounce_max_s, body_radius_m}; }
};

template <class O>
struct ForceLane {
  typename O::V x, y, z;
};

// Time until the foot reaches the slope on a ballistic arc at the centre of mass's
// velocity: c(τ) = c0 + (n·v)τ − ½·g·cos φ·τ², its positive root (0 if the arc does not
// leave the surface). At liftoff the foot is still on (or a few µm into) the surface,
// c0 ≤ 0, and the centre of mass moves away from it: the positive root is the whole flight.
template <class O, bool kPlanarState>
[[gnu::always_inline]] inline typename O::V flight_time_lanes(const CompensatorFrame<O>& c, const HopperLane<O>& s) {
  using V = typename O::V;
  const V zero = O::splat(0.0);
  const V c0 = dot3<V>(c.nx, c.ny, c.nz, s.fpx, s.fpy, s.fpz) - c.foot_radius_m;
  // The centre of mass's velocity, not the foot's: at liftoff the foot is still at rest,
  // and in flight it oscillates about the centre of mass on the spring.
  const V vcx = (c.body_mass_kg * s.bvx + c.foot_mass_kg * s.fvx) / c.mass_kg;
  // With y +0: (m_b·0 + m_f·0)/M = +0, the masses being positive and finite.
  const V vcy = kPlanarState ? zero : (c.body_mass_kg * s.bvy + c.foot_mass_kg * s.fvy) / c.mass_kg;
  const V vcz = (c.body_mass_kg * s.bvz + c.foot_mass_kg * s.fvz) / c.mass_kg;
  const V vn = dot3<V>(c.nx, c.ny, c.nz, vcx, vcy, vcz);
  const V disc = vn * vn + 2.0 * c.gravity_normal_m_s2 * c0;
  const typename O::M no_flight = disc <= 0.0;
  if constexpr (O::width == 1) {
    if (no_flight) return 0.0;
    return vmax<O>(zero, (vn + O::sqrt(disc)) / c.gravity_normal_m_s2);
  } else {
    const V tq = (vn + O::sqrt(O::sel(no_flight, zero, disc))) / c.gravity_normal_m_s2;
    return O::sel(no_flight, zero, vmax<O>(zero, tq));
  }
}
// Step 1's horizon, eq. (8): the predicted flight less arrive_early_s, at least min_horizon_s.
template <class O, bool kPlanarState>
[[gnu::always_inline]] inline typename O::V flight_horizon_lanes(const CompensatorFrame<O>& c,
                                                                 const HopperLane<O>& s) {
  return vmax<O>(flight_time_lanes<O, kPlanarState>(c, s) - c.arrive_early_s, c.min_horizon_s);
}

// Step 1, eqs. (7)–(8), in the fall-line section of a planar slope (d = (d_x, d_z)): the
// rate servo that turns the leg angle `angle` (atan2_dd(d_x, d_z)) toward `target` over
// t_rem, as a force across the leg.
template <class O>
[[gnu::always_inline]] inline ForceLane<O> flight_servo_lanes(const CompensatorFrame<O>& c, const HopperLane<O>& s,
                                                              const typename O::V& target, const typename O::V& t_rem,
                                                              const typename O::V& angle) {
  using V = typename O::V;
  const V dx = s.bpx - s.fpx, dz = s.bpz - s.fpz;
  const V ddx = s.bvx - s.fvx, ddz = s.bvz - s.fvz;
  const V d2 = dx * dx + dz * dz;
  const V len = O::sqrt(d2);
  const V omega = (target - angle) / t_rem;
  const V inertia = c.reduced_mass_kg * d2;
  const V rate = (dz * ddx - dx * ddz) / d2;
  const V couple = inertia * (omega - rate) / c.servo_time_s;
  return {(couple / len) * (dz / len), O::splat(0.0), (couple / len) * (-dx / len)};
}

// Eq. (14): F = −γ·v_horiz on the body, through the actuator pair (the reaction goes
// through the foot into the ground): its x and y (a planar command takes the x alone).
template <class O>
[[gnu::always_inline]] inline ForceLane<O> eq14_lanes(const CompensatorFrame<O>& c, const HopperLane<O>& s) {
  return {-c.gamma_kg_per_s * s.bvx, -c.gamma_kg_per_s * s.bvy, O::splat(0.0)};
}

// The stance command in a planar slope's plane: eq. (14)'s x; with step 2's window open
// (`pre`), plus the couple `pre_couple` across the leg.
template <class O>
[[gnu::always_inline]] inline ForceLane<O> stance_push_lanes(const CompensatorFrame<O>& c, const HopperLane<O>& s,
                                                             const typename O::V& pre_couple,
                                                             const typename O::M& pre) {
  using V = typename O::V;
  const V zero = O::splat(0.0);
  const V gx = eq14_lanes<O>(c, s).x;
  if constexpr (O::width == 1) {
    if (!pre) return {gx, 0.0, 0.0};
  } else {
    if (!O::any(pre)) return {gx, zero, zero};
  }
  const V dx = s.bpx - s.fpx, dz = s.bpz - s.fpz;
  const V len = O::sqrt(dx * dx + dz * dz);
  const V px = (pre_couple / len) * (dz / len), pz = (pre_couple / len) * (-dx / len);
  return {O::sel(pre, gx + px, gx), O::sel(pre, zero + zero, zero), O::sel(pre, zero + pz, zero)};
}

// The friction cone's terms for a force f on the body: F0 = m_f·g + the spring's force on
// the foot (no actuation), N(k) = n0 + k·a and T(k) = t0 − k·b along the fall line.
template <class O>
struct ConeTerms {
  typename O::V n0, t0, a, b;
  typename O::V f0x, f0y, f0z;  // F0
};
template <class O, bool kPlanarState>
[[gnu::always_inline]] inline ConeTerms<O> cone_terms_lanes(const CompensatorFrame<O>& c, const HopperLane<O>& s,
                                                            const ForceLane<O>& f) {
  using V = typename O::V;
  const V zero = O::splat(0.0);
  const V dx = s.bpx - s.fpx, dy = kPlanarState ? zero - zero : s.bpy - s.fpy, dz = s.bpz - s.fpz;
  // |d| as internal_forces() forms it, (dx² + dy²) + dz² (with dy = +0: dx² + dz², bit for bit).
  const V len = kPlanarState ? O::sqrt(dx * dx + dz * dz) : O::sqrt((dx * dx + dy * dy) + dz * dz);
  const V scale = (-c.spring_k_N_per_m * (len - c.rest_length_m)) / len;
  const auto has_len = len > 0.0;
  const V sbx = O::sel(has_len, scale * dx, zero), sby = O::sel(has_len, scale * dy, zero),
          sbz = O::sel(has_len, scale * dz, zero);
  const V f0x = c.foot_mass_kg * 0.0 + (-sbx - zero), f0y = c.foot_mass_kg * 0.0 + (-sby - zero),
          f0z = c.foot_mass_kg * -c.gravity_m_s2 + (-sbz - zero);
  return {-dot3<V>(c.nx, c.ny, c.nz, f0x, f0y, f0z), dot3<V>(c.tx, c.ty, c.tz, f0x, f0y, f0z),
          dot3<V>(c.nx, c.ny, c.nz, f.x, f.y, f.z), dot3<V>(c.tx, c.ty, c.tz, f.x, f.y, f.z), f0x, f0y, f0z};
}
// The cone's section with no force across the fall line, |T| ≤ c·N: two linear
// inequalities p + k·q ≤ 0; the largest k in [0, 1] that meets both (0 when the passive
// force alone is outside the cone).
template <class O>
[[gnu::always_inline]] inline typename O::V cone_scale_lanes(const ConeTerms<O>& x, const typename O::V& friction_c) {
  using V = typename O::V;
  const V ps0 = x.t0 - friction_c * x.n0, ps1 = -x.t0 - friction_c * x.n0;
  const V qs0 = -x.b - friction_c * x.a, qs1 = x.b - friction_c * x.a;
  const V one = O::splat(1.0), zero = O::splat(0.0);
  V k = O::sel(qs0 > 0.0, vmin<O>(one, -ps0 / qs0), one);
  k = O::sel(qs1 > 0.0, vmin<O>(k, -ps1 / qs1), k);
  return O::sel(O::mor(ps0 > 0.0, ps1 > 0.0), zero, k);
}
// Which counter a stance command's scale k adds to: zeroed (k = 0) or scaled (0 < k < 1).
template <class O>
struct ConeCounts {
  typename O::M zeroed, scaled;
};
template <class O>
[[gnu::always_inline]] inline ConeCounts<O> cone_counts(const typename O::V& k) {
  return {k == 0.0, O::mand(O::mnot(k == 0.0), k < 1.0)};
}

// The force limit: the lanes whose command is longer than max_force_N, scaled down to it.
template <class O>
[[gnu::always_inline]] inline typename O::M limit_lanes(const CompensatorFrame<O>& c, ForceLane<O>& f,
                                                        const typename O::M& active) {
  using V = typename O::V;
  const V mag = O::sqrt((f.x * f.x + f.y * f.y) + f.z * f.z);
  const typename O::M clip = O::mand(active, O::mand(mag > c.max_force_N, mag > 0.0));
  if (O::any(clip)) {
    const V shrink = c.max_force_N / mag;
    f.x = O::sel(clip, f.x * shrink, f.x);
    f.y = O::sel(clip, f.y * shrink, f.y);
    f.z = O::sel(clip, f.z * shrink, f.z);
  }
  return clip;
}

}  // namespace hopslope::lanes

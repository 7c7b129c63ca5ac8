#pragma once
// The hop cycle's per-sample arithmetic, written once over the lane type O (lane_ops.hpp):
// LegTilt's components and its certain comparison, and the test that an observation brings
// HopCycle::update() no event and no fall. HopCycle and LegTilt (hop_cycle.hpp) call these
// on ScalarOps; the sweep's lanes on vectors.
#include <limits>

#include "hopslope/detail/lane_ops.hpp"
#include "hopslope/hopper.hpp"

namespace hopslope::lanes {

// A hopper's state per lane: r_b, v_b, r_f, v_f (a planar lane's y components are +0).
template <class O>
struct HopperLane {
  using V = typename O::V;
  V bpx, bpy, bpz, bvx, bvy, bvz, fpx, fpy, fpz, fvx, fvy, fvz;
};
inline HopperLane<ScalarOps> hopper_lane(const HopperState& s) {
  return {x_of(s.body_pos_m), y_of(s.body_pos_m), z_of(s.body_pos_m), x_of(s.body_vel_m_s), y_of(s.body_vel_m_s),
          z_of(s.body_vel_m_s), x_of(s.foot_pos_m), y_of(s.foot_pos_m), z_of(s.foot_pos_m), x_of(s.foot_vel_m_s),
          y_of(s.foot_vel_m_s), z_of(s.foot_vel_m_s)};
}

// A slope's frame as the per-sample functions read it: normal n, fall-line tangent t,
// across a. N is double (one slope for every lane) or O::V (a slope per lane).
template <class N>
struct SlopeFrame {
  N nx, ny, nz, tx, ty, tz, ax, ay, az;
};
inline SlopeFrame<double> slope_frame(const Slope& s) {
  return {x_of(s.normal), y_of(s.normal), z_of(s.normal), x_of(s.tangent), y_of(s.tangent), z_of(s.tangent),
          x_of(s.across), y_of(s.across), z_of(s.across)};
}

// LegTilt's numbers: the leg d = r_b − r_f, u = n·d, v = t·d, w = a·d, r = |d_x| + |d_y| + |d_z|.
template <class O>
struct TiltLane {
  using V = typename O::V;
  V dx, dy, dz, u, v, w, r;
};
template <class O, class N>
[[gnu::always_inline]] inline TiltLane<O> leg_tilt(const HopperLane<O>& s, const SlopeFrame<N>& f) {
  TiltLane<O> t;
  t.dx = s.bpx - s.fpx;
  t.dy = s.bpy - s.fpy;
  t.dz = s.bpz - s.fpz;
  t.u = dot3<typename O::V>(f.nx, f.ny, f.nz, t.dx, t.dy, t.dz);
  t.v = dot3<typename O::V>(f.tx, f.ty, f.tz, t.dx, t.dy, t.dz);
  t.w = dot3<typename O::V>(f.ax, f.ay, f.az, t.dx, t.dy, t.dz);
  t.r = (O::abs(t.dx) + O::abs(t.dy)) + O::abs(t.dz);
  return t;
}
// |d_t|, the leg's part in the slope's plane: |v| with nothing across.
template <class O>
[[gnu::always_inline]] inline typename O::V tilt_tangential(const TiltLane<O>& t) {
  return sel_sqrt<O>(t.w == 0.0, O::abs(t.v), t.v * t.v + t.w * t.w);
}
// LegTilt::certainly_below(q): the margin (relative and absolute 1e-9 in tan) and the
// largest q it decides (10) are explained in hop_cycle.hpp.
inline constexpr double kTiltMargin = 1e-9;
inline constexpr double kTiltMaxTan = 10.0;
template <class O>
[[gnu::always_inline]] inline typename O::M tilt_certainly_below(const TiltLane<O>& t, const typename O::V& q) {
  if constexpr (O::width == 1) {
    return q < kTiltMaxTan && t.u > 0.0 && tilt_tangential<O>(t) + kTiltMargin * t.r <= t.u * q * (1.0 - kTiltMargin);
  } else {
    return O::mand(O::mand(q < kTiltMaxTan, t.u > 0.0),
                   tilt_tangential<O>(t) + kTiltMargin * t.r <= t.u * q * (1.0 - kTiltMargin));
  }
}
// tan of the tilt as certainly_below() reads it (+inf where the leg points away from the slope).
template <class O>
[[gnu::always_inline]] inline typename O::V tilt_tan(const TiltLane<O>& t) {
  const typename O::V inf = O::splat(std::numeric_limits<double>::infinity());
  if constexpr (O::width == 1) return t.u > 0.0 ? tilt_tangential<O>(t) / t.u : inf;
  else return O::sel(t.u > 0.0, tilt_tangential<O>(t) / t.u, inf);
}

// What HopCycle::update() decides an observation's event from.
template <class O>
struct HopCycleLane {
  typename O::M in_contact, in_stance, hop_pending;
  typename O::V contact_start_s, liftoff_s;
  template <class F, class... S>
  static void fields(F&& f, S&&... s) {
    (f(s.in_contact...), f(s.in_stance...), f(s.hop_pending...));
    (f(s.contact_start_s...), f(s.liftoff_s...));
  }
};
// A hop cycle's constants (HopCycleDef): N double or O::V as for SlopeFrame.
template <class N>
struct HopCycleFrame {
  SlopeFrame<N> slope;
  N bounce_max_s, body_radius_m;
};

// The lanes at which an update() of a started cycle that has not fallen finds no event
// and no fall for the observation (contact flag `contact` at time t, tilt `tilt` of the
// state s): the same contact, no loading, no hop completed, the body clear of the slope,
// a tilt certainly below tan_fall_tilt. (The caller adds what it knows of a body contact.)
template <class O, class N, class Q>
[[gnu::always_inline]] inline typename O::M hop_cycle_quiet(const HopCycleLane<O>& c, const HopCycleFrame<N>& d,
                                                            const Q& tan_fall_tilt, const HopperLane<O>& s,
                                                            const TiltLane<O>& tilt,
                                                            const typename O::M& contact, const typename O::V& t) {
  using V = typename O::V;
  const V body_clear = dot3<V>(d.slope.nx, d.slope.ny, d.slope.nz, s.bpx, s.bpy, s.bpz) - d.body_radius_m;
  if constexpr (O::width == 1) {
    return contact == c.in_contact && !(contact && !c.in_stance && t - c.contact_start_s >= d.bounce_max_s) &&
           !(c.hop_pending && t - c.liftoff_s >= d.bounce_max_s) && !(body_clear <= 0.0) &&
           tilt_certainly_below<O>(tilt, tan_fall_tilt);
  } else {
    const auto loads = O::mand(O::mand(contact, O::mnot(c.in_stance)), t - c.contact_start_s >= d.bounce_max_s);
    const auto hops = O::mand(c.hop_pending, t - c.liftoff_s >= d.bounce_max_s);
    return O::mand(O::mand(contact == c.in_contact, O::mnot(O::mor(loads, hops))),
                   O::mand(O::mnot(body_clear <= 0.0), tilt_certainly_below<O>(tilt, O::splat(0.0) + tan_fall_tilt)));
  }
}

}  // namespace hopslope::lanes

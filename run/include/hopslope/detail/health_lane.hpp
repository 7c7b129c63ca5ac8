#pragma once
// The health check's per-sample arithmetic (HealthMonitor::check(), health.hpp), written
// once over the lane type O (hopslope/detail/lane_ops.hpp): HealthMonitor calls it on
// ScalarOps, the sweep's lanes on vectors.
#include "hopslope/detail/hop_cycle_lane.hpp"

namespace hopslope::lanes {

// What a check reads (the first two) and writes.
template <class O>
struct HealthLane {
  typename O::V energy0_J, energy_allowance_J, work_J, max_excess_J, max_penetration_m;
  template <class F, class... S>
  static void fields(F&& f, S&&... s) {
    (f(s.energy0_J...), f(s.energy_allowance_J...), f(s.work_J...), f(s.max_excess_J...),
     f(s.max_penetration_m...));
  }
};
// The model's constants it reads.
struct HealthFrame {
  double body_mass_kg, foot_mass_kg, spring_k_N_per_m, rest_length_m, gravity_m_s2, dt_s, penetration_limit_m;
};

// E = ½m_b|v_b|² + ½m_f|v_f|² + g(m_b z_b + m_f z_f) + ½k(|d| − d0)², as
// mechanical_energy_J() (hopper.hpp) forms it.
template <class O>
[[gnu::always_inline]] inline typename O::V energy_lanes(const HealthFrame& k, const HopperLane<O>& s) {
  using V = typename O::V;
  const V dx = s.bpx - s.fpx, dy = s.bpy - s.fpy, dz = s.bpz - s.fpz;
  const V stretch = O::sqrt((dx * dx + dy * dy) + dz * dz) - k.rest_length_m;
  return 0.5 * k.body_mass_kg * dot3<V>(s.bvx, s.bvy, s.bvz, s.bvx, s.bvy, s.bvz) +
         0.5 * k.foot_mass_kg * dot3<V>(s.fvx, s.fvy, s.fvz, s.fvx, s.fvy, s.fvz) +
         k.gravity_m_s2 * (k.body_mass_kg * s.bpz + k.foot_mass_kg * s.fpz) +
         0.5 * k.spring_k_N_per_m * stretch * stretch;
}

// One check's numbers: whether the state, the actuation and the time are finite, the
// actuator's work after the sample, E − E0 − W, the foot's penetration.
template <class O>
struct HealthSample {
  typename O::M finite;
  typename O::V work_J, excess_J, penetration_m;
};
// s: the state after the sample; prev: before it; (ax, ay, az): the actuation applied.
template <class O>
[[gnu::always_inline]] inline HealthSample<O> health_sample(const HealthFrame& k, const HealthLane<O>& h,
                                                            const HopperLane<O>& s, const HopperLane<O>& prev,
                                                            const typename O::V& ax, const typename O::V& ay,
                                                            const typename O::V& az, const typename O::V& t,
                                                            const typename O::V& penetration_m) {
  using V = typename O::V;
  HealthSample<O> x;
  // x − x is +0 for a finite x and NaN otherwise: one test for all of them.
  const V fin = ((((s.bpx - s.bpx) + (s.bpy - s.bpy)) + (s.bpz - s.bpz)) +
                 (((s.bvx - s.bvx) + (s.bvy - s.bvy)) + (s.bvz - s.bvz))) +
                ((((s.fpx - s.fpx) + (s.fpy - s.fpy)) + (s.fpz - s.fpz)) +
                 (((s.fvx - s.fvx) + (s.fvy - s.fvy)) + (s.fvz - s.fvz))) +
                (((ax - ax) + (ay - ay)) + (az - az)) + (t - t);
  x.finite = fin == 0.0;
  // Actuator work over the sample, as the metrics count it: P · (mean relative velocity) dt.
  const V rvx = 0.5 * ((s.bvx - s.fvx) + (prev.bvx - prev.fvx));
  const V rvy = 0.5 * ((s.bvy - s.fvy) + (prev.bvy - prev.fvy));
  const V rvz = 0.5 * ((s.bvz - s.fvz) + (prev.bvz - prev.fvz));
  x.work_J = h.work_J + dot3<V>(ax, ay, az, rvx, rvy, rvz) * k.dt_s;
  x.excess_J = energy_lanes<O>(k, s) - h.energy0_J - x.work_J;
  x.penetration_m = penetration_m;
  return x;
}
// The lanes whose check passes: all finite, E − E0 − W finite and within the allowance,
// the foot no deeper than the limit.
template <class O>
[[gnu::always_inline]] inline typename O::M health_passes(const HealthFrame& k, const HealthLane<O>& h,
                                                          const HealthSample<O>& x) {
  if constexpr (O::width == 1) {
    return x.finite && x.excess_J - x.excess_J == 0.0 && !(x.excess_J > h.energy_allowance_J) &&
           x.penetration_m <= k.penetration_limit_m;
  } else {
    return O::mand(O::mand(x.finite, x.excess_J - x.excess_J == 0.0),
                   O::mand(O::mnot(x.excess_J > h.energy_allowance_J), x.penetration_m <= k.penetration_limit_m));
  }
}
// What a check that passes records.
template <class O>
[[gnu::always_inline]] inline void health_record(HealthLane<O>& h, const HealthSample<O>& x) {
  h.work_J = x.work_J;
  h.max_excess_J = vmax<O>(h.max_excess_J, x.excess_J);
  h.max_penetration_m = vmax<O>(h.max_penetration_m, x.penetration_m);
}

}  // namespace hopslope::lanes

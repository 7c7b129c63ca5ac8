#pragma once
// The run metrics' per-sample arithmetic (MetricsAccumulator::add(), metrics.hpp), written
// once over the lane type O (hopslope/detail/lane_ops.hpp): the accumulators every sample
// advances. MetricsAccumulator calls it on ScalarOps and handles the hop cycle's events
// after it; the sweep's lanes call it on vectors for samples without an event.
#include <numbers>

#include "hopslope/detail/hop_cycle_lane.hpp"

namespace hopslope::lanes {

template <class O>
struct MetricsLane {
  using V = typename O::V;
  using M = typename O::M;
  M in_real_flight;     // between a liftoff and the next stance
  M have_contact_foot;  // a contact has been seen
  V gap_start_s;        // end of the last bounce (-1: not skipping)
  V steps;              // samples added (exact below 2^53)
  V tan_max_tilt;       // tilts certainly below this one do not raise the max
  V max_tilt_deg, apex_candidate_m, slip_path_m, slip_net_m, peak_penetration_m, peak_force_N, peak_couple_N_m,
      work_J, impulse_N_s, max_abs_drift_m;
  V last_contact_foot_x, last_contact_foot_y, last_contact_foot_z;
  V body_start_x, body_start_y;  // read
  template <class F, class... S>
  static void fields(F&& f, S&&... s) {
    (f(s.in_real_flight...), f(s.have_contact_foot...), f(s.gap_start_s...), f(s.steps...), f(s.tan_max_tilt...));
    (f(s.max_tilt_deg...), f(s.apex_candidate_m...), f(s.slip_path_m...), f(s.slip_net_m...),
     f(s.peak_penetration_m...), f(s.peak_force_N...), f(s.peak_couple_N_m...), f(s.work_J...), f(s.impulse_N_s...),
     f(s.max_abs_drift_m...));
    (f(s.last_contact_foot_x...), f(s.last_contact_foot_y...), f(s.last_contact_foot_z...), f(s.body_start_x...),
     f(s.body_start_y...));
  }
};
// The constants it reads: the slope's fall line and across directions, its heading's
// cos and sin (planar: the fall line is x), tan(phi), dt.
struct MetricsFrame {
  double tx, ty, tz, ax, ay, az;
  bool planar;
  double cos_h, sin_h, tan_phi, dt_s;
};

template <class O>
struct MetricsSample {
  typename O::M quiet;  // add() has nothing more to do at the lanes set here, if the hop cycle had no event
  typename O::V height_m, ds_m;  // the body's height above the slope, the foot's move along the fall line
};

template <class O>
[[gnu::always_inline]] inline typename O::V rad_to_deg_lanes(const typename O::V& rad) {
  return rad * 180.0 / std::numbers::pi;
}

// One sample: s the state after it, prev the state before, (ax, ay, az) the actuation
// applied during it, the foot's penetration, whether the hop cycle was in contact before
// the sample and is after it, the sample's leg tilt. `exact(new_max)` gives the tilt's
// angle from the slope normal (rad) at the lanes of the mask new_max, and the mask of the
// lanes where it could (a vector lane takes only a leg in the plane).
template <class O, class Exact>
[[gnu::always_inline]] inline MetricsSample<O> metrics_sample(MetricsLane<O>& m, const MetricsFrame& k,
                                                              const HopperLane<O>& s, const HopperLane<O>& prev,
                                                              const typename O::V& ax, const typename O::V& ay,
                                                              const typename O::V& az,
                                                              const typename O::V& penetration_m,
                                                              const typename O::M& was_in_contact,
                                                              const typename O::M& in_contact,
                                                              const TiltLane<O>& tilt, Exact&& exact) {
  using V = typename O::V;
  using M = typename O::M;
  MetricsSample<O> r;
  m.steps = m.steps + 1.0;
  r.height_m = s.bpz - (k.planar ? s.bpx : s.bpx * k.cos_h + s.bpy * k.sin_h) * k.tan_phi;
  // Apex heights of real flights.
  m.apex_candidate_m = O::sel(m.in_real_flight, vmax<O>(m.apex_candidate_m, r.height_m), m.apex_candidate_m);
  // Foot slip over samples in contact at both ends: ds along the fall line (+ uphill), dc
  // across it (a planar run has dc = 0, and the path's |Δ| is |ds|).
  const V dfx = s.fpx - prev.fpx, dfy = s.fpy - prev.fpy, dfz = s.fpz - prev.fpz;
  r.ds_m = dot3<V>(k.tx, k.ty, k.tz, dfx, dfy, dfz);
  const V dc = dot3<V>(k.ax, k.ay, k.az, dfx, dfy, dfz);
  const M slips = O::mand(was_in_contact, in_contact);
  if (O::any(slips)) {
    m.slip_path_m = O::sel(slips, m.slip_path_m + sel_sqrt<O>(dc == 0.0, O::abs(r.ds_m), r.ds_m * r.ds_m + dc * dc),
                           m.slip_path_m);
    m.slip_net_m = O::sel(slips, m.slip_net_m + r.ds_m, m.slip_net_m);
  }
  // Not a quiet sample: a skip in progress, the first contact foot.
  r.quiet = O::mand(O::mor(slips, O::mnot(m.gap_start_s >= 0.0)), O::mor(O::mnot(in_contact), m.have_contact_foot));
  m.have_contact_foot = O::mor(m.have_contact_foot, in_contact);
  m.last_contact_foot_x = O::sel(in_contact, s.fpx, m.last_contact_foot_x);
  m.last_contact_foot_y = O::sel(in_contact, s.fpy, m.last_contact_foot_y);
  m.last_contact_foot_z = O::sel(in_contact, s.fpz, m.last_contact_foot_z);
  m.peak_penetration_m = vmax<O>(m.peak_penetration_m, penetration_m);

  // The actuator: |P|, the hip couple |d × P| (in the x–z plane its y component alone),
  // the work P·(mean relative velocity)·dt and the impulse |P|·dt.
  const V pmag = O::sqrt((ax * ax + ay * ay) + az * az);
  m.peak_force_N = vmax<O>(m.peak_force_N, pmag);
  const V dx = prev.bpx - prev.fpx, dy = prev.bpy - prev.fpy, dz = prev.bpz - prev.fpz;
  const V cx = dy * az - dz * ay, cy = dz * ax - dx * az, cz = dx * ay - dy * ax;
  const V couple = sel_sqrt<O>(O::mand(cx == 0.0, cz == 0.0), O::abs(cy), (cx * cx + cy * cy) + cz * cz);
  m.peak_couple_N_m = vmax<O>(m.peak_couple_N_m, couple);
  const V rvx = 0.5 * ((s.bvx - s.fvx) + (prev.bvx - prev.fvx));
  const V rvy = 0.5 * ((s.bvy - s.fvy) + (prev.bvy - prev.fvy));
  const V rvz = 0.5 * ((s.bvz - s.fvz) + (prev.bvz - prev.fvz));
  m.work_J = m.work_J + dot3<V>(ax, ay, az, rvx, rvy, rvz) * k.dt_s;
  m.impulse_N_s = m.impulse_N_s + pmag * k.dt_s;

  // max |alpha + phi|. A tilt certainly below one already counted cannot raise the maximum
  // (rad_to_deg is monotonic), so its exact angle is skipped; tan_max_tilt is the largest
  // tan of a tilt counted exactly.
  const M new_max = O::mnot(tilt_certainly_below<O>(tilt, m.tan_max_tilt));
  if (O::any(new_max)) {
    const auto [rad, computed] = exact(new_max);
    r.quiet = O::mand(r.quiet, O::mor(O::mnot(new_max), computed));
    m.max_tilt_deg = O::sel(new_max, vmax<O>(m.max_tilt_deg, rad_to_deg_lanes<O>(rad)), m.max_tilt_deg);
    m.tan_max_tilt = O::sel(new_max, vmax<O>(m.tan_max_tilt, tilt_tan<O>(tilt)), m.tan_max_tilt);
  }
  // The body's horizontal distance from its start.
  const V hx = s.bpx - m.body_start_x, hy = s.bpy - m.body_start_y;
  m.max_abs_drift_m = vmax<O>(m.max_abs_drift_m, sel_sqrt<O>(hy == 0.0, O::abs(hx), hx * hx + hy * hy));
  return r;
}

}  // namespace hopslope::lanes

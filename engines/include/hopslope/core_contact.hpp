#pragma once
// The core model's contact report, written once: the core adapter's contact() and the
// sweep's CoreBatch lanes both report it (lanes::contact_lanes() on ScalarOps here, on
// vectors there).
#include "hopslope/core_model.hpp"
#include "hopslope/detail/hop_cycle_lane.hpp"
#include "hopslope/engine.hpp"

namespace hopslope {

namespace lanes {
// The foot's penetration into the slope (normal n, as a SlopeFrame's) and whether the
// body's sphere touches it.
template <class O>
struct ContactLane {
  typename O::V penetration_m;
  typename O::M body_touched;
};
template <class O, class N>
[[gnu::always_inline]] inline ContactLane<O> contact_lanes(const SlopeFrame<N>& f, double foot_radius_m,
                                                           double body_radius_m, const HopperLane<O>& s) {
  using V = typename O::V;
  const V zero = O::splat(0.0);
  const V c = dot3<V>(f.nx, f.ny, f.nz, s.fpx, s.fpy, s.fpz) - foot_radius_m;
  // The body is a point mass here; it "touches" when its sphere would.
  return {O::sel(c < 0.0, -c, zero), dot3<V>(f.nx, f.ny, f.nz, s.bpx, s.bpy, s.bpz) - body_radius_m <= 0.0};
}
}  // namespace lanes

inline ContactReport core_contact_report(const CoreModel& m, const CoreState& st) {
  ContactReport r;
  r.normal_force_N = st.normal_force_N;
  const lanes::ContactLane<lanes::ScalarOps> c = lanes::contact_lanes<lanes::ScalarOps>(
      lanes::slope_frame(m.slope), m.hopper.foot_radius_m, m.hopper.body_radius_m, lanes::hopper_lane(st.s));
  r.penetration_m = c.penetration_m;
  r.body_touched_ground = c.body_touched;
  return r;
}

}  // namespace hopslope

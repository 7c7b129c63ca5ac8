#pragma once
// The core model's contact report, written once: the core adapter's contact() and the
// sweep's CoreBatch lanes both report it (their runs must stay bitwise equal).
#include "hopslope/core_model.hpp"
#include "hopslope/engine.hpp"

namespace hopslope {

// The sweep's SIMD lanes repeat this function's arithmetic for quiet samples
// (tools/src/sweep_core_lanes.cpp): a change here needs the same change there
// (tests/sweep_core_lanes_test.cpp fails on any bit that differs).
inline ContactReport core_contact_report(const CoreModel& m, const CoreState& st) {
  ContactReport r;
  r.normal_force_N = st.normal_force_N;
  const double c = m.slope.clearance(st.s.foot_pos_m, m.hopper.foot_radius_m);
  r.penetration_m = c < 0.0 ? -c : 0.0;
  // The body is a point mass here; it "touches" when its sphere would.
  r.body_touched_ground = m.slope.clearance(st.s.body_pos_m, m.hopper.body_radius_m) <= 0.0;
  return r;
}

}  // namespace hopslope

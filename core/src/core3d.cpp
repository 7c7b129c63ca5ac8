// The 3-D core (core3d.hpp): the shared kernel's sample (core_kernel.hpp) instantiated in
// space, on a `double` lane with y components. Each sum keeps the planar order with the y
// terms in the middle: with y = 0 they add ±0, so a planar scenario gives the planar core's
// bits (tests/core3d_test.cpp checks a whole run sample by sample, and the bits of runs
// that leave the x–z plane against the 3-D sample as it was first written).
#include "hopslope/core3d.hpp"

#include "core_kernel.hpp"

namespace hopslope {

namespace {

using core_kernel::Lane;
using core_kernel::ScalarOps;

Actuation actuation_of(const Vec3& force_on_body_N) {
  Actuation a;
  a.force_on_body_N = force_on_body_N;
  return a;
}

}  // namespace

// flatten: the kernel inlined whole into the step, as core_step() has it (GCC would keep the
// spatial instantiation of forces_and_contact() out of line, its result passed in memory).
[[gnu::flatten]] void core3_step(const CoreModel& m, CoreState& st, const Vec3& force_on_body_N) {
  // The constants read off the model as they are used, as core_step() does.
  const core_kernel::ModelConsts c{m};
  Lane<ScalarOps, 3> s = core_kernel::lane_of<3>(st, actuation_of(force_on_body_N));
  if (c.eq1()) core_kernel::step_lane<ScalarOps, true, true>(c, s);
  else core_kernel::step_lane<ScalarOps, false, true>(c, s);
  core_kernel::store_lane(s, st);
  ++st.sample;
  st.time_s = static_cast<double>(st.sample) * m.dt_s;
}

[[gnu::flatten]] void core3_run(const CoreModel& m, CoreState& st, const Vec3& force_on_body_N, long long samples) {
  if (samples <= 0) return;
  // As core_run(): the state in registers, the diagnostics written by the last sample.
  const core_kernel::Consts c = core_kernel::consts_of(m);
  Lane<ScalarOps, 3> s = core_kernel::lane_of<3>(st, actuation_of(force_on_body_N));
  for (long long i = 1; i < samples; ++i) {
    if (c.eq1()) core_kernel::step_lane<ScalarOps, true, false>(c, s);
    else core_kernel::step_lane<ScalarOps, false, false>(c, s);
  }
  if (c.eq1()) core_kernel::step_lane<ScalarOps, true, true>(c, s);
  else core_kernel::step_lane<ScalarOps, false, true>(c, s);
  core_kernel::store_lane(s, st);
  st.sample += samples;
  st.time_s = static_cast<double>(st.sample) * m.dt_s;
}

}  // namespace hopslope

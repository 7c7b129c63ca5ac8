// The conformance suite (docs/definition.md §7) on the MuJoCo adapter, with the tolerances it declares (mujoco_tolerances.cpp).
// MuJoCo's "Euler" is semi-implicit (v += a dt, then q += v_new dt), so the integrator's
// analytic tolerances come from semi_implicit_euler_tolerances() (conformance_tolerances.hpp); RK4
// (mujoco.integrator = 1) would remove them. Measured values (this suite, default
// settings, 2.2.2) are beside each; ENGINE.md says how they were measured.
#include "conformance_gtest.hpp"

namespace hopslope::testing {
INSTANTIATE_TEST_SUITE_P(MuJoCo, Conformance, ::testing::Values(ConformanceCase{"mujoco"}),
                         CaseName);

}  // namespace hopslope::testing

// The docs/definition.md §7 conformance suite against the ODE adapter, with the tolerances it declares (ode_tolerances.cpp).
// ODE integrates semi-implicit Euler, so the integrator's analytic tolerances come from
// semi_implicit_euler_tolerances() (conformance_tolerances.hpp). Measured values are in
// engines/ode/ENGINE.md ("Conformance") and docs/results.md.
#include "conformance_gtest.hpp"

namespace hopslope::testing {
INSTANTIATE_TEST_SUITE_P(Ode, Conformance, ::testing::Values(ConformanceCase{"ode"}), CaseName);

}  // namespace hopslope::testing

// The docs/definition.md §7 conformance suite against the Simbody adapter, with the
// tolerances it declares (simbody_tolerances.cpp; reasons in ENGINE.md).
#include "conformance_gtest.hpp"

namespace hopslope::testing {
INSTANTIATE_TEST_SUITE_P(Simbody, Conformance, ::testing::Values(ConformanceCase{"simbody"}), CaseName);

}  // namespace hopslope::testing

// The conformance suite on core, with the tolerances core declares (core_tolerances.cpp).
#include "conformance_gtest.hpp"

namespace hopslope::testing {

INSTANTIATE_TEST_SUITE_P(Core, Conformance, ::testing::Values(ConformanceCase{"core"}), CaseName);

}  // namespace hopslope::testing

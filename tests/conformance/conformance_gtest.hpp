#pragma once
// The conformance suite (conformance/, docs/definition.md §7) as GoogleTest cases: one
// TEST_P per check, run against the engine the instantiating file names, with the
// tolerances that engine declares (its <name>_conformance_tolerances()):
//
//   #include "conformance_gtest.hpp"
//   namespace hopslope::testing {
//   INSTANTIATE_TEST_SUITE_P(Bullet, Conformance, ::testing::Values(ConformanceCase{"bullet"}), CaseName);
//   }
//
// `hopslope conformance --engine bullet` runs the same checks with the same tolerances.
#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "hopslope/conformance.hpp"

namespace hopslope::testing {

using conformance::FootLanding;

// The built-in engine's landing (conformance::land_foot_on_slope), for engines' own tests.
inline FootLanding land_foot_on_slope(const std::string& engine, double mu,
                                      const std::vector<std::pair<std::string, std::string>>& set = {}) {
  return conformance::land_foot_on_slope(EngineSet::builtin(), engine, mu, set);
}

struct ConformanceCase {
  std::string engine;
};

inline void PrintTo(const ConformanceCase& c, std::ostream* os) { *os << c.engine; }

class Conformance : public ::testing::TestWithParam<ConformanceCase> {};

inline std::string CaseName(const ::testing::TestParamInfo<ConformanceCase>& info) { return info.param.engine; }

}  // namespace hopslope::testing

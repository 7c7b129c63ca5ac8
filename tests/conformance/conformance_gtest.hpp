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
#include "hopslope/plugin.hpp"

namespace hopslope::testing {

using conformance::FootLanding;

// The engines the suite runs against: those built in and, for an engine built as a plugin
// (HOPSLOPE_ENGINE_<NAME>=PLUGIN), that engine loaded from its libhopslope_<name>.so by the
// loader hopslope uses (HOPSLOPE_CONFORMANCE_PLUGIN, the file's path, set by
// hopslope_conformance_test()): the shared object that ships is the one tested.
inline const EngineSet& conformance_engines() {
  static PluginSet plugins;
  static const EngineSet set = [] {
    EngineSet s = EngineSet::builtin();
#ifdef HOPSLOPE_CONFORMANCE_PLUGIN
    plugins.load(HOPSLOPE_CONFORMANCE_PLUGIN, s, "plugin");
#endif
    return s;
  }();
  return set;
}

// An engine's landing (conformance::land_foot_on_slope), for engines' own tests.
inline FootLanding land_foot_on_slope(const std::string& engine, double mu,
                                      const std::vector<std::pair<std::string, std::string>>& set = {}) {
  return conformance::land_foot_on_slope(conformance_engines(), engine, mu, set);
}

struct ConformanceCase {
  std::string engine;
};

inline void PrintTo(const ConformanceCase& c, std::ostream* os) { *os << c.engine; }

class Conformance : public ::testing::TestWithParam<ConformanceCase> {};

inline std::string CaseName(const ::testing::TestParamInfo<ConformanceCase>& info) { return info.param.engine; }

}  // namespace hopslope::testing

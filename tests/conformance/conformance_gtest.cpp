// One GoogleTest case per check of the conformance library (hopslope/conformance.hpp):
// each failed condition is a test failure, each measure a test property.
#include "conformance_gtest.hpp"

#include <string>

namespace hopslope::testing {
namespace {

void run(const char* name, const std::string& engine) {
  const conformance::Check* check = conformance::find_check(name);
  ASSERT_NE(check, nullptr) << "no conformance check " << name;
  const conformance::Target t = conformance::target_for(conformance_engines(), engine);
  const conformance::CheckResult r = conformance::run_check(*check, t);
  if (!r.skipped.empty()) GTEST_SKIP() << r.skipped;
  for (const conformance::Measure& m : r.measures) ::testing::Test::RecordProperty(m.quantity, format_double(m.value));
  for (const std::string& f : r.failures) ADD_FAILURE() << f;
}

#define HOPSLOPE_CONFORMANCE_CASE(name) \
  TEST_P(Conformance, name) { run(#name, GetParam().engine); }

HOPSLOPE_CONFORMANCE_CASE(FreeFlightCentreOfMassOnTheParabola)
HOPSLOPE_CONFORMANCE_CASE(FreeFlightSpringFrequencyAndEnergy)
HOPSLOPE_CONFORMANCE_CASE(FlatDropTouchdownTimeAndStanceDuration)
HOPSLOPE_CONFORMANCE_CASE(FootHoldsWhenMuAtLeastTanPhi)
HOPSLOPE_CONFORMANCE_CASE(FootSlidesAtTheCoulombAcceleration)
HOPSLOPE_CONFORMANCE_CASE(FootLandingInsideTheConeStopsWhereItLands)
HOPSLOPE_CONFORMANCE_CASE(MatchesCoreWithTheSameIntegratorBeforeFirstTouchdown)
HOPSLOPE_CONFORMANCE_CASE(MatchesCoreBeforeFirstTouchdown)
HOPSLOPE_CONFORMANCE_CASE(SaveRestoreRepeatsTheRun)
HOPSLOPE_CONFORMANCE_CASE(RestoreRefusesABadSnapshot)
HOPSLOPE_CONFORMANCE_CASE(DeterministicAcrossInstances)
HOPSLOPE_CONFORMANCE_CASE(ReportsItsSettings)
HOPSLOPE_CONFORMANCE_CASE(DeclaredCapabilitiesHold)
HOPSLOPE_CONFORMANCE_CASE(RejectsUnknownEngineOption)
HOPSLOPE_CONFORMANCE_CASE(FreeFlightInSpaceCentreOfMassOnTheParabola)
HOPSLOPE_CONFORMANCE_CASE(FootSticksInsideTheConeInEveryDirection)
HOPSLOPE_CONFORMANCE_CASE(FootSlidesAtAnAngleToTheFallLine)

// Every check of the library has a case above (a check added there and not here fails).
TEST(ConformanceSuite, EveryCheckHasAGoogleTestCase) {
  const ::testing::UnitTest* u = ::testing::UnitTest::GetInstance();
  for (const conformance::Check& c : conformance::checks()) {
    bool found = false;
    for (int i = 0; i < u->total_test_suite_count(); ++i) {
      const ::testing::TestSuite* s = u->GetTestSuite(i);
      for (int k = 0; k < s->total_test_count(); ++k) {
        const std::string n = s->GetTestInfo(k)->name();
        found = found || n.rfind(std::string(c.name) + "/", 0) == 0;
      }
    }
    EXPECT_TRUE(found) << c.name;
  }
}

}  // namespace
}  // namespace hopslope::testing

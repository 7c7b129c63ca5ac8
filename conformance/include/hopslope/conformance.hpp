#pragma once
// The engine conformance suite (docs/definition.md §7): analytic checks and the match with
// core before the first touchdown, run against one engine of an EngineSet with the
// tolerances it declares (EngineInfo::conformance). One implementation, two front ends:
// the ctest tests (tests/conformance/, one GoogleTest case per check) and
// `hopslope conformance` (tools/src/cmd_conformance.cpp).
#include <string>
#include <utility>
#include <vector>

#include "hopslope/engine.hpp"

namespace hopslope::conformance {

// One number a check compares with its tolerance.
struct Measure {
  std::string quantity;   // e.g. "flight_com_error_m"
  double value = 0.0;     // measured (an error: |value| is compared)
  double tolerance = 0.0; // passes when |value| <= tolerance
  bool passed = false;
};

struct CheckResult {
  std::string name;                   // e.g. "FreeFlightCentreOfMassOnTheParabola"
  std::vector<Measure> measures;      // each with its tolerance
  std::vector<std::string> failures;  // one line per failed condition; empty = passed
  bool passed() const { return failures.empty(); }
};

// What a check runs against: an engine of `engines` (created through it, so a plugin's
// engine is checked like a built-in one) and the tolerances it is held to. The reference
// runs use the engine "core" of the same set.
struct Target {
  const EngineSet* engines = nullptr;
  std::string engine;
  ConformanceTolerances tol;
};
// The target for `engine` with the tolerances it declares; throws ParamError("engine")
// if it is not in the set.
Target target_for(const EngineSet& engines, const std::string& engine);

struct Check {
  const char* name;
  const char* what;  // one line: what is checked
  CheckResult (*run)(const Target&);
};

// Every check, in the order they run.
const std::vector<Check>& checks();
// nullptr if no check has this name.
const Check* find_check(const std::string& name);
// Runs one check; an exception from the engine is a failure of that check (ParamError too:
// a conforming engine accepts every scenario the suite builds).
CheckResult run_check(const Check& check, const Target& t);

// The foot alone dropped onto the slope with Coulomb mu (each "set" is a parameter or
// engine setting for that run, as for --set); shared with engines' own extra tests.
struct FootLanding {
  double touchdown_s = -1.0;              // time of the first sample in stance; < 0: never landed
  double moved_after_touchdown_m = 0.0;   // max |along-slope displacement| over 0.05 s after it
  double rest_along_m = 0.0;              // along-slope position 0.05 s after it
  bool stayed_in_stance = false;
};
FootLanding land_foot_on_slope(const EngineSet& engines, const std::string& engine, double mu,
                               const std::vector<std::pair<std::string, std::string>>& set = {});

}  // namespace hopslope::conformance

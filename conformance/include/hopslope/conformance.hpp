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
  // Not empty: the check does not apply to this engine, and says why (a check in space on
  // an engine without a 3-D scene); it has no measures and counts as passed.
  std::string skipped;
  bool passed() const { return failures.empty(); }
};

// What a check runs against: an engine of `engines` (created through it, so a plugin's
// engine is checked like a built-in one) and the tolerances it is held to. The reference
// runs use the engine "core" of the same set.
struct Target {
  const EngineSet* engines = nullptr;
  std::string engine;
  ConformanceTolerances tol;
  // Engine settings ("<engine>.<key>", value as text) put into every scenario the engine
  // under test is created with (not the reference core's): to measure a non-default setting
  // (`hopslope conformance --set`). The tolerances stay the ones declared for the defaults.
  std::vector<std::pair<std::string, std::string>> settings;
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

// The foot alone sliding at an angle to the fall line of a slope at a 30° heading (the check
// FootSlidesAtAnAngleToTheFallLine; shared with the engines' own tests): resting 1 µm above
// slope30's 30° slope with Coulomb mu kSlideMu, pushed for 10 ms by a pull in the slope's plane
// to 0.5 m/s at `angle_deg_from_downhill` (from the fall line, downhill, toward the slope's
// `across`), released for 1 ms, then measured over 2 ms against the exact Coulomb slide
// a = −g sin(phi) t − mu g cos(phi) v̂ (t uphill along the fall line, v̂ the slip direction).
inline constexpr double kSlideMu = 0.3;
inline constexpr double kSlideAnglesDeg[] = {0.0, 30.0, 60.0, 90.0, 135.0};
struct SlideMeasure {
  bool in_stance = false;            // in stance every sample of the measured 2 ms
  long long flight_samples = 0;      // samples in flight among them
  double max_clearance_m = 0.0;      // the foot's largest clearance from the slope over them
  double speed_m_s = 0.0;            // mean slip speed over them
  double angle_deg = 0.0;            // the slip's mean angle from downhill (the set-up)
  double direction_error_deg = 0.0;  // friction force against −v̂, signed (+ counter-clockwise seen from above)
  double decel_rel_error = 0.0;      // |a − a_exact| / |a_exact|, a the tangential acceleration
  double friction_rel_error = 0.0;   // |f| / (mu g cos phi) − 1, f the friction per unit mass
};
SlideMeasure measure_slide(const EngineSet& engines, const std::string& engine, double angle_deg_from_downhill,
                           const std::vector<std::pair<std::string, std::string>>& set = {});

}  // namespace hopslope::conformance

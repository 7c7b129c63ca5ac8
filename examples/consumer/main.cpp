// hopslope as a library: one run of a built-in scenario on one engine through
// run_scenario(), the way `hopslope run --scenario NAME --engine ENGINE --set KEY=VALUE ...`
// does it, printing the status, the drifts at full precision (%.17g) and the hop count.
// Usage: hopslope_consumer SCENARIO ENGINE [KEY=VALUE ...]
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENARIO ENGINE [KEY=VALUE ...]\n", argv[0]);
    return 2;
  }
  try {
    hopslope::Scenario sc = hopslope::load_scenario(argv[1]);
    hopslope::apply_overrides(sc, std::vector<std::string>(argv + 3, argv + argc));
    const hopslope::RunResult r = hopslope::run_scenario(sc, argv[2]);
    std::printf("engine %s\nstatus %s\n", r.engine.c_str(), hopslope::to_string(r.status));
    std::printf("drift_m %.17g\ncom_drift_m %.17g\n", r.metrics.drift_m, r.metrics.com_drift_m);
    std::printf("hops %d\n", r.metrics.hops);
    return r.status == hopslope::RunStatus::ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hopslope_consumer: %s\n", e.what());
    return 2;
  }
}

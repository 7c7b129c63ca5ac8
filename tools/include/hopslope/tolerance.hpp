#pragma once
// hopslope tolerance: per engine x control mode, the largest level of one knob (a `--set`
// key) whose fall probability is at most a criterion at a stated confidence (the Wilson
// interval's upper bound), found by bisection between two bounds and confirmed on a
// held-out block of seeds disjoint from the search seeds. Every evaluation (one level, one
// block of seeds, one engine and mode) is a generated sweep spec run through the sweep
// machinery into its own folder under the work folder, so an interrupted search resumes
// with the records it has (docs/results.md, section 9).
#include <CLI/CLI.hpp>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "hopslope/plugin.hpp"

namespace hopslope::tolerance {

// The Wilson score interval of k events in n trials at two-sided confidence `confidence`
// (z = the normal quantile of 1 - (1 - confidence)/2; 1.95996 at 0.95).
struct Interval {
  double lo = 0.0, hi = 1.0;
};
double normal_quantile(double p);
Interval wilson(long long k, long long n, double confidence);

// What one evaluation concluded: shown at or below the criterion (the upper bound is),
// shown above it (the lower bound is above), or neither after every seed block allowed.
enum class Verdict { pass, fail, unresolved };
Verdict classify(long long k, long long n, double criterion, double confidence);

// The next level of a bisection between a passing and a failing level: the geometric
// mean on a log scale, the arithmetic mean on a linear one.
double midpoint(double a, double b, bool log_scale);
// Whether the bracket [a, b] is as narrow as asked: |b - a| <= resolution (linear), or
// max/min <= 1 + resolution (log).
bool converged(double a, double b, bool log_scale, double resolution);

struct ToleranceCli;
std::shared_ptr<ToleranceCli> add_tolerance_command(CLI::App& app);
// After parsing: true if `tolerance` was given; then `rc` is its exit status. `argv`: the
// command line, for the provenance of the files written.
bool run_tolerance_command(const ToleranceCli& cli, const std::atomic<int>* stop, EngineSet& engines,
                           PluginSet& plugins, const std::vector<std::string>& argv, int& rc);

}  // namespace hopslope::tolerance

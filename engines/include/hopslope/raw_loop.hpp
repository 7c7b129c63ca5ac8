#pragma once
// An engine folder's raw loop (engines/<name>/<name>_raw_bench.cpp): the adapter's scene
// for a scenario stepped straight against the SDK, nothing of hopslope's per-sample work
// around it, so that the benchmark suite can time it beside the adapter. The engine folder
// defines `RawLoop raw_loop_<name>()` (hopslope_raw_bench() in engines/CMakeLists.txt);
// bench/ lists the ones built and registers them. Nothing here knows of bench/ or of
// Google Benchmark: the arrow points from bench/ to the engines.
#include "hopslope/hopper.hpp"
#include "hopslope/params.hpp"

namespace hopslope {

struct RawLoop {
  const char* engine;
  // The scene for `sc` stepped `steps` samples from the start, actuation zero; the final
  // state out (bench/ checks it against the adapter's, bit for bit).
  HopperState (*run)(const Scenario& sc, long long steps);
  // Whether the engine has a 3-D scene (scene_3d = 1) to time as well.
  bool three_d;
};

}  // namespace hopslope

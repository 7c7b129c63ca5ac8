# hopslope_run: the run library, between the engines and the tools. What one run is (the
# runner's loop: engine, sensing layer, compensator, health checks, metrics) and the paths
# that make many runs (run_many on the thread pool; run_core_lanes, many core runs as lanes
# of one CoreBatch). It knows the Engine interface and the
# registry, never an engine SDK; tools/ (the command line, reports, sweeps) builds on it.
add_library(hopslope_run
  src/runner.cpp
  src/controller_registry.cpp
  src/health.cpp
  src/metrics.cpp
  src/sensing.cpp
  src/batch.cpp
  src/sweep_core_lanes.cpp
  src/controllers/raibert.cpp
)
target_include_directories(hopslope_run PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(hopslope_run PUBLIC cxx_std_20)
find_package(Threads REQUIRED)
target_link_libraries(hopslope_run PUBLIC hopslope_engine_api Threads::Threads PRIVATE hopslope_warnings)

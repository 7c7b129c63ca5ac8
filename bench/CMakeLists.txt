# The Google Benchmark suite (issue 4): step throughput of every built engine, the
# adapter overhead against raw engine loops, and the core's single and batch rates.
# Benchmarks only: nothing here is registered with ctest.
find_package(benchmark REQUIRED)

add_executable(hopslope_bench bench_main.cpp bench_core.cpp bench_engines.cpp)
target_link_libraries(hopslope_bench PRIVATE hopslope_engine_api hopslope_scenarios benchmark::benchmark
  hopslope_warnings)

# Raw loops straight against each SDK, only for the engines that are built. Each file
# rebuilds its adapter's scene; the SDK is linked here PRIVATE, as in the adapter.
if(TARGET hopslope_engine_bullet)
  pkg_check_modules(HOPSLOPE_BENCH_BULLET IMPORTED_TARGET bullet-float64)
  if(HOPSLOPE_BENCH_BULLET_FOUND)
    target_sources(hopslope_bench PRIVATE raw_bullet.cpp)
    target_link_libraries(hopslope_bench PRIVATE PkgConfig::HOPSLOPE_BENCH_BULLET)
    target_compile_definitions(hopslope_bench PRIVATE HOPSLOPE_BENCH_RAW_BULLET BT_USE_DOUBLE_PRECISION)
  endif()
endif()
if(TARGET hopslope_engine_ode AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/raw_ode.cpp)
  pkg_check_modules(HOPSLOPE_BENCH_ODE IMPORTED_TARGET ode)
  if(HOPSLOPE_BENCH_ODE_FOUND)
    target_sources(hopslope_bench PRIVATE raw_ode.cpp)
    target_link_libraries(hopslope_bench PRIVATE PkgConfig::HOPSLOPE_BENCH_ODE)
    target_compile_definitions(hopslope_bench PRIVATE HOPSLOPE_BENCH_RAW_ODE)
  endif()
endif()
if(TARGET hopslope_engine_mujoco AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/raw_mujoco.cpp)
  target_sources(hopslope_bench PRIVATE raw_mujoco.cpp)
  target_include_directories(hopslope_bench SYSTEM PRIVATE ${HOPSLOPE_MUJOCO_INCLUDE_DIR})
  target_link_libraries(hopslope_bench PRIVATE ${HOPSLOPE_MUJOCO_LIBRARY})
  target_compile_definitions(hopslope_bench PRIVATE HOPSLOPE_BENCH_RAW_MUJOCO)
endif()

# The Google Benchmark suite: step throughput of every built engine, the
# adapter overhead against raw engine loops, and the core's single and batch rates.
# Benchmarks only: nothing here is registered with ctest.

add_executable(hopslope_bench bench_main.cpp bench_core.cpp bench_engines.cpp bench_sweep.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/raw_registry.cpp)
target_include_directories(hopslope_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hopslope_bench PRIVATE hopslope_run hopslope_bench_cases hopslope_scenarios benchmark::benchmark
  hopslope_warnings)

# Raw loops straight against each SDK live in their engine's folder
# (engines/<name>/<name>_raw_bench.cpp, hopslope_raw_bench() in engines/CMakeLists.txt);
# link every one that was built and generate the list of their registration calls.
get_property(_raw GLOBAL PROPERTY HOPSLOPE_RAW_BENCH_ENGINES)
set(HOPSLOPE_RAW_DECLS "")
set(HOPSLOPE_RAW_CALLS "")
foreach(_name ${_raw})
  target_link_libraries(hopslope_bench PRIVATE hopslope_raw_bench_${_name})
  string(APPEND HOPSLOPE_RAW_DECLS "RawLoop raw_loop_${_name}();\n")
  string(APPEND HOPSLOPE_RAW_CALLS "  register_raw_loop(raw_loop_${_name}());\n")
endforeach()
# The engines built as plugins (engines/CMakeLists.txt), loaded by bench_engines().
set(HOPSLOPE_BENCH_PLUGINS "")
foreach(_name ${HOPSLOPE_PLUGIN_ENGINES})
  string(APPEND HOPSLOPE_BENCH_PLUGINS "\"$<TARGET_FILE:hopslope_plugin_${_name}>\", ")
  add_dependencies(hopslope_bench hopslope_plugin_${_name})
endforeach()
configure_file(raw_registry.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/raw_registry.cpp.gen @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/raw_registry.cpp INPUT ${CMAKE_CURRENT_BINARY_DIR}/raw_registry.cpp.gen)

# The plugin ABI's cost: built-in core against the same physics loaded as a plugin
# (examples/core-plugin), interleaved in one run (bench_plugin.cpp).
add_executable(hopslope_bench_plugin bench_plugin.cpp)
target_include_directories(hopslope_bench_plugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hopslope_bench_plugin PRIVATE hopslope_engine_api hopslope_bench_cases hopslope_scenarios benchmark::benchmark
  hopslope_warnings)
target_compile_definitions(hopslope_bench_plugin PRIVATE
  HOPSLOPE_BENCH_PLUGIN="$<TARGET_FILE:hopslope_plugin_core_plugin>")
add_dependencies(hopslope_bench_plugin hopslope_plugin_core_plugin)

# A study (bench/README.md, "The SIMD bound"): the real kernel in registers beside a sketch
# of the per-sample pipeline as SIMD lanes, the lower bound on what the sweep's core lanes
# could reach. The one target that reaches into core/src, for the kernel and its lanes.
add_executable(hopslope_bench_simd_bound simd_bound.cpp)
target_include_directories(hopslope_bench_simd_bound PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(hopslope_bench_simd_bound PRIVATE hopslope_core benchmark::benchmark hopslope_warnings)

include(GoogleTest)

# Core: analytic checks of the paper's model and the pieces shared by every engine.
add_executable(core_tests
  core_model_test.cpp
  core3d_test.cpp
  compensator_test.cpp
  hop_cycle_test.cpp
  compensator_engines_test.cpp
  params_test.cpp
  determinism_test.cpp
  sensing_test.cpp
  touchdown_friction_test.cpp
  slope_estimator_test.cpp
  controller_test.cpp
  allocation_test.cpp
  alloc_counter.cpp
)
target_link_libraries(core_tests PRIVATE hopslope_run hopslope_scenarios GTest::gtest GTest::gtest_main
  hopslope_warnings)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

# The Raibert-style baseline controller: its law against analytic values, its settings,
# no allocation in command(), and a short hop on the core's slope30.
add_executable(raibert_tests raibert_test.cpp alloc_counter.cpp)
target_link_libraries(raibert_tests PRIVATE hopslope_run hopslope_scenarios GTest::gtest GTest::gtest_main
  hopslope_warnings)
gtest_discover_tests(raibert_tests DISCOVERY_TIMEOUT 60)

# The command-line tool: bad input, output files, JSON.
add_test(NAME cli_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:hopslope>)
set_tests_properties(cli_tests PROPERTIES TIMEOUT 300)

# The fast scalar path and the SIMD/threaded batch core give the same bits as core_step.
add_executable(core_batch_test core_batch_test.cpp thread_pool_test.cpp)
target_link_libraries(core_batch_test PRIVATE hopslope_core hopslope_scenarios GTest::gtest GTest::gtest_main
  hopslope_warnings)
gtest_discover_tests(core_batch_test DISCOVERY_TIMEOUT 60)

# hopslope's atan2 against libquadmath's atan2q (GCC's, beside libstdc++), on every lane
# type; it reads the kernel's private lane types.
add_executable(atan2_test atan2_test.cpp)
target_include_directories(atan2_test PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(atan2_test PRIVATE hopslope_core GTest::gtest GTest::gtest_main quadmath hopslope_warnings)
gtest_discover_tests(atan2_test DISCOVERY_TIMEOUT 60)

# Design rules: SDK headers only inside their adapter's folder, no engine named in the
# engine-agnostic code, one registry line per engine.
add_test(NAME layout_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layout_test.sh ${PROJECT_SOURCE_DIR})

# Reliability: numerical health on every engine, extreme values, the scenario parser.
add_executable(reliability_tests health_test.cpp scenario_file_test.cpp)
target_link_libraries(reliability_tests PRIVATE hopslope_run hopslope_scenarios GTest::gtest GTest::gtest_main
  hopslope_warnings)
gtest_discover_tests(reliability_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
  TEST_FILTER "-Health.OdeInternalErrorIsAnExceptionNotAnAbort")
# ODE cannot free a step it was jumped out of: this one test leaves those objects on purpose.
add_test(NAME Health.OdeInternalErrorIsAnExceptionNotAnAbort COMMAND reliability_tests
  --gtest_filter=Health.OdeInternalErrorIsAnExceptionNotAnAbort)
set_tests_properties(Health.OdeInternalErrorIsAnExceptionNotAnAbort PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/ode_after_error.lsan")

# The scenario parser under mutated input: 10 000 files from a fixed seed, bounded in time
# (in the sanitizer build this is the ASan/UBSan fuzz run of ./setup.sh test).
add_executable(scenario_fuzz scenario_fuzz.cpp)
target_link_libraries(scenario_fuzz PRIVATE hopslope_scenarios hopslope_warnings)
add_test(NAME scenario_fuzz COMMAND scenario_fuzz --cases 10000 --seconds 120)
set_tests_properties(scenario_fuzz PROPERTIES TIMEOUT 300)
# Sweep specs under mutated input: 10 000 mutations of the bundled specs (in the sanitizer
# build, under ASan/UBSan): each loads (and a small one expands into a plan) or is refused
# with a one-line ParamError, the CLI's exit 0 or 2.
add_executable(spec_fuzz spec_fuzz.cpp)
target_link_libraries(spec_fuzz PRIVATE hopslope_tools hopslope_warnings)
add_test(NAME spec_fuzz COMMAND spec_fuzz --cases 10000 --seconds 120 ${PROJECT_SOURCE_DIR}/sweeps/slope_mu.json
  ${PROJECT_SOURCE_DIR}/sweeps/tilt_gamma.json ${PROJECT_SOURCE_DIR}/sweeps/dt.json
  ${PROJECT_SOURCE_DIR}/sweeps/core_throughput.json)
set_tests_properties(spec_fuzz PROPERTIES TIMEOUT 300)
# Mutated specs through the binary (spec_fuzz --write, then hopslope sweep SPEC): exits only
# 0 or 2, every 2 one "hopslope: bad input" line (tests/spec_fuzz_cli.sh).
add_test(NAME spec_fuzz_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spec_fuzz_cli.sh $<TARGET_FILE:hopslope>
  $<TARGET_FILE:spec_fuzz>)
set_tests_properties(spec_fuzz_cli PROPERTIES TIMEOUT 300)

# The promises of the README, as a user meets them: no shell, output as a transaction
# (SIGKILL at each step of publishing, SIGINT/SIGTERM, concurrent runs, planted links),
# checked writes (/dev/full, closed stdout), bad files, engine health through the CLI.
add_test(NAME reliability_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reliability_test.sh $<TARGET_FILE:hopslope>
  $<TARGET_FILE:scenario_fuzz>)
set_tests_properties(reliability_cli PROPERTIES TIMEOUT 600)

# The tools' own pieces: the run plan, the benchmark cases' accuracy study.
add_executable(tools_tests run_plan_test.cpp bench_cases_test.cpp result_fields_test.cpp)
target_link_libraries(tools_tests PRIVATE hopslope_tools hopslope_bench_cases GTest::gtest GTest::gtest_main
  hopslope_warnings)
target_compile_definitions(tools_tests PRIVATE HOPSLOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tools_tests DISCOVERY_TIMEOUT 60)

# hopslope sweep: the core batch path (CoreBatch + a compensator per lane) equals single
# runs bit for bit; bad specs; sharded (GNU parallel), killed and resumed sweeps merge to
# the bytes of one uninterrupted run.
add_executable(sweep_tests sweep_core_lanes_test.cpp sweep_plumbing_test.cpp)
target_link_libraries(sweep_tests PRIVATE hopslope_tools GTest::gtest GTest::gtest_main hopslope_warnings)
gtest_discover_tests(sweep_tests DISCOVERY_TIMEOUT 60)
add_test(NAME sweep_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:hopslope>)
set_tests_properties(sweep_cli PROPERTIES TIMEOUT 300)

# The physics claims as the paper states them (hopslope paper's reductions) and the
# tolerance finder on core.
add_test(NAME claims_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/claims_test.sh $<TARGET_FILE:hopslope>)
set_tests_properties(claims_cli PROPERTIES TIMEOUT 300)
# report.html of a compare, a run in space and a sweep in headless Chromium with the network
# off: every run rendered, every plot decoded, the canvases drawn (tests/report_html_test.sh).
# Skips (exit 77) where chromium is not installed (./setup.sh test installs it).
add_test(NAME report_html COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_html_test.sh $<TARGET_FILE:hopslope>)
set_tests_properties(report_html PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# Every output kind against its JSON Schema in docs/schema/; a removed required key fails.
add_test(NAME output_schemas COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/schema_test.sh $<TARGET_FILE:hopslope>
  ${PROJECT_SOURCE_DIR}/docs/schema)
set_tests_properties(output_schemas PROPERTIES TIMEOUT 300)
# --trajectory-format hdf5: the HDF5 trajectories equal the CSVs bit for bit, with units and
# provenance, and validate; the refusals (tests/hdf5_trajectory_test.sh). Skips (77) without h5py.
add_test(NAME hdf5_trajectory COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hdf5_trajectory_test.sh $<TARGET_FILE:hopslope>
  ${PROJECT_SOURCE_DIR}/docs/schema)
set_tests_properties(hdf5_trajectory PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)

# Engine plugins: the loader's refusals (each one message, exit 2, nothing written) with
# deliberately broken plugins built here, and the example plugin through every command.
foreach(_variant broken_abi broken_layout no_entry throwing clash frozen segv_step abort_step exit0_step hang_step)
  hopslope_add_engine_plugin(${_variant} SOURCES plugins/broken_plugin.cpp
    OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins NO_INSTALL)
  string(TOUPPER ${_variant} _define)
  target_compile_definitions(hopslope_plugin_${_variant} PRIVATE ${_define})
endforeach()
# Controllers on the command line: the listing, every refusal (unknown controller or setting,
# out of range, a setting of a controller not in the run, bad controller plugins), a
# controller that throws, compare --controllers, a sweep's controller axis; the example
# controller plugin (examples/controller-plugin) and test controller plugins built here.
foreach(_variant zero thrower ctl_layout ctl_clash ctl_neither ctl_both)
  hopslope_add_engine_plugin(${_variant} SOURCES plugins/controller_plugins.cpp
    OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins NO_INSTALL)
  string(TOUPPER ${_variant} _define)
  target_compile_definitions(hopslope_plugin_${_variant} PRIVATE ${_define})
  target_include_directories(hopslope_plugin_${_variant} PRIVATE $<TARGET_PROPERTY:hopslope_run,INTERFACE_INCLUDE_DIRECTORIES>)
endforeach()
add_test(NAME controller_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/controller_cli_test.sh $<TARGET_FILE:hopslope>
  ${CMAKE_CURRENT_BINARY_DIR}/plugins $<TARGET_FILE:hopslope_plugin_leg_hold> ${PROJECT_SOURCE_DIR}/docs/schema)
set_tests_properties(controller_cli PROPERTIES TIMEOUT 300)
add_test(NAME plugin_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.sh $<TARGET_FILE:hopslope>
  ${CMAKE_CURRENT_BINARY_DIR}/plugins $<TARGET_FILE:hopslope_plugin_core_plugin>)
set_tests_properties(plugin_cli PROPERTIES TIMEOUT 300)
# The engines built as plugins (siconos, simbody): not linked in, listed by engines --all,
# run by compare when named (tests/plugin_engines_test.sh; skips, 77, when none was built).
add_test(NAME plugin_engines COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_engines_test.sh $<TARGET_FILE:hopslope>
  ${HOPSLOPE_PLUGIN_ENGINES})
set_tests_properties(plugin_engines PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
# Case isolation: plugins that segfault, abort, exit(0) or hang in step() (tests/plugins).
add_test(NAME isolation COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/isolation_test.sh $<TARGET_FILE:hopslope>
  ${CMAKE_CURRENT_BINARY_DIR}/plugins)
set_tests_properties(isolation PROPERTIES TIMEOUT 300)
# Special files, one parser policy, records that prove what they are, exit statuses.
add_test(NAME records_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/records_test.sh $<TARGET_FILE:hopslope>
  ${CMAKE_CURRENT_BINARY_DIR}/plugins)
set_tests_properties(records_cli PROPERTIES TIMEOUT 300)
# The exit-status contract per subcommand, from a table over every subcommand --help lists:
# bad input 2 (one line, nothing written), a minimal good run 0, a read-only destination 1.
# hopslope export: bad input, the file whole or not at all, what the MJCF holds.
if("mujoco" IN_LIST HOPSLOPE_REGISTERED_ENGINES)
  add_test(NAME export_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/export_test.sh $<TARGET_FILE:hopslope>)
  set_tests_properties(export_cli PROPERTIES TIMEOUT 120)
endif()
add_test(NAME exit_status COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/exit_status_test.sh $<TARGET_FILE:hopslope>)
set_tests_properties(exit_status PROPERTIES TIMEOUT 300)
# A standard output that does not take the output (/dev/full, a pipe with no reader, a file on
# a full tmpfs): exit 1 naming the real errno, nothing published when it is known before;
# a pipe whose reader went away without --out: exit 141, silent.
add_test(NAME stdout_failure COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stdout_failure_test.sh $<TARGET_FILE:hopslope>)
set_tests_properties(stdout_failure PROPERTIES TIMEOUT 300)
# The small things a user hits: sweep --dry-run (the plan and an estimate, nothing written).
add_test(NAME small_things COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/small_things_test.sh $<TARGET_FILE:hopslope>)
# A destination that fills up (tmpfs mounts in unshare -rm; exit 77 = skipped where user
# namespaces are refused): exit 1 naming ENOSPC, no half-written or empty result folder, and
# --resume once there is room gives an uninterrupted sweep's bytes.
add_test(NAME full_disk COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/full_disk_test.sh $<TARGET_FILE:hopslope>)
set_tests_properties(full_disk PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
# Two sweeps started together into one new folder: a complete winner; the loser says the
# record log is being written (exit 1) or every record is done (exit 2), in one line.
add_test(NAME concurrent_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/concurrent_sweep_test.sh $<TARGET_FILE:hopslope>)
set_tests_properties(concurrent_sweep PROPERTIES TIMEOUT 300)

# cmake --install, then the example plugin built out of tree against the installed package
# and loaded by the installed binary (tests/install_test.sh).
add_test(NAME install_sdk COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
  ${CMAKE_CXX_COMPILER} "${CMAKE_BUILD_TYPE}" "${CMAKE_CXX_FLAGS}")
set_tests_properties(install_sdk PROPERTIES TIMEOUT 300)
# cmake --install, then examples/consumer built out of tree against the installed package
# (hopslope::run, run_scenario()) and compared with the installed `hopslope run --json`
# (tests/install_consumer_test.sh).
add_test(NAME install_consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} "${CMAKE_BUILD_TYPE}" "${CMAKE_CXX_FLAGS}")
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)

# The DART plugin (examples/dart-plugin) built out of tree against the installed package and
# DART, then conformance, compare, bench and sweep with it (tests/dart_plugin_test.sh). It
# skips (exit 77) where DART is not installed. Off in the sanitizer build (the asan preset):
# compiling against DART's headers is most of the test's time, DART itself is not
# instrumented, and the ci build already runs the same test. COST: started first, so that
# its compile overlaps the other tests.
option(HOPSLOPE_TEST_DART_PLUGIN "ctest: build and test the DART example plugin (skipped without DART)" ON)
if(HOPSLOPE_TEST_DART_PLUGIN)
  add_test(NAME dart_plugin COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dart_plugin_test.sh ${PROJECT_BINARY_DIR}
    ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} "${CMAKE_BUILD_TYPE}" "${CMAKE_CXX_FLAGS}")
  set_tests_properties(dart_plugin PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 COST 10000)
endif()

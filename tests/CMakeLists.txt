include(GoogleTest)

# Core: analytic checks of the paper's model and the pieces shared by every engine.
add_executable(core_tests
  core_model_test.cpp
  compensator_test.cpp
  params_test.cpp
  determinism_test.cpp
  allocation_test.cpp
  alloc_counter.cpp
)
target_link_libraries(core_tests PRIVATE hopslope_engine_api hopslope_scenarios GTest::gtest GTest::gtest_main
  hopslope_warnings)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

# The command-line tool: bad input, output files, JSON.
add_test(NAME cli_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:hopslope>)
set_tests_properties(cli_tests PROPERTIES TIMEOUT 300)

# The fast scalar path and the SIMD/threaded batch core give the same bits as core_step.
add_executable(core_batch_test core_batch_test.cpp)
target_link_libraries(core_batch_test PRIVATE hopslope_core hopslope_scenarios GTest::gtest GTest::gtest_main
  hopslope_warnings)
gtest_discover_tests(core_batch_test DISCOVERY_TIMEOUT 60)

# Design rules: SDK headers only inside their adapter's folder, no engine named in the
# engine-agnostic code, one registry line per engine.
add_test(NAME layout_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layout_test.sh ${PROJECT_SOURCE_DIR})

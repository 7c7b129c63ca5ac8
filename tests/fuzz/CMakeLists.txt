# The scenario parser and the sweep-spec parser under libFuzzer (clang, with AddressSanitizer
# and UBSan): a project of its own, because the main build is GCC's. It builds only what
# parsing needs: the parameter table (core/src/params.cpp) and the scenario loader with its
# embedded files; for sweep specs also the model, the registry with the core engine and
# the spec loader (spec_fuzz_deps below).
#   cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build/fuzz && build/fuzz/scenario_libfuzzer -runs=10000 build/fuzz/corpus scenarios
#   build/fuzz/spec_libfuzzer -runs=10000 build/fuzz/spec_corpus sweeps tests/fuzz/spec_seeds
# ./setup.sh test runs exactly this.
cmake_minimum_required(VERSION 3.25)
project(hopslope_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "hopslope fuzz: libFuzzer needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()
set(HOPSLOPE_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_compile_options(-ffp-contract=off -g -O1 -fsanitize=address,undefined,fuzzer-no-link
  -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)

add_library(hopslope_warnings INTERFACE)
target_compile_options(hopslope_warnings INTERFACE -Wall -Wextra -Werror)
find_package(nlohmann_json 3 REQUIRED)

add_library(hopslope_core STATIC ${HOPSLOPE_SOURCE}/core/src/params.cpp)
target_include_directories(hopslope_core PUBLIC ${HOPSLOPE_SOURCE}/core/include)
add_subdirectory(${HOPSLOPE_SOURCE}/scenarios scenarios)

add_executable(scenario_libfuzzer scenario_libfuzzer.cpp)
target_link_options(scenario_libfuzzer PRIVATE -fsanitize=fuzzer)
target_link_libraries(scenario_libfuzzer PRIVATE hopslope_scenarios hopslope_warnings)

# Sweep specs under libFuzzer (spec_libfuzzer.cpp): load_spec and make_plan need the model,
# the engine registry and one engine (make_plan creates each case's engine for its
# settings) and the parameter JSON of the case ids: those sources only. The core engine
# only: the registry is generated from the template engines/ uses, with that one row.
#   build/fuzz/spec_libfuzzer -runs=N build/fuzz/spec_corpus sweeps
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(Threads REQUIRED)
set(_decls "std::unique_ptr<Engine> make_core_engine(ModelPtr model);\nEngineCapabilities core_engine_capabilities();\nConformanceTolerances core_conformance_tolerances();\nstd::span<const OptionSpec> core_engine_options();\n")
set(_rows "      {\"core\", \"the paper's discrete-time two-mass model\", core_engine_capabilities(), &make_core_engine,\n       core_conformance_tolerances(), core_engine_options()},\n")
configure_file(${HOPSLOPE_SOURCE}/engines/src/engine_registry_generated.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/engine_registry_generated.cpp @ONLY)
set(PROJECT_VERSION 0.1.0)
configure_file(${HOPSLOPE_SOURCE}/engines/src/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/hopslope/version.hpp @ONLY)
set(_s ${HOPSLOPE_SOURCE})
add_library(spec_fuzz_deps STATIC
  ${_s}/core/src/model.cpp ${_s}/core/src/core_model.cpp ${_s}/core/src/core3d.cpp ${_s}/core/src/random.cpp
  ${_s}/engines/src/snapshot.cpp ${_s}/engines/src/touchdown_friction.cpp
  ${_s}/engines/src/engine_options.cpp ${_s}/engines/src/engine_registry.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/engine_registry_generated.cpp
  ${_s}/engines/core/core_engine.cpp ${_s}/engines/core/core_tolerances.cpp
  ${_s}/tools/src/sweep_spec.cpp ${_s}/tools/src/params_json.cpp
  # The controllers a spec may name (a "controller" axis or setting): the registry and the
  # built-in controllers, with what they are made of (the compensator, the plugin loader).
  ${_s}/run/src/controller_registry.cpp ${_s}/run/src/controllers/raibert.cpp
  ${_s}/core/src/compensator.cpp ${_s}/core/src/hop_cycle.cpp ${_s}/core/src/slope_estimator.cpp
  ${_s}/core/src/leg_atan2.cpp ${_s}/engines/src/plugin_loader.cpp)
target_include_directories(spec_fuzz_deps PUBLIC ${_s}/engines/include ${_s}/run/include ${_s}/tools/include
  ${_s}/conformance/include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_compile_definitions(spec_fuzz_deps PRIVATE HOPSLOPE_VERSION="0.1.0")
# The core batch's aligned allocator (in headers this includes) calls the sized, aligned
# operator delete, which GCC enables by default and clang 14 only with this flag.
target_compile_options(spec_fuzz_deps PUBLIC -fsized-deallocation)
target_link_libraries(spec_fuzz_deps PUBLIC hopslope_scenarios hopslope_core Eigen3::Eigen Threads::Threads
  nlohmann_json::nlohmann_json)
add_executable(spec_libfuzzer spec_libfuzzer.cpp)
target_link_options(spec_libfuzzer PRIVATE -fsanitize=fuzzer)
target_link_libraries(spec_libfuzzer PRIVATE spec_fuzz_deps hopslope_warnings)

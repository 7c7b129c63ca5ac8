cmake_minimum_required(VERSION 3.25)
project(hopslope VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HOPSLOPE_WERROR "Treat warnings as errors" OFF)
option(HOPSLOPE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HOPSLOPE_BUILD_BENCH "Build the Google Benchmark suite" ON)

# Reproducible floating point: no fused multiply-add contraction, so results are
# bitwise identical across compilers and optimisation levels on x86-64.
add_compile_options(-ffp-contract=off)

# Project warnings, applied per target through this interface library.
add_library(hopslope_warnings INTERFACE)
target_compile_options(hopslope_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${HOPSLOPE_WERROR}>:-Werror>)

find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)  # fixed-size vector types (hopslope/vec.hpp)
find_package(PkgConfig REQUIRED)

if(HOPSLOPE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(HOPSLOPE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# hopslope_add_engine_plugin(): the same function in the tree and in the installed package
# (engines built as plugins, engines/CMakeLists.txt, and the example plugins below).
include(cmake/HopslopeEnginePlugin.cmake)

add_subdirectory(core)
add_subdirectory(scenarios)
add_subdirectory(engines)
add_subdirectory(run)
add_subdirectory(bench/cases)
add_subdirectory(conformance)
add_subdirectory(tools)
add_subdirectory(python)  # the Python package hopslope (docs/python.md)

# ---- Engine plugins (hopslope/plugin.hpp): the same function in the tree and in the
# installed package. In the tree, plugins land in the build's lib/hopslope/plugins, the
# folder build/<preset>/tools/hopslope searches by name, and are not installed.
add_library(hopslope::core ALIAS hopslope_core)
add_library(hopslope::engines ALIAS hopslope_engine_api)
add_library(hopslope::run ALIAS hopslope_run)
add_library(hopslope::scenarios ALIAS hopslope_scenarios)
set(HOPSLOPE_PLUGIN_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/hopslope/plugins)
set(HOPSLOPE_PLUGIN_NO_INSTALL ON)
# The example plugin, also built out of tree against the installed package (tests/install_test.sh).
add_subdirectory(examples/core-plugin)
add_subdirectory(examples/controller-plugin)
unset(HOPSLOPE_PLUGIN_NO_INSTALL)

if(HOPSLOPE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HOPSLOPE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- cmake --install: the binary and its plot scripts (tools/), the public headers, the
# libraries a plugin links, the run library with the built-in engines (run_scenario()), the
# sweep specs and cluster scripts (share/hopslope/) and the CMake package
# (find_package(hopslope CONFIG); the targets are listed in cmake/hopslopeConfig.cmake.in). ----
# Plugins link the static libraries into a shared object: position-independent code,
# without semantic interposition so that nothing is lost to it in the binary itself.
foreach(_lib hopslope_core hopslope_engine_iface)
  set_target_properties(${_lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${_lib} PRIVATE -fno-semantic-interposition)
endforeach()
set_target_properties(hopslope_core PROPERTIES EXPORT_NAME core)
set_target_properties(hopslope_engine_iface PROPERTIES EXPORT_NAME engine_iface)
set_target_properties(hopslope_engine_api PROPERTIES EXPORT_NAME engines)
set_target_properties(hopslope_run PROPERTIES EXPORT_NAME run)
set_target_properties(hopslope_scenarios PROPERTIES EXPORT_NAME scenarios)
# Every enabled engine adapter and the libraries it adds (engines/CMakeLists.txt).
get_property(HOPSLOPE_EXPORTED_LIBRARIES GLOBAL PROPERTY HOPSLOPE_EXPORTED_LIBRARIES)
install(TARGETS hopslope_core hopslope_engine_iface hopslope_warnings hopslope_engine_api hopslope_run
  hopslope_scenarios ${HOPSLOPE_EXPORTED_LIBRARIES} EXPORT hopslopeTargets
  ARCHIVE DESTINATION lib INCLUDES DESTINATION include)
# json_input.hpp is not installed: it is the scenario reader's own (nlohmann::json).
install(DIRECTORY core/include/hopslope engines/include/hopslope conformance/include/hopslope
  run/include/hopslope scenarios/include/hopslope
  DESTINATION include FILES_MATCHING PATTERN "*.hpp" PATTERN "json_input.hpp" EXCLUDE)
# The sweep specs (hopslope sweep <prefix>/share/hopslope/sweeps/NAME.json) and the Slurm
# scripts (<prefix>/share/hopslope/cluster/submit_sweep.sh; they find each other by their
# own folder, and the binary as $HOPSLOPE or on PATH).
install(DIRECTORY sweeps/ DESTINATION share/hopslope/sweeps FILES_MATCHING PATTERN "*.json")
install(DIRECTORY tools/cluster/ DESTINATION share/hopslope/cluster USE_SOURCE_PERMISSIONS)
install(FILES ${PROJECT_BINARY_DIR}/include/hopslope/version.hpp DESTINATION include/hopslope)
install(EXPORT hopslopeTargets NAMESPACE hopslope:: DESTINATION lib/cmake/hopslope)
include(CMakePackageConfigHelpers)
set(CMAKE_INSTALL_BINDIR bin)
set(HOPSLOPE_INSTALL_SHAREDIR share/hopslope)
set(HOPSLOPE_PLUGIN_ABI_VERSION 1)
file(STRINGS engines/include/hopslope/plugin.hpp _abi REGEX "^#define HOPSLOPE_PLUGIN_ABI_VERSION ")
string(REGEX REPLACE ".* ([0-9]+)u$" "\\1" HOPSLOPE_PLUGIN_ABI_VERSION "${_abi}")
# What the package config must find for the exported engine adapters' SDKs.
get_property(HOPSLOPE_PACKAGE_DEPENDENCIES GLOBAL PROPERTY HOPSLOPE_PACKAGE_DEPENDENCIES)
configure_package_config_file(cmake/hopslopeConfig.cmake.in ${PROJECT_BINARY_DIR}/hopslopeConfig.cmake
  INSTALL_DESTINATION lib/cmake/hopslope PATH_VARS CMAKE_INSTALL_BINDIR HOPSLOPE_INSTALL_SHAREDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hopslopeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hopslopeConfig.cmake ${PROJECT_BINARY_DIR}/hopslopeConfigVersion.cmake
  cmake/HopslopeEnginePlugin.cmake DESTINATION lib/cmake/hopslope)

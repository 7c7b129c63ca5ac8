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
find_package(PkgConfig REQUIRED)

if(HOPSLOPE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(HOPSLOPE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(core)
add_subdirectory(scenarios)
add_subdirectory(engines)
add_subdirectory(bench/cases)
add_subdirectory(tools)
if(HOPSLOPE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HOPSLOPE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

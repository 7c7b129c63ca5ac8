# The scenario parser under libFuzzer (clang, with AddressSanitizer and UBSan): a project of
# its own, because the main build is GCC's. It builds only what parsing needs: the
# parameter table (core/src/params.cpp) and the scenario loader with its embedded files.
#   cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build/fuzz && build/fuzz/scenario_libfuzzer -runs=10000 build/fuzz/corpus scenarios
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

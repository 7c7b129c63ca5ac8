# A program that calls hopslope as a library, built against an installed hopslope only:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
# (tests/install_consumer_test.sh builds it so and compares it with `hopslope run --json`).
cmake_minimum_required(VERSION 3.25)
project(hopslope_consumer LANGUAGES CXX)

find_package(hopslope 0.1 CONFIG REQUIRED)

add_executable(hopslope_consumer main.cpp)
# hopslope::run: run_scenario() with the built-in engines; hopslope::scenarios: the built-in
# scenarios (load_scenario). Both carry C++20 in their compile features. The libraries are
# compiled with -ffp-contract=off (bitwise-reproducible results); code of one's own that must
# agree with hopslope bit for bit is compiled so too.
target_link_libraries(hopslope_consumer PRIVATE hopslope::run hopslope::scenarios)
target_compile_options(hopslope_consumer PRIVATE -ffp-contract=off)

# The conformance suite as a library: the ctest tests (tests/conformance/) and
# `hopslope conformance` both call it; plugins' own tests may too (it is installed).
add_library(hopslope_conformance src/conformance.cpp)
target_include_directories(hopslope_conformance PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(hopslope_conformance PUBLIC hopslope_engine_api hopslope_scenarios PRIVATE hopslope_warnings)

# The Simbody adapter: Simbody 3.7 from Debian's libsimbody-dev, through its CMake package
# (SimbodyConfig.cmake: imported targets SimTKsimbody, SimTKmath, SimTKcommon; an imported
# target's include folder is a SYSTEM include, so -Werror and -Wpedantic see only our code).
# Simbody 3.7's headers are not valid C++20 (its index types' operator== is ambiguous with
# C++20's reversed candidates: an error in GCC 12), so the one file that includes them,
# simbody_world.cpp, is built as C++17 in its own library; everything else reaches Simbody
# through simbody_world.hpp (no Simbody types).
find_package(Simbody 3.7 CONFIG QUIET)
if(NOT Simbody_FOUND)
  hopslope_engine_unavailable(simbody "Simbody not found (find_package(Simbody CONFIG); Debian: libsimbody-dev)")
endif()
message(STATUS "hopslope: Simbody ${Simbody_VERSION}")

add_library(hopslope_simbody_world STATIC simbody_world.cpp)
set_target_properties(hopslope_simbody_world PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
# Debian's Simbody library is built without NDEBUG, and its headers' class layouts depend on
# it (StateImpl.h: CacheEntryInfo has version members only #ifndef NDEBUG): the header and
# the library must agree, or realizeTopology() writes past an object (a crash in Release).
target_compile_options(hopslope_simbody_world PRIVATE -UNDEBUG)
target_link_libraries(hopslope_simbody_world PRIVATE hopslope_warnings SimTKsimbody)

add_library(hopslope_engine_simbody STATIC simbody_engine.cpp simbody_tolerances.cpp)
target_link_libraries(hopslope_engine_simbody PRIVATE hopslope_engine_iface hopslope_warnings hopslope_simbody_world)
if(HOPSLOPE_ENGINE_AS_PLUGIN)
  # Linked into libhopslope_simbody.so (engines/CMakeLists.txt): position-independent.
  set_target_properties(hopslope_engine_simbody hopslope_simbody_world PROPERTIES POSITION_INDEPENDENT_CODE ON)
else()
  # Linked in and installed (the adapter links it); the package config finds Simbody's imported targets.
  hopslope_engine_export(hopslope_simbody_world)
  hopslope_engine_dependency("find_dependency(Simbody 3.7 CONFIG)")
endif()
hopslope_conformance_test(simbody simbody_conformance_test.cpp)
hopslope_raw_bench(simbody simbody_raw_bench.cpp LIBS hopslope_simbody_world)

# The Siconos adapter (Debian libsiconos-kernel-dev 4.4, with libsiconos-numerics-dev).
# Debian ships no CMake package or pkg-config file for Siconos: the header and the two
# libraries are found directly and linked PRIVATE.
#
# Siconos 4.4's headers include Boost.uBLAS 1.74, which calls std::allocator::construct,
# removed in C++20: they compile only as C++17. So the one file that includes them,
# siconos_scene.cpp, is its own static library built as C++17, behind a header that names no
# Siconos type (siconos_scene.hpp); the adapter and the raw loop stay C++20. The Siconos
# headers are SYSTEM: hopslope's warnings are not applied to them.
find_path(HOPSLOPE_SICONOS_INCLUDE_DIR siconos/kernel/SiconosKernel.hpp)
find_library(HOPSLOPE_SICONOS_KERNEL_LIBRARY NAMES siconos_kernel)
find_library(HOPSLOPE_SICONOS_NUMERICS_LIBRARY NAMES siconos_numerics)
if(NOT HOPSLOPE_SICONOS_INCLUDE_DIR OR NOT HOPSLOPE_SICONOS_KERNEL_LIBRARY OR NOT HOPSLOPE_SICONOS_NUMERICS_LIBRARY)
  hopslope_engine_unavailable(siconos "Siconos not found (siconos/kernel/SiconosKernel.hpp, libsiconos_kernel, libsiconos_numerics)")
endif()
find_package(Boost QUIET)
if(NOT Boost_FOUND)
  hopslope_engine_unavailable(siconos "Siconos found but not the Boost headers its headers include")
endif()

# The version, from the Debian package (Siconos' headers carry none).
set(HOPSLOPE_SICONOS_VERSION "unknown")
find_program(HOPSLOPE_DPKG_QUERY dpkg-query)
if(HOPSLOPE_DPKG_QUERY)
  execute_process(COMMAND ${HOPSLOPE_DPKG_QUERY} -W "-f=\${Version}" libsiconos-kernel-dev
    OUTPUT_VARIABLE HOPSLOPE_SICONOS_VERSION RESULT_VARIABLE _dpkg_rc ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT _dpkg_rc EQUAL 0 OR HOPSLOPE_SICONOS_VERSION STREQUAL "")
    set(HOPSLOPE_SICONOS_VERSION "unknown")
  endif()
endif()
message(STATUS "hopslope: Siconos ${HOPSLOPE_SICONOS_VERSION}")

add_library(hopslope_siconos_scene STATIC siconos_scene.cpp)
set_target_properties(hopslope_siconos_scene PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON POSITION_INDEPENDENT_CODE ON)
target_include_directories(hopslope_siconos_scene SYSTEM PRIVATE ${HOPSLOPE_SICONOS_INCLUDE_DIR}
  ${HOPSLOPE_SICONOS_INCLUDE_DIR}/siconos ${HOPSLOPE_SICONOS_INCLUDE_DIR}/siconos/kernel
  ${HOPSLOPE_SICONOS_INCLUDE_DIR}/siconos/numerics ${Boost_INCLUDE_DIRS})
target_link_libraries(hopslope_siconos_scene PRIVATE hopslope_warnings ${HOPSLOPE_SICONOS_KERNEL_LIBRARY}
  ${HOPSLOPE_SICONOS_NUMERICS_LIBRARY})

add_library(hopslope_engine_siconos STATIC siconos_engine.cpp siconos_tolerances.cpp)
target_compile_definitions(hopslope_engine_siconos PRIVATE HOPSLOPE_SICONOS_VERSION="${HOPSLOPE_SICONOS_VERSION}")
target_link_libraries(hopslope_engine_siconos PRIVATE hopslope_engine_iface hopslope_warnings hopslope_siconos_scene)
if(HOPSLOPE_ENGINE_AS_PLUGIN)
  # Linked into libhopslope_siconos.so (engines/CMakeLists.txt): position-independent.
  set_target_properties(hopslope_engine_siconos PROPERTIES POSITION_INDEPENDENT_CODE ON)
else()
  # Linked in and installed (the adapter links it); a consumer links the two libraries by their full paths.
  hopslope_engine_export(hopslope_siconos_scene)
  hopslope_engine_dependency("_hopslope_require_file(Siconos \"${HOPSLOPE_SICONOS_KERNEL_LIBRARY}\")")
  hopslope_engine_dependency("_hopslope_require_file(Siconos \"${HOPSLOPE_SICONOS_NUMERICS_LIBRARY}\")")
endif()
hopslope_conformance_test(siconos siconos_conformance_test.cpp)
hopslope_raw_bench(siconos siconos_raw_bench.cpp LIBS hopslope_siconos_scene)

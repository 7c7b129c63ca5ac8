# MuJoCo adapter (Debian libmujoco-dev 2.2.2). Debian's mujocoConfig.cmake exists, but its
# imported target mujoco::mujoco lists /usr/include/libqhull_r/ in
# INTERFACE_INCLUDE_DIRECTORIES, a folder that package does not install, and CMake stops
# at generate time with "Imported target includes non-existent path". So the header and
# library are found directly and linked PRIVATE: nothing outside this folder sees them.
find_path(HOPSLOPE_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(HOPSLOPE_MUJOCO_LIBRARY NAMES mujoco)
if(NOT HOPSLOPE_MUJOCO_INCLUDE_DIR OR NOT HOPSLOPE_MUJOCO_LIBRARY)
  hopslope_engine_unavailable(mujoco "MuJoCo not found (mujoco/mujoco.h, libmujoco)")
endif()

add_library(hopslope_engine_mujoco STATIC mujoco_engine.cpp mujoco_tolerances.cpp)
target_include_directories(hopslope_engine_mujoco SYSTEM PRIVATE ${HOPSLOPE_MUJOCO_INCLUDE_DIR})
target_link_libraries(hopslope_engine_mujoco PRIVATE hopslope_engine_iface hopslope_warnings
  ${HOPSLOPE_MUJOCO_LIBRARY})
# The installed package links a consumer with this library by its full path.
hopslope_engine_dependency("_hopslope_require_file(MuJoCo \"${HOPSLOPE_MUJOCO_LIBRARY}\")")
hopslope_conformance_test(mujoco mujoco_conformance_test.cpp)
hopslope_scene_exporter(mujoco MJCF)  # mujoco_export_scene(): hopslope export
hopslope_raw_bench(mujoco mujoco_raw_bench.cpp LIBS ${HOPSLOPE_MUJOCO_LIBRARY} INCLUDES ${HOPSLOPE_MUJOCO_INCLUDE_DIR})
# hopslope export's conformance check: the exported MJCF loaded by mj_loadXML and run
# natively against the adapter (docs/export.md).
if(HOPSLOPE_BUILD_TESTS)
  add_executable(mujoco_export_tests mujoco_export_test.cpp)
  target_include_directories(mujoco_export_tests SYSTEM PRIVATE ${HOPSLOPE_MUJOCO_INCLUDE_DIR})
  target_link_libraries(mujoco_export_tests PRIVATE hopslope_engine_api hopslope_scenarios ${HOPSLOPE_MUJOCO_LIBRARY}
    GTest::gtest GTest::gtest_main hopslope_warnings)
  gtest_discover_tests(mujoco_export_tests DISCOVERY_TIMEOUT 60)
endif()

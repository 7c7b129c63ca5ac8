add_library(hopslope_tools
  src/report.cpp
  src/params_json.cpp
  src/output.cpp
  src/run_plan.cpp
  src/commands.cpp
  src/cmd_bench.cpp
  src/sweep_spec.cpp
  src/sweep_run.cpp
  src/cmd_conformance.cpp
  src/plugins.cpp
  src/isolation.cpp
  src/provenance.cpp
  src/trajectory_file.cpp
)
target_include_directories(hopslope_tools PUBLIC include)
find_package(Threads REQUIRED)
target_link_libraries(hopslope_tools PUBLIC hopslope_run hopslope_bench_cases hopslope_conformance hopslope_scenarios nlohmann_json::nlohmann_json
  Threads::Threads PRIVATE hopslope_warnings)
target_link_libraries(hopslope_tools PUBLIC hopslope_core)
# HDF5 trajectories (--trajectory-format hdf5): AUTO uses libhdf5 (Debian libhdf5-dev) when
# CMake finds it, ON requires it, OFF builds without (the option then refuses hdf5, exit 2).
set(HOPSLOPE_HDF5 AUTO CACHE STRING "HDF5 trajectory files: AUTO, ON or OFF")
set_property(CACHE HOPSLOPE_HDF5 PROPERTY STRINGS AUTO ON OFF)
set(_hopslope_have_hdf5 0)
if(NOT HOPSLOPE_HDF5 STREQUAL "OFF")
  enable_language(C)  # FindHDF5's C component test-compiles a C file (the project itself is C++)
endif()
if(HOPSLOPE_HDF5 STREQUAL "ON")
  find_package(HDF5 REQUIRED COMPONENTS C)
  set(_hopslope_have_hdf5 1)
elseif(HOPSLOPE_HDF5 STREQUAL "AUTO")
  find_package(HDF5 COMPONENTS C)
  if(HDF5_FOUND)
    set(_hopslope_have_hdf5 1)
  endif()
elseif(NOT HOPSLOPE_HDF5 STREQUAL "OFF")
  message(FATAL_ERROR "HOPSLOPE_HDF5 is '${HOPSLOPE_HDF5}'; give AUTO, ON or OFF")
endif()
if(_hopslope_have_hdf5)
  target_link_libraries(hopslope_tools PRIVATE HDF5::HDF5)
endif()
message(STATUS "hopslope: HDF5 trajectories ${HOPSLOPE_HDF5}: ${_hopslope_have_hdf5}")
set_source_files_properties(src/trajectory_file.cpp PROPERTIES COMPILE_DEFINITIONS "HOPSLOPE_HAVE_HDF5=${_hopslope_have_hdf5}")
# The commit the build comes from, for the provenance of every file written (taken when
# CMake configures: "unknown" outside a git checkout; "+dirty" with uncommitted changes).
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse HEAD OUTPUT_VARIABLE HOPSLOPE_COMMIT
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR HOPSLOPE_COMMIT STREQUAL "")
  set(HOPSLOPE_COMMIT unknown)
else()
  execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE _git_dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT _git_dirty STREQUAL "")
    string(APPEND HOPSLOPE_COMMIT "+dirty")
  endif()
endif()
target_compile_definitions(hopslope_tools PRIVATE HOPSLOPE_VERSION="${PROJECT_VERSION}")
set_source_files_properties(src/provenance.cpp PROPERTIES COMPILE_DEFINITIONS "HOPSLOPE_COMMIT=\"${HOPSLOPE_COMMIT}\"")

add_executable(hopslope hopslope_main.cpp src/sweep_cli.cpp src/cmd_tolerance.cpp src/cmd_export.cpp)
target_link_libraries(hopslope PRIVATE hopslope_tools CLI11::CLI11 hopslope_warnings)
# The engines built as plugins come with it (build/<preset>/lib/hopslope/plugins, where it
# finds them by name), also for `cmake --build --target hopslope`.
foreach(_name ${HOPSLOPE_PLUGIN_ENGINES})
  add_dependencies(hopslope hopslope_plugin_${_name})
endforeach()

# The plot scripts live at <bindir>/../share/hopslope/ both in the build tree (copied
# here) and after `cmake --install`: the binary finds them relative to itself and runs
# them with an argument vector, never through a shell.
set(HOPSLOPE_HELPER_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR}/plot.py ${CMAKE_CURRENT_SOURCE_DIR}/sweep_plot.py ${CMAKE_CURRENT_SOURCE_DIR}/tolerance_plot.py ${CMAKE_CURRENT_SOURCE_DIR}/report_html.py ${CMAKE_CURRENT_SOURCE_DIR}/engine_colors.py ${CMAKE_CURRENT_SOURCE_DIR}/trajectory_io.py ${PROJECT_SOURCE_DIR}/bench/plot_accuracy.py)
foreach(_script ${HOPSLOPE_HELPER_SCRIPTS})
  get_filename_component(_name ${_script} NAME)
  configure_file(${_script} ${PROJECT_BINARY_DIR}/share/hopslope/${_name} COPYONLY)
endforeach()
install(TARGETS hopslope RUNTIME DESTINATION bin)
install(FILES ${HOPSLOPE_HELPER_SCRIPTS} DESTINATION share/hopslope)

# The cost of a trajectory file, CSV against HDF5 (--trajectory-format), on compare's run
# (a benchmark beside the writers it times; bench/ may not include tools/ headers).
if(HOPSLOPE_BUILD_BENCH)
  add_executable(hopslope_bench_trajectory bench_trajectory.cpp)
  target_link_libraries(hopslope_bench_trajectory PRIVATE hopslope_tools benchmark::benchmark hopslope_warnings)
endif()

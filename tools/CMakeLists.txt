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
)
target_include_directories(hopslope_tools PUBLIC include)
find_package(Threads REQUIRED)
target_link_libraries(hopslope_tools PUBLIC hopslope_run hopslope_bench_cases hopslope_conformance hopslope_scenarios nlohmann_json::nlohmann_json
  Threads::Threads PRIVATE hopslope_warnings)
target_link_libraries(hopslope_tools PUBLIC hopslope_core)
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

# The plot scripts live at <bindir>/../share/hopslope/ both in the build tree (copied
# here) and after `cmake --install`: the binary finds them relative to itself and runs
# them with an argument vector, never through a shell.
set(HOPSLOPE_HELPER_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR}/plot.py ${CMAKE_CURRENT_SOURCE_DIR}/sweep_plot.py ${CMAKE_CURRENT_SOURCE_DIR}/tolerance_plot.py ${CMAKE_CURRENT_SOURCE_DIR}/report_html.py ${CMAKE_CURRENT_SOURCE_DIR}/engine_colors.py ${PROJECT_SOURCE_DIR}/bench/plot_accuracy.py)
foreach(_script ${HOPSLOPE_HELPER_SCRIPTS})
  get_filename_component(_name ${_script} NAME)
  configure_file(${_script} ${PROJECT_BINARY_DIR}/share/hopslope/${_name} COPYONLY)
endforeach()
install(TARGETS hopslope RUNTIME DESTINATION bin)
install(FILES ${HOPSLOPE_HELPER_SCRIPTS} DESTINATION share/hopslope)

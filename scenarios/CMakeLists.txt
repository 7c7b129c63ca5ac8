# Scenario files are embedded into the library at build time, so a binary carries
# the exact definitions it was built from. Adding a scenario: drop a .json here.
file(GLOB HOPSLOPE_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.json)
set(HOPSLOPE_EMBEDDED_ROWS "")
foreach(_file ${HOPSLOPE_SCENARIO_FILES})
  get_filename_component(_name ${_file} NAME_WE)
  file(READ ${_file} _text)
  string(APPEND HOPSLOPE_EMBEDDED_ROWS "      {\"${_name}\", R\"hopslope_json(${_text})hopslope_json\"},\n")
endforeach()
configure_file(src/embedded_scenarios.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp @ONLY)

add_library(hopslope_scenarios
  src/scenario_io.cpp
  src/read_file.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp
)
target_include_directories(hopslope_scenarios PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(hopslope_scenarios PUBLIC cxx_std_20)
target_link_libraries(hopslope_scenarios PUBLIC hopslope_core PRIVATE nlohmann_json::nlohmann_json hopslope_warnings)

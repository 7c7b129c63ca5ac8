# Engines. Each adapter lives in its own folder with its own target and option; the
# registry is generated from the hopslope_engine() lines below, so adding an engine
# is: a new folder, one hopslope_engine() line here.
#
# hopslope_engine(<name> <default> <description>)
#   - cache variable HOPSLOPE_ENGINE_<NAME>, default as given: ON (linked into hopslope and
#     the run library), PLUGIN (built as libhopslope_<name>.so in the build's
#     lib/hopslope/plugins and installed into <prefix>/lib/hopslope/plugins: `hopslope`
#     loads it only when a command names the engine; its SDK is not in the binary), OFF
#   - add_subdirectory(<name>), which must define target hopslope_engine_<name>, a factory
#     `std::unique_ptr<hopslope::Engine> hopslope::make_<name>_engine(hopslope::ModelPtr)` and
#     its declaration `hopslope::EngineCapabilities hopslope::<name>_engine_capabilities()`,
#     the tolerances it declares for the conformance suite,
#     `hopslope::ConformanceTolerances hopslope::<name>_conformance_tolerances()`, its
#     option table `std::span<const hopslope::OptionSpec> hopslope::<name>_engine_options()`
#     (empty if it has no settings), and
#     should call hopslope_conformance_test(<name> [<source>]) for its conformance test.
#   - If the folder's CMakeLists sets HOPSLOPE_ENGINE_<NAME>_AVAILABLE to FALSE in the
#     parent scope (SDK not found), the engine is skipped with a message.

# The interface every adapter links: engine.hpp and its option helpers.
add_library(hopslope_engine_iface src/engine_options.cpp src/snapshot.cpp src/rigid_engine.cpp
  src/touchdown_friction.cpp)
configure_file(src/version.hpp.in ${PROJECT_BINARY_DIR}/include/hopslope/version.hpp @ONLY)
target_include_directories(hopslope_engine_iface PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(hopslope_engine_iface PUBLIC hopslope_core PRIVATE hopslope_warnings)
target_compile_features(hopslope_engine_iface PUBLIC cxx_std_20)
# The name plugins link it by, in the tree as in the installed package (HopslopeEnginePlugin.cmake).
add_library(hopslope::engine_iface ALIAS hopslope_engine_iface)

# The registry and the plugin loader: links every enabled adapter. (The runner, the
# metrics and the health checks are the run library's, run/.)
add_library(hopslope_engine_api
  src/engine_registry.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/engine_registry_generated.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/scene_exporters_generated.cpp
  src/plugin_loader.cpp
)
target_link_libraries(hopslope_engine_api PUBLIC hopslope_engine_iface PRIVATE ${CMAKE_DL_LIBS} hopslope_warnings)
target_compile_features(hopslope_engine_api PUBLIC cxx_std_20)

# The installed package (cmake --install, the top-level CMakeLists) exports the registry and
# every enabled adapter: static libraries whose SDKs stay PRIVATE (only their libraries are
# on a consumer's link line, never an SDK header or define). An adapter folder names what
# else it needs installed and what the package config must find for its SDK:
#   hopslope_engine_export(<target>...)        another static library of the adapter
#   hopslope_engine_dependency(<cmake code>)   run by hopslopeConfig.cmake, in order; the
#     config offers _hopslope_find_pkg_config(<PREFIX> <module>) (the imported target
#     PkgConfig::<PREFIX>, as pkg_check_modules makes it here) and
#     _hopslope_require_file(<what> <path>) (a library linked by its full path)
# Each registered engine's hopslope_engine_<name> is exported as hopslope::engine_<name>.
# hopslope_scene_exporter(<name> <format>): the adapter defines
# `std::string hopslope::<name>_export_scene(hopslope::ModelPtr, const std::string&)`, the
# scene as the engine's own <format> file (hopslope/scene_export.hpp, hopslope export).
function(hopslope_scene_exporter name format)
  set_property(GLOBAL APPEND PROPERTY HOPSLOPE_SCENE_EXPORTERS "${name}|${format}")
endfunction()
function(hopslope_engine_export)
  set_property(GLOBAL APPEND PROPERTY HOPSLOPE_EXPORTED_LIBRARIES ${ARGN})
endfunction()
function(hopslope_engine_dependency code)
  set_property(GLOBAL APPEND_STRING PROPERTY HOPSLOPE_PACKAGE_DEPENDENCIES "${code}\n")
endfunction()

set(HOPSLOPE_REGISTERED_ENGINES "")
set(HOPSLOPE_ENGINE_DESCRIPTIONS "")
set(HOPSLOPE_PLUGIN_ENGINES "")
macro(hopslope_engine name default description)
  string(TOUPPER ${name} _upper)
  set(HOPSLOPE_ENGINE_${_upper} ${default} CACHE STRING "The ${name} engine adapter: ON (linked in), PLUGIN (libhopslope_${name}.so, loaded when named) or OFF")
  set_property(CACHE HOPSLOPE_ENGINE_${_upper} PROPERTY STRINGS ON PLUGIN OFF)
  if(HOPSLOPE_ENGINE_${_upper} STREQUAL "PLUGIN")
    # Built as its own shared object: the adapter's static library (position-independent)
    # wrapped by a generated entry point; nothing of it or its SDK is linked into hopslope.
    set(HOPSLOPE_ENGINE_${_upper}_AVAILABLE TRUE)
    set(HOPSLOPE_ENGINE_AS_PLUGIN TRUE)
    add_subdirectory(${name})
    unset(HOPSLOPE_ENGINE_AS_PLUGIN)
    if(HOPSLOPE_ENGINE_${_upper}_AVAILABLE)
      hopslope_engine_as_plugin(${name} "${description}")
      list(APPEND HOPSLOPE_PLUGIN_ENGINES ${name})
      message(STATUS "hopslope: engine '${name}' enabled as a plugin (lib/hopslope/plugins/libhopslope_${name}.so)")
    else()
      message(WARNING "hopslope: engine '${name}' skipped: its SDK was not found")
    endif()
  elseif(HOPSLOPE_ENGINE_${_upper})
    set(HOPSLOPE_ENGINE_${_upper}_AVAILABLE TRUE)
    add_subdirectory(${name})
    if(HOPSLOPE_ENGINE_${_upper}_AVAILABLE)
      list(APPEND HOPSLOPE_REGISTERED_ENGINES ${name})
      list(APPEND HOPSLOPE_ENGINE_DESCRIPTIONS "${description}")
      target_link_libraries(hopslope_engine_api PUBLIC hopslope_engine_${name})
      set_target_properties(hopslope_engine_${name} PROPERTIES EXPORT_NAME engine_${name})
      hopslope_engine_export(hopslope_engine_${name})
      message(STATUS "hopslope: engine '${name}' enabled")
    else()
      message(WARNING "hopslope: engine '${name}' skipped: its SDK was not found")
    endif()
  endif()
endmacro()

# hopslope_engine_as_plugin(<name> <description>): the engine's adapter (hopslope_engine_<name>
# and the libraries it links, all position-independent) as libhopslope_<name>.so, with an
# entry point generated from the same four functions the registry table uses.
function(hopslope_engine_as_plugin name description)
  set(_entry ${CMAKE_CURRENT_BINARY_DIR}/plugin_entry_${name}.cpp)
  set(HOPSLOPE_PLUGIN_NAME ${name})
  set(HOPSLOPE_PLUGIN_DESCRIPTION "${description}")
  configure_file(src/plugin_entry_generated.cpp.in ${_entry} @ONLY)
  hopslope_add_engine_plugin(${name} SOURCES ${_entry} LIBRARIES hopslope_engine_${name}
    OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/hopslope/plugins)
  target_link_libraries(hopslope_plugin_${name} PRIVATE hopslope_warnings)
endfunction()

# hopslope_engine_unavailable(<name> <why>): in an engine folder whose SDK is missing or
# unusable: says why, marks the engine skipped and leaves the folder's CMakeLists.
macro(hopslope_engine_unavailable name why)
  message(STATUS "hopslope: ${why}")
  string(TOUPPER ${name} _unavailable)
  set(HOPSLOPE_ENGINE_${_unavailable}_AVAILABLE FALSE PARENT_SCOPE)
  return()
endmacro()

# hopslope_double_precision_check(<result-var> <imported-target> <source> [DEFINES ...])
#   Builds and runs <source> against <imported-target> (with the DEFINES): <result-var> is
#   TRUE when it exits 0. Each SDK's folder passes a program that checks that its headers
#   and its library agree on double precision (a float library behind double headers
#   corrupts every struct silently).
function(hopslope_double_precision_check var target source)
  cmake_parse_arguments(DP "" "" "DEFINES" ${ARGN})
  include(CheckCXXSourceRuns)
  include(CMakePushCheckState)
  cmake_push_check_state(RESET)
  set(CMAKE_REQUIRED_LIBRARIES ${target})
  set(CMAKE_REQUIRED_DEFINITIONS ${DP_DEFINES})
  set(CMAKE_REQUIRED_QUIET ON)
  check_cxx_source_runs("${source}" ${var})
  cmake_pop_check_state()
  set(${var} "${${var}}" PARENT_SCOPE)
endfunction()

# The conformance suite's GoogleTest front end (the checks are the hopslope_conformance
# library, conformance/), one binary per engine: the cases and the engine's instantiation.
set(HOPSLOPE_CONFORMANCE_SUITE ${PROJECT_SOURCE_DIR}/tests/conformance/conformance_gtest.cpp)
# An engine built as a plugin is tested as hopslope runs it: its conformance binary links
# none of it and loads libhopslope_<name>.so (HOPSLOPE_CONFORMANCE_PLUGIN, conformance_gtest.hpp).
function(hopslope_conformance_test name source)
  if(HOPSLOPE_BUILD_TESTS)
    add_executable(conformance_${name} ${HOPSLOPE_CONFORMANCE_SUITE} ${source})
    target_include_directories(conformance_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/conformance)
    target_link_libraries(conformance_${name} PRIVATE hopslope_conformance hopslope_run hopslope_scenarios
      GTest::gtest GTest::gtest_main hopslope_warnings)
    if(HOPSLOPE_ENGINE_AS_PLUGIN)
      target_compile_definitions(conformance_${name} PRIVATE
        HOPSLOPE_CONFORMANCE_PLUGIN="$<TARGET_FILE:hopslope_plugin_${name}>")
      add_dependencies(conformance_${name} hopslope_plugin_${name})
    endif()
    gtest_discover_tests(conformance_${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
if(HOPSLOPE_BUILD_TESTS)
  include(GoogleTest)
endif()

# hopslope_raw_bench(<name> <source> [LIBS ...] [INCLUDES ...] [DEFINES ...])
#   An engine's optional raw loop for bench/ (the same scene written straight against the
#   SDK, timed beside the adapter). It stays in the engine's folder with the SDK usage the
#   folder already knows and defines hopslope::raw_loop_<name>() (hopslope/raw_loop.hpp);
#   bench/ links every one registered here and registers them from a generated list. The
#   raw loop includes nothing of bench/.
function(hopslope_raw_bench name source)
  if(NOT HOPSLOPE_BUILD_BENCH)
    return()
  endif()
  cmake_parse_arguments(RAW "" "" "LIBS;INCLUDES;DEFINES" ${ARGN})
  set(target hopslope_raw_bench_${name})
  add_library(${target} OBJECT ${source})
  if(RAW_INCLUDES)
    target_include_directories(${target} SYSTEM PRIVATE ${RAW_INCLUDES})
  endif()
  target_compile_definitions(${target} PRIVATE ${RAW_DEFINES})
  target_link_libraries(${target} PRIVATE ${RAW_LIBS} hopslope_engine_iface hopslope_warnings)
  foreach(lib ${RAW_LIBS})
    target_link_libraries(${target} INTERFACE $<LINK_ONLY:${lib}>)
  endforeach()
  set_property(GLOBAL APPEND PROPERTY HOPSLOPE_RAW_BENCH_ENGINES ${name})
endfunction()

# ---- The registry: one line per engine. ----
hopslope_engine(core   ON "the paper's discrete-time two-mass model (docs/definition.md §3)")
hopslope_engine(bullet ON "Bullet Physics 3, double precision (rigid spheres on a static plane)")
hopslope_engine(ode    ON "Open Dynamics Engine 0.16, double precision")
hopslope_engine(mujoco ON "MuJoCo 2.2.2 (Debian libmujoco-dev)")
# siconos and simbody are plugins by default: both SDKs link LAPACK and OpenBLAS, whose
# constructor starts a thread pool before main() and maps ~60 MB of libraries. Linked into
# hopslope, every command pays that at start, and under an address-space limit hopslope
# fails to load or hangs at exit (reliability_cli's out-of-memory checks). As plugins they
# are loaded only by a command that names them (engines/siconos/ENGINE.md,
# engines/simbody/ENGINE.md); -DHOPSLOPE_ENGINE_SICONOS=ON links one in as before.
hopslope_engine(siconos PLUGIN "Siconos 4.4: Moreau-Jean time stepping, Newton impact, exact Coulomb friction contact (Debian libsiconos-kernel-dev)")
hopslope_engine(simbody PLUGIN "Simbody 3.7 (Debian libsimbody-dev): compliant Hunt-Crossley contact, Stribeck friction")

# Generate the registry table from the list above.
set(_decls "")
set(_rows "")
list(LENGTH HOPSLOPE_REGISTERED_ENGINES _n)
if(_n GREATER 0)
  math(EXPR _last "${_n} - 1")
  foreach(_i RANGE ${_last})
    list(GET HOPSLOPE_REGISTERED_ENGINES ${_i} _name)
    list(GET HOPSLOPE_ENGINE_DESCRIPTIONS ${_i} _desc)
    string(APPEND _decls "std::unique_ptr<Engine> make_${_name}_engine(ModelPtr model);\n")
    string(APPEND _decls "EngineCapabilities ${_name}_engine_capabilities();\n")
    string(APPEND _decls "ConformanceTolerances ${_name}_conformance_tolerances();\n")
    string(APPEND _decls "std::span<const OptionSpec> ${_name}_engine_options();\n")
    string(APPEND _rows "      {\"${_name}\", \"${_desc}\", ${_name}_engine_capabilities(), &make_${_name}_engine,\n")
    string(APPEND _rows "       ${_name}_conformance_tolerances(), ${_name}_engine_options()},\n")
  endforeach()
endif()
configure_file(src/engine_registry_generated.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/engine_registry_generated.cpp @ONLY)
# The scene exporters of the engines registered above.
set(_export_decls "")
set(_export_rows "")
get_property(_exporters GLOBAL PROPERTY HOPSLOPE_SCENE_EXPORTERS)
foreach(_e ${_exporters})
  string(REPLACE "|" ";" _e "${_e}")
  list(GET _e 0 _name)
  list(GET _e 1 _format)
  if(_name IN_LIST HOPSLOPE_REGISTERED_ENGINES)
    string(APPEND _export_decls "std::string ${_name}_export_scene(ModelPtr model, const std::string& comment);\n")
    string(APPEND _export_rows "      {\"${_name}\", \"${_format}\", &${_name}_export_scene},\n")
  endif()
endforeach()
configure_file(src/scene_exporters_generated.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/scene_exporters_generated.cpp @ONLY)
set(HOPSLOPE_REGISTERED_ENGINES ${HOPSLOPE_REGISTERED_ENGINES} PARENT_SCOPE)
set(HOPSLOPE_PLUGIN_ENGINES ${HOPSLOPE_PLUGIN_ENGINES} PARENT_SCOPE)

# hopslope_add_engine_plugin(<name> SOURCES <src>... [LIBRARIES <lib>...] [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Builds the engine plugin <name>: a MODULE library libhopslope_<name>.so (target
# hopslope_plugin_<name>) whose sources define the entry point with HOPSLOPE_ENGINE_PLUGIN()
# (hopslope/plugin.hpp). It links hopslope::engine_iface (the Engine interface, the model,
# the shared hopper physics), is compiled as hopslope is (C++20, -ffp-contract=off for
# bitwise-reproducible results), exports nothing but the entry point (hidden visibility)
# and refuses undefined symbols at link time rather than at dlopen. Unless NO_INSTALL, it
# installs into <prefix>/lib/hopslope/plugins, where `hopslope` finds it by name.
function(hopslope_add_engine_plugin name)
  cmake_parse_arguments(PLUGIN "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT PLUGIN_SOURCES)
    message(FATAL_ERROR "hopslope_add_engine_plugin(${name}): SOURCES is required")
  endif()
  if(NOT name MATCHES "^[a-z][a-z0-9_]*$")
    message(FATAL_ERROR "hopslope_add_engine_plugin(${name}): an engine name is a-z, 0-9 and _, starting with a letter")
  endif()
  set(target hopslope_plugin_${name})
  add_library(${target} MODULE ${PLUGIN_SOURCES})
  target_link_libraries(${target} PRIVATE hopslope::engine_iface ${PLUGIN_LIBRARIES})
  target_compile_features(${target} PRIVATE cxx_std_20)
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  # Only the entry point is exported: the static libraries linked in keep their symbols to
  # themselves too.
  target_link_options(${target} PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    OUTPUT_NAME "hopslope_${name}"
    CXX_EXTENSIONS OFF
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(PLUGIN_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PLUGIN_OUTPUT_DIRECTORY})
  elseif(HOPSLOPE_PLUGIN_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HOPSLOPE_PLUGIN_OUTPUT_DIRECTORY})
  endif()
  if(NOT PLUGIN_NO_INSTALL AND NOT HOPSLOPE_PLUGIN_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION lib/hopslope/plugins)
  endif()
endfunction()

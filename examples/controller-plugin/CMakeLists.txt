# A controller plugin (hopslope/controller_plugin.hpp): the same loader and entry point as an
# engine plugin, here providing a controller only. In the hopslope tree it is built as part of
# the project and loaded by tests/controller_cli_test.sh:
#   hopslope controllers --plugin build/ci/lib/hopslope/plugins/libhopslope_leg_hold.so
#   hopslope run --plugin build/ci/lib/hopslope/plugins/libhopslope_leg_hold.so --controller leg_hold
# Out of tree it is built like examples/core-plugin, against an installed hopslope (its
# include/hopslope has the run library's controller.hpp and controller_plugin.hpp):
#   cmake -S examples/controller-plugin -B build-ctl -DCMAKE_PREFIX_PATH=<hopslope prefix>
#   cmake --build build-ctl
cmake_minimum_required(VERSION 3.25)
project(hopslope_controller_plugin LANGUAGES CXX)

if(NOT COMMAND hopslope_add_engine_plugin)
  find_package(hopslope 0.1 CONFIG REQUIRED)
endif()
hopslope_add_engine_plugin(leg_hold SOURCES leg_hold.cpp)
if(TARGET hopslope_run)
  # In the tree: the run library's headers only (a plugin links no hopslope library but the
  # engine interface; the controller types are header-only).
  target_include_directories(hopslope_plugin_leg_hold PRIVATE $<TARGET_PROPERTY:hopslope_run,INTERFACE_INCLUDE_DIRECTORIES>)
endif()

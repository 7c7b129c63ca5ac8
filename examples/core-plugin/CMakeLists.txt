# An engine plugin built against an installed hopslope:
#   cmake -S examples/core-plugin -B build-plugin -DCMAKE_PREFIX_PATH=<hopslope prefix>
#   cmake --build build-plugin
#   hopslope conformance --plugin build-plugin/libhopslope_core_plugin.so
# In the hopslope tree it is also built as part of the project (the same file, with the
# in-tree targets), so every CI run loads a plugin.
cmake_minimum_required(VERSION 3.25)
project(hopslope_core_plugin LANGUAGES CXX)

if(NOT COMMAND hopslope_add_engine_plugin)
  find_package(hopslope 0.1 CONFIG REQUIRED)
endif()
hopslope_add_engine_plugin(core_plugin SOURCES core_plugin.cpp)

# The DART engine plugin, built outside the hopslope tree against an installed hopslope only:
#   cmake -S examples/dart-plugin -B build-dart -G Ninja -DCMAKE_PREFIX_PATH=<hopslope prefix>
#   cmake --build build-dart
#   hopslope conformance --plugin build-dart/libhopslope_dart.so
# Needs DART 6.12 (Debian: libdart-dev and libdart-external-ikfast-dev). ENGINE.md says how
# the hopper is built in DART and what was measured.
cmake_minimum_required(VERSION 3.25)
project(hopslope_dart_plugin LANGUAGES CXX)

find_package(hopslope 0.1 CONFIG REQUIRED)
# DART's package config finds its own dependencies (Eigen, FCL, assimp, ...); the core
# component (target `dart`) holds the dynamics, DART's and FCL's collision detectors and the
# LCP solvers. DART's umbrella headers (dart/dart.hpp, dart/dynamics/dynamics.hpp) include
# dart/external/ikfast/ikfast.h, which Debian ships in libdart-external-ikfast-dev without
# libdart-dev depending on it; dart_engine.cpp includes the headers it uses one by one (it
# compiles without that package); setup.sh installs both.
find_package(DART 6.12 CONFIG REQUIRED)
hopslope_add_engine_plugin(dart SOURCES dart_engine.cpp LIBRARIES dart)

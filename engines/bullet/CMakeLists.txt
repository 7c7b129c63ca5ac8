# Bullet Physics 3 adapter, double precision (pkg-config module bullet-float64).
# The SDK and its -DBT_USE_DOUBLE_PRECISION define stay PRIVATE to this target: nothing
# outside this folder includes a Bullet header, and the define must never leak into
# code that does not link the float64 libraries.
pkg_check_modules(BULLET IMPORTED_TARGET bullet-float64)
if(NOT BULLET_FOUND)
  set(HOPSLOPE_ENGINE_BULLET_AVAILABLE FALSE PARENT_SCOPE)
  return()
endif()

add_library(hopslope_engine_bullet STATIC bullet_engine.cpp)
# PkgConfig::BULLET carries the include path, the libraries and -DBT_USE_DOUBLE_PRECISION
# (from the .pc Cflags); linked PRIVATE, so none of them propagate to dependants. The
# explicit define makes the precision independent of how the .pc file spells it.
target_link_libraries(hopslope_engine_bullet PRIVATE PkgConfig::BULLET hopslope_engine_iface hopslope_warnings)
target_compile_definitions(hopslope_engine_bullet PRIVATE BT_USE_DOUBLE_PRECISION)
# Bullet's own headers are not -Wshadow/-Wconversion clean: mark them as system headers.
target_include_directories(hopslope_engine_bullet SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})

hopslope_conformance_test(bullet bullet_conformance_test.cpp)

# Bullet Physics 3 adapter, double precision (Debian's libbullet-dev, pkg-config module
# bullet-float64: the *-float64 libraries and Cflags -DBT_USE_DOUBLE_PRECISION).
pkg_check_modules(BULLET IMPORTED_TARGET bullet-float64)
if(NOT BULLET_FOUND)
  hopslope_engine_unavailable(bullet "Bullet not found by pkg-config (module 'bullet-float64')")
endif()

# Headers (compiled with BT_USE_DOUBLE_PRECISION) and library must agree: call a function
# compiled into the library (btSphereShape::calculateLocalInertia) and check its double result.
hopslope_double_precision_check(HOPSLOPE_BULLET_IS_DOUBLE PkgConfig::BULLET [=[
#include <btBulletCollisionCommon.h>
static_assert(sizeof(btScalar) == sizeof(double), "not double precision");
int main() {
  btSphereShape s(btScalar(0.5));
  btVector3 inertia(0, 0, 0);
  s.calculateLocalInertia(btScalar(2), inertia);  // 0.4 m r^2 = 0.2
  const double d = inertia.x() - 0.2;
  return (d < 1e-15 && d > -1e-15 && inertia.y() == inertia.x()) ? 0 : 1;
}
]=] DEFINES -DBT_USE_DOUBLE_PRECISION)
if(NOT HOPSLOPE_BULLET_IS_DOUBLE)
  hopslope_engine_unavailable(bullet "Bullet ${BULLET_VERSION} found but it is not a working double-precision build")
endif()
message(STATUS "hopslope: Bullet ${BULLET_VERSION} (double precision)")

add_library(hopslope_engine_bullet STATIC bullet_engine.cpp bullet_tolerances.cpp)
# PkgConfig::BULLET carries the include path (as a system include: Bullet's headers are
# not -Wshadow/-Wconversion clean), the libraries and -DBT_USE_DOUBLE_PRECISION from the
# .pc Cflags. All PRIVATE: no Bullet header, library or define reaches any dependant.
# The explicit define keeps the precision independent of how the .pc file spells it.
target_link_libraries(hopslope_engine_bullet PRIVATE PkgConfig::BULLET hopslope_engine_iface hopslope_warnings)
target_compile_definitions(hopslope_engine_bullet PRIVATE BT_USE_DOUBLE_PRECISION)
# The installed package links a consumer with the same libraries, found the same way.
hopslope_engine_dependency("_hopslope_find_pkg_config(BULLET bullet-float64)")

hopslope_conformance_test(bullet bullet_conformance_test.cpp)
hopslope_raw_bench(bullet bullet_raw_bench.cpp LIBS PkgConfig::BULLET DEFINES BT_USE_DOUBLE_PRECISION)

# The Open Dynamics Engine adapter. Needs ODE's double-precision build (dDOUBLE):
# Debian's libode-dev, pkg-config name `ode`, whose .pc file says precision=dDOUBLE.
pkg_check_modules(ODE IMPORTED_TARGET ode)
if(NOT ODE_FOUND)
  hopslope_engine_unavailable(ode "ODE not found by pkg-config (module 'ode')")
endif()

# 1) What the package says it was built with.
pkg_get_variable(ODE_PRECISION ode precision)
if(ODE_PRECISION AND NOT ODE_PRECISION STREQUAL "dDOUBLE")
  hopslope_engine_unavailable(ode "ODE ${ODE_VERSION} is the ${ODE_PRECISION} build; the adapter needs dDOUBLE")
endif()

# 2) What the headers and the library agree on: dReal is double with these compile flags
#    and dInitODE2 links, and the library itself reports ODE_double_precision.
hopslope_double_precision_check(HOPSLOPE_ODE_IS_DOUBLE PkgConfig::ODE [=[
#include <ode/ode.h>
static_assert(sizeof(dReal) == sizeof(double), "not dDOUBLE");
int main() {
  if (!dInitODE2(0)) return 1;
  const int ok = dCheckConfiguration("ODE_double_precision");
  dCloseODE();
  return ok ? 0 : 2;
}
]=])
if(NOT HOPSLOPE_ODE_IS_DOUBLE)
  hopslope_engine_unavailable(ode "ODE ${ODE_VERSION} found but it is not a working double-precision (dDOUBLE) build")
endif()
message(STATUS "hopslope: ODE ${ODE_VERSION} (dDOUBLE)")

add_library(hopslope_engine_ode STATIC ode_engine.cpp ode_tolerances.cpp)
target_link_libraries(hopslope_engine_ode PRIVATE hopslope_engine_iface hopslope_warnings PkgConfig::ODE)
# The installed package links a consumer with the same library, found the same way.
hopslope_engine_dependency("_hopslope_find_pkg_config(ODE ode)")
hopslope_conformance_test(ode ode_conformance_test.cpp)
hopslope_raw_bench(ode ode_raw_bench.cpp LIBS PkgConfig::ODE)

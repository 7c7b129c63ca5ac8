# The Python package `hopslope` (docs/python.md): the extension `_hopslope` (pybind11) over
# the run library and the tools library (the run's JSON, compare, sweep, conformance: the
# command line's own code), and the pure-Python half in python/hopslope/. Built for Debian's
# /usr/bin/python3 (the interpreter the plot helpers run too), whatever python3 is first on
# PATH; NumPy comes from Debian's python3-numpy.
option(HOPSLOPE_BUILD_PYTHON "Build the Python package hopslope (pybind11)" ON)
if(NOT HOPSLOPE_BUILD_PYTHON)
  return()
endif()
# A sanitizer build would need its runtime preloaded into the interpreter (it is not
# instrumented); the bindings are built and tested in the other builds.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "hopslope: Python bindings not built in a sanitizer build")
  return()
endif()

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the bindings are built for")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

# The extension links the static libraries into a shared object: they are compiled as
# position-independent code (without semantic interposition, as the plugins' are), which
# changes no result (the golden-hash and determinism tests hold). Every static library the
# tools library pulls in:
set(_todo hopslope_tools)
set(_static "")
while(_todo)
  list(POP_FRONT _todo _t)
  if(NOT TARGET ${_t} OR _t IN_LIST _static)
    continue()
  endif()
  get_target_property(_aliased ${_t} ALIASED_TARGET)
  if(_aliased)
    list(APPEND _todo ${_aliased})
    continue()
  endif()
  get_target_property(_type ${_t} TYPE)
  get_target_property(_imported ${_t} IMPORTED)
  if(_imported OR NOT (_type STREQUAL "STATIC_LIBRARY" OR _type STREQUAL "OBJECT_LIBRARY" OR _type STREQUAL "INTERFACE_LIBRARY"))
    continue()
  endif()
  list(APPEND _static ${_t})
  get_target_property(_deps ${_t} INTERFACE_LINK_LIBRARIES)
  if(NOT _type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(_more ${_t} LINK_LIBRARIES)
    list(APPEND _deps ${_more})
  endif()
  foreach(_d IN LISTS _deps)
    if(_d AND NOT _d MATCHES "^\\$<" AND NOT _d MATCHES "-NOTFOUND$")
      list(APPEND _todo ${_d})
    endif()
  endforeach()
endwhile()
# (hopslope_core and hopslope_engine_iface are made so by the top-level CMakeLists.txt, for plugins.)
list(REMOVE_ITEM _static hopslope_core hopslope_engine_iface)
foreach(_t IN LISTS _static)
  get_target_property(_type ${_t} TYPE)
  if(NOT _type STREQUAL "INTERFACE_LIBRARY")
    set_target_properties(${_t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${_t} PRIVATE -fno-semantic-interposition)
  endif()
endforeach()

# The package in the build tree: <build>/python/hopslope/ (the extension beside the .py
# files), the folder the tests put on PYTHONPATH.
set(HOPSLOPE_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "")
pybind11_add_module(_hopslope MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(_hopslope PRIVATE hopslope_tools hopslope_warnings)
set_target_properties(_hopslope PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/hopslope)
file(GLOB _py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hopslope/*.py)
set(_py_copies "")
foreach(_src IN LISTS _py_sources)
  get_filename_component(_name ${_src} NAME)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/hopslope/${_name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${_src} ${CMAKE_CURRENT_BINARY_DIR}/hopslope/${_name}
                     DEPENDS ${_src})
  list(APPEND _py_copies ${CMAKE_CURRENT_BINARY_DIR}/hopslope/${_name})
endforeach()
add_custom_target(hopslope_python ALL DEPENDS _hopslope ${_py_copies})

# cmake --install: <prefix>/lib/python3/dist-packages/hopslope/, where Debian's python3
# finds it with PYTHONPATH=<prefix>/lib/python3/dist-packages (for the prefix /usr, without).
set(HOPSLOPE_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the Python package hopslope (relative to the prefix)")
install(TARGETS _hopslope LIBRARY DESTINATION ${HOPSLOPE_PYTHON_INSTALL_DIR}/hopslope)
install(FILES ${_py_sources} DESTINATION ${HOPSLOPE_PYTHON_INSTALL_DIR}/hopslope)

if(HOPSLOPE_BUILD_TESTS)
  # pytest (python/tests): the bindings against the command line, bit for bit.
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};HOPSLOPE_CLI=$<TARGET_FILE:hopslope>;HOPSLOPE_SOURCE_DIR=${PROJECT_SOURCE_DIR};HOPSLOPE_TEST_PLUGIN=$<TARGET_FILE:hopslope_plugin_core_plugin>;HOPSLOPE_TEST_CONTROLLER_PLUGIN=$<TARGET_FILE:hopslope_plugin_leg_hold>;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endif()

if(HOPSLOPE_BUILD_TESTS)
  # cmake --install into a temporary prefix, then Debian's python3 runs hopslope from there
  # with PYTHONPATH=<prefix>/lib/python3/dist-packages only (tests/python_install_test.sh).
  add_test(NAME python_install COMMAND ${PROJECT_SOURCE_DIR}/tests/python_install_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(python_install PROPERTIES TIMEOUT 300)
endif()

if(HOPSLOPE_BUILD_TESTS)
  # The Python examples (examples/python), each run once with short durations: the
  # defaults are the real runs (3 s), the tests only check that they work.
  set(_example_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
  set(_examples ${PROJECT_SOURCE_DIR}/examples/python)
  add_test(NAME python_example_paper_runs
           COMMAND ${Python3_EXECUTABLE} ${_examples}/paper_runs.py ${CMAKE_CURRENT_BINARY_DIR}/example_paper_runs
                   --duration 0.5)
  add_test(NAME python_example_sweep_numpy
           COMMAND ${Python3_EXECUTABLE} ${_examples}/sweep_numpy.py --duration 0.4 --tilts 0.006,1 --engines core,ode)
  # The paper's step 1 written in Python against the C++ step 1 on every engine (exit 1
  # if a drift differs by more than 1e-12 m), and the environment with a random policy.
  add_test(NAME python_example_step1_controller
           COMMAND ${Python3_EXECUTABLE} ${_examples}/step1_controller.py --duration 0.6 --tilt 0.5)
  add_test(NAME python_example_env_random
           COMMAND ${Python3_EXECUTABLE} ${_examples}/env_random.py --episodes 2 --duration 0.5)
  set_tests_properties(python_example_paper_runs python_example_sweep_numpy python_example_step1_controller
                       python_example_env_random PROPERTIES TIMEOUT 120 ENVIRONMENT "${_example_env}")
endif()

# `import poiplan` (docs/python.md): a pybind11 extension over the framework, built when
# pybind11 and Python 3's headers are found, for the Python of POIPLAN_PYTHON (Debian's
# /usr/bin/python3 by default: python3-numpy, python3-pytest and pybind11-dev install for it).
# Without the module its tests are registered as skipped (ctest SKIP, exit code 77).
function(poiplan_python_tests_skipped reason)
  if(POIPLAN_BUILD_TESTS)
    add_test(NAME python.pytest COMMAND ${CMAKE_COMMAND} -E echo "SKIP: ${reason}")
    set_tests_properties(python.pytest PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
  endif()
endfunction()
if(POIPLAN_SANITIZE)
  message(STATUS "poiplan: Python module not built: POIPLAN_SANITIZE is ON "
                 "(the interpreter would need libasan preloaded); build without it")
  poiplan_python_tests_skipped("the Python module is not built with POIPLAN_SANITIZE")
  return()
endif()
if(EXISTS /usr/bin/python3)
  set(_poiplan_default_python /usr/bin/python3)
endif()
set(POIPLAN_PYTHON "${_poiplan_default_python}" CACHE FILEPATH
    "Python 3 interpreter to build the poiplan module for (empty: the first found)")
if(POIPLAN_PYTHON)
  set(Python3_EXECUTABLE ${POIPLAN_PYTHON})
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "poiplan: Python module not built: needs pybind11 and the headers of Python 3 "
                 "(POIPLAN_PYTHON=${POIPLAN_PYTHON}; Debian: apt-get install pybind11-dev python3-dev)")
  set(POIPLAN_PYTHON_MODULE OFF CACHE INTERNAL "")
  poiplan_python_tests_skipped("pybind11 or Python 3's headers were not found at configure time")
  return()
endif()
set(POIPLAN_PYTHON_MODULE ON CACHE INTERNAL "")
message(STATUS "poiplan: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION})")

# The package in the build tree: build/python/poiplan/{__init__.py, _poiplan.*.so}.
set(POIPLAN_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
# NO_EXTRAS: no link-time optimisation (minutes at -j1; the module only converts and calls).
pybind11_add_module(poiplan_python MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(poiplan_python PRIVATE poiplan::core poiplan::sim poiplan::experiments
                      poiplan_warnings)
target_compile_definitions(poiplan_python PRIVATE POIPLAN_VERSION="${PROJECT_VERSION}")
# Installed below <prefix>/lib/python3/dist-packages/poiplan (Debian's layout), the framework
# libraries three folders up.
set(POIPLAN_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/poiplan)
file(RELATIVE_PATH _poiplan_rpath /${POIPLAN_PYTHON_INSTALL_DIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(poiplan_python PROPERTIES
  OUTPUT_NAME _poiplan
  LIBRARY_OUTPUT_DIRECTORY ${POIPLAN_PYTHON_BUILD_DIR}/poiplan
  BUILD_RPATH ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}
  INSTALL_RPATH "$ORIGIN/${_poiplan_rpath}")
# The bundled plugins are found next to libpoiplan; build them with the module.
get_property(_poiplan_plugins GLOBAL PROPERTY POIPLAN_BUNDLED_PLUGINS)
if(_poiplan_plugins)
  add_dependencies(poiplan_python ${_poiplan_plugins})
endif()
configure_file(src/poiplan/__init__.py ${POIPLAN_PYTHON_BUILD_DIR}/poiplan/__init__.py COPYONLY)
install(TARGETS poiplan_python LIBRARY DESTINATION ${POIPLAN_PYTHON_INSTALL_DIR})
install(FILES src/poiplan/__init__.py DESTINATION ${POIPLAN_PYTHON_INSTALL_DIR})

if(POIPLAN_BUILD_TESTS)
  # pytest with the interpreter the module was built for, the module from the build tree, and
  # the references it checks against: the `poiplan` command and the test plugins.
  add_test(NAME python.pytest
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${POIPLAN_PYTHON_BUILD_DIR}
                   POIPLAN_EXE=$<TARGET_FILE:poiplan> POIPLAN_TEST_PLUGIN_DIR=${TEST_PLUGIN_DIR}
                   POIPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 600)
endif()

# The Python package `vantage` (issue 29): a pybind11 extension over the library plus the pure
# Python files beside it, laid out in ${CMAKE_CURRENT_BINARY_DIR}/vantage so that
# PYTHONPATH=build/python imports the build tree's package; `make install` puts the same
# package into the Python site dir under CMAKE_INSTALL_PREFIX.
set(VANTAGE_PY_PACKAGE ${CMAKE_CURRENT_BINARY_DIR}/vantage)

# NO_EXTRAS: no LTO (the library is not built with it; a link-time-optimised link of it is minutes) and no strip.
pybind11_add_module(vantage_python MODULE NO_EXTRAS
  src/module.cpp
  src/arrays.cpp
  src/errors.cpp
  src/paths.cpp
  src/site_api.cpp
  src/plan_api.cpp
  src/audit_api.cpp
  src/planners_api.cpp)
set_target_properties(vantage_python PROPERTIES OUTPUT_NAME _vantage LIBRARY_OUTPUT_DIRECTORY ${VANTAGE_PY_PACKAGE})
target_link_libraries(vantage_python PRIVATE vantage vantage_warnings Python::NumPy)

# The package's Python files, copied at build time (an edit shows up on the next build).
set(VANTAGE_PY_FILES __init__.py _errors.py __init__.pyi py.typed)
foreach(f ${VANTAGE_PY_FILES})
  add_custom_command(OUTPUT ${VANTAGE_PY_PACKAGE}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/vantage/${f} ${VANTAGE_PY_PACKAGE}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vantage/${f})
  list(APPEND VANTAGE_PY_OUTPUTS ${VANTAGE_PY_PACKAGE}/${f})
endforeach()
add_custom_target(vantage_python_files ALL DEPENDS ${VANTAGE_PY_OUTPUTS})
add_dependencies(vantage_python vantage_python_files)

# Install: the site dir of the interpreter's default scheme, relative to the install prefix
# (Debian: lib/python3.11/dist-packages, which /usr/local's python3 reads; elsewhere
# lib/python3.X/site-packages). scikit-build-core (pyproject.toml) installs into the wheel instead.
if(SKBUILD)
  set(VANTAGE_PYTHON_INSTALL_DIR_DEFAULT .)
else()
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c
      "import sysconfig as s; k = s.get_default_scheme(); p = s.get_path('platlib', k, vars={'platbase': '@', 'base': '@'}); p = p[2:]; print(p[6:] if k == 'posix_local' and p.startswith('local/') else p)"
    OUTPUT_VARIABLE VANTAGE_PYTHON_INSTALL_DIR_DEFAULT OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
endif()
set(VANTAGE_PYTHON_INSTALL_DIR ${VANTAGE_PYTHON_INSTALL_DIR_DEFAULT} CACHE STRING
    "Where `make install` puts the Python package vantage/, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS vantage_python LIBRARY DESTINATION ${VANTAGE_PYTHON_INSTALL_DIR}/vantage COMPONENT python)
install(FILES ${VANTAGE_PY_OUTPUTS} DESTINATION ${VANTAGE_PYTHON_INSTALL_DIR}/vantage COMPONENT python)

# The pytest suite (tests/python/test_*.py), one ctest entry per file, run by Debian's
# interpreter on the build tree's package; the CLI's path for the tests that compare with it.
if(VANTAGE_BUILD_TESTS)
  file(GLOB VANTAGE_PY_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(t ${VANTAGE_PY_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME Python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(Python.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};VANTAGE_CLI=$<TARGET_FILE:vantage_cli>;VANTAGE_SOURCE_DIR=${PROJECT_SOURCE_DIR};VANTAGE_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
  endforeach()
endif()

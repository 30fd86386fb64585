# The `siloscope` Python package: the continuum models and the fit compiled with pybind11 (Debian's
# pybind11-dev), the run-file reader in Python on h5py. Built beside the binaries in
# build/python/siloscope, so `PYTHONPATH=build/python python3 -c "import siloscope"` works.
# Debian's interpreter is the one its numpy, h5py, matplotlib and pytest packages serve; a
# pyenv or virtualenv python earlier on PATH would lack them.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the siloscope Python module is not built (apt-get install pybind11-dev)")
  return()
endif()

set(package_dir ${CMAKE_BINARY_DIR}/python/siloscope)
pybind11_add_module(siloscope_python_core NO_EXTRAS module.cpp)
set_target_properties(siloscope_python_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(siloscope_python_core PRIVATE Siloscope::compare_core)
foreach(source __init__.py run_file.py table_row.py)
  configure_file(siloscope/${source} ${package_dir}/${source} COPYONLY)
endforeach()
# fit() asks the compare built beside the package for its table row (table_row.py).
file(GENERATE OUTPUT ${package_dir}/_paths.py
     CONTENT "COMPARE_EXECUTABLE = \"$<TARGET_FILE:compare>\"\n")
add_dependencies(siloscope_python_core compare)

add_test(NAME python.siloscope
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python.siloscope PROPERTIES
                     ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SILOSCOPE_DEM=$<TARGET_FILE:dem>;SILOSCOPE_ROOT=${PROJECT_SOURCE_DIR}"
                     TIMEOUT 600)

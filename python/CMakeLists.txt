# The Python module `fieldtrack` (docs/python.md): the package python/fieldtrack/ copied into
# build/python/fieldtrack/ beside the pybind11 extension _core, so that
# PYTHONPATH=build/python /usr/bin/python3 -c 'import fieldtrack' works from the build tree;
# `cmake --install` puts the package into Debian's search path under the prefix.

# Debian's Python by default, not the first python3 on PATH (a pyenv one, say).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
set(fieldtrack_python_missing
    "the Python module needs Debian's pybind11-dev and python3-numpy (sh scripts/setup.sh \
installs them), or configure with -DFIELDTRACK_PYTHON=OFF")
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(FATAL_ERROR "fieldtrack: no Python 3 interpreter with its headers found; "
                      "${fieldtrack_python_missing} (and python3-dev)")
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "fieldtrack: pybind11 not found; ${fieldtrack_python_missing}")
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE numpy_status
                OUTPUT_QUIET ERROR_QUIET)
if(NOT numpy_status EQUAL 0)
  message(FATAL_ERROR "fieldtrack: ${Python3_EXECUTABLE} cannot import numpy; "
                      "${fieldtrack_python_missing}")
endif()

set(FIELDTRACK_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where `cmake --install` puts the package, relative to the prefix")

pybind11_add_module(fieldtrack_core MODULE core_module.cc python_components.cc)
target_link_libraries(fieldtrack_core PRIVATE ft_cli)
target_include_directories(fieldtrack_core PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(fieldtrack_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${FIELDTRACK_PYTHON_DIR}/fieldtrack)

set(fieldtrack_python_sources __init__.py __main__.py _runs.py)
foreach(f ${fieldtrack_python_sources})
  configure_file(fieldtrack/${f} ${FIELDTRACK_PYTHON_DIR}/fieldtrack/${f} COPYONLY)
endforeach()

install(TARGETS fieldtrack_core LIBRARY DESTINATION ${FIELDTRACK_PYTHON_INSTALL_DIR}/fieldtrack)
foreach(f ${fieldtrack_python_sources})
  install(FILES ${FIELDTRACK_PYTHON_DIR}/fieldtrack/${f}
          DESTINATION ${FIELDTRACK_PYTHON_INSTALL_DIR}/fieldtrack)
endforeach()

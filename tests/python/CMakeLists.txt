# The Python module's tests (pytest, Debian's python3-pytest), one CTest test per file so that
# `ctest -j` spreads them; label `python`. They import fieldtrack from the build tree.
set(fieldtrack_pytest_files test_errors.py test_run.py test_simulation.py test_components.py
                            test_example.py)
foreach(f ${fieldtrack_pytest_files})
  get_filename_component(name ${f} NAME_WE)
  add_test(NAME Python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/${f}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.${name} PROPERTIES
    LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${FIELDTRACK_PYTHON_DIR};FIELDTRACK_EXE=$<TARGET_FILE:fieldtrack>;PYTHONDONTWRITEBYTECODE=1")
endforeach()

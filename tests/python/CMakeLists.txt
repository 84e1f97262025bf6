# SPDX-License-Identifier: MIT
# The Python module's tests (pytest, Debian's python3-pytest), one CTest entry per file, run
# on the module in the build tree as a user of PYTHONPATH=build/python would.
file(GLOB VOLSIG_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${VOLSIG_PYTHON_TESTS})
  get_filename_component(stem ${file} NAME_WE)
  add_test(NAME Python.${stem}
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Python.${stem} PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;VOLSIG_CLI=$<TARGET_FILE:volsig_cli>;VOLSIG_BUILD_DIR=${CMAKE_BINARY_DIR}")
endforeach()

# SPDX-License-Identifier: MIT
# CTest fixture StudyCmd.quick_run: `volsig study sphere --quick` once into REPORT (a fresh
# folder), for the StudyCmd.* checks of tests/cli/test_study_cmd.cpp.
#   cmake -DVOLSIG=<volsig> -DREPORT=<folder> -P run_study_quick.cmake
file(REMOVE_RECURSE "${REPORT}")
execute_process(COMMAND "${VOLSIG}" study sphere --quick -o "${REPORT}" -q
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "volsig study sphere --quick failed (${rc}):\n${err}")
endif()
message(STATUS "study report: ${out}")

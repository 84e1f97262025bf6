# SPDX-License-Identifier: MIT
volsig_add_test(volsig_cli_tests LIBS volsig nlohmann_json::nlohmann_json SOURCES
  test_info.cpp
  test_convert.cpp
  test_interrupted_writes.cpp
  test_synth_cmd.cpp
  test_broken_inputs.cpp
  test_demo.cpp
  test_memory.cpp
  test_hist_cmd.cpp
  test_arcs_cmd.cpp
  test_simplify_cmd.cpp
  test_derive_cmd.cpp
  test_hist_shared_data.cpp
  test_scan_formats_cmd.cpp
  test_tf_cmd.cpp
  test_render_cmd.cpp
  test_field_flags.cpp
  ${PROJECT_SOURCE_DIR}/apps/volsig/field_flags.cpp
  test_methods_cmd.cpp
)
add_dependencies(volsig_cli_tests volsig_cli)
# The field → flag table is part of the command (apps/volsig), tested here directly.
target_include_directories(volsig_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/volsig)

# The study report writer on constructed results, and `volsig study` itself. The quick
# study runs once, as the CTest fixture StudyCmd.quick_run; the StudyCmd.* checks read
# its folder (given in VOLSIG_STUDY_REPORT).
set(VOLSIG_STUDY_QUICK_REPORT ${CMAKE_CURRENT_BINARY_DIR}/study-quick-report)
add_test(NAME StudyCmd.quick_run COMMAND ${CMAKE_COMMAND} -DVOLSIG=$<TARGET_FILE:volsig_cli>
  -DREPORT=${VOLSIG_STUDY_QUICK_REPORT} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_study_quick.cmake)
set_tests_properties(StudyCmd.quick_run PROPERTIES FIXTURES_SETUP volsig_study_quick
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 300)
add_executable(volsig_study_cmd_tests test_study_cmd.cpp test_study_report.cpp)
target_link_libraries(volsig_study_cmd_tests PRIVATE volsig nlohmann_json::nlohmann_json
  volsig_test_support GTest::gtest_main volsig_warnings)
add_dependencies(volsig_study_cmd_tests volsig_cli)
gtest_discover_tests(volsig_study_cmd_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 TEST_FILTER "StudyCmd.*"
  PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED volsig_study_quick
  ENVIRONMENT VOLSIG_STUDY_REPORT=${VOLSIG_STUDY_QUICK_REPORT})
gtest_discover_tests(volsig_study_cmd_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 TEST_FILTER "StudyReport.*"
  PROPERTIES TIMEOUT 120)

# The report in Debian's headless Chromium (tests/browser/): no console errors, every
# image loads. Skipped (77) only where node or /usr/bin/chromium is absent.
add_test(NAME StudyReport.browser COMMAND sh ${PROJECT_SOURCE_DIR}/tests/browser/run_check.sh
  $<TARGET_FILE:volsig_cli> ${CMAKE_CURRENT_BINARY_DIR}/study-browser-report)
set_tests_properties(StudyReport.browser PROPERTIES SKIP_RETURN_CODE 77
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 600)

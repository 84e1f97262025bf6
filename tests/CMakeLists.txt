# SPDX-License-Identifier: MIT
# Tests mirror src/: one GoogleTest executable per module, each test registered with CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(volsig_test_support STATIC support/test_support.cpp)
target_include_directories(volsig_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests
  ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(volsig_test_support PUBLIC volsig_core GTest::gtest PRIVATE volsig_warnings)
# The clone's paths go to test_support.cpp alone (source_dir(), cli_path()): on every
# test object they would make ccache miss them all in each fresh clone.
target_compile_definitions(volsig_test_support PRIVATE
  VOLSIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VOLSIG_CLI_PATH="$<TARGET_FILE:volsig_cli>")
target_compile_definitions(volsig_test_support PUBLIC $<$<BOOL:${VOLSIG_SANITIZE}>:VOLSIG_SANITIZED>)

# volsig_add_test(NAME LIBS <libraries> SOURCES <files>)
function(volsig_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} volsig_test_support GTest::gtest_main
    volsig_warnings)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(synth)
add_subdirectory(hist)
add_subdirectory(arcs)
add_subdirectory(deriv)
add_subdirectory(picture)
add_subdirectory(stats)
add_subdirectory(dist)
add_subdirectory(study)
add_subdirectory(tf)
add_subdirectory(simplify)
add_subdirectory(render)
add_subdirectory(session)
add_subdirectory(registry)
add_subdirectory(cli)
add_subdirectory(server)
if(VOLSIG_BUILD_PYTHON)
  add_subdirectory(python)
endif()

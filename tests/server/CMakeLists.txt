# SPDX-License-Identifier: MIT
# The designer's server (docs/SERVER.md), in-process on a free port, through a small
# Boost.Beast client of the tests' own (client.hpp).
volsig_add_test(test_server LIBS volsig_server volsig_synth volsig_io volsig_stats volsig_tf
  volsig_registry volsig_beast PNG::PNG nlohmann_json::nlohmann_json Threads::Threads SOURCES
  client.cpp
  png_decode.cpp
  test_access.cpp
  test_api.cpp
  test_arcs_simplify_api.cpp
  test_websocket.cpp
  test_autosave.cpp
)
# volsig_beast: the client sees Beast configured exactly as src/server does.
# ServerApi.InfoIsVolsigInfo compares /api/info with `volsig info --json`.
add_dependencies(test_server volsig_cli)

# `volsig serve` under Debian's wrk: 32 connections for 10 s, no socket errors, all 2xx.
# Skipped (77) only where /usr/bin/wrk is absent.
add_test(NAME Server.load_wrk COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/load_test.sh
  $<TARGET_FILE:volsig_cli> ${CMAKE_CURRENT_BINARY_DIR}/load-wrk)
set_tests_properties(Server.load_wrk PROPERTIES SKIP_RETURN_CODE 77
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 300)

# The designer page in Debian's headless Chromium (tests/browser/designer.mjs), used as a
# person would: histogram, widgets, curve, undo/redo, reload, restart, export, the mesh.
# Skipped (77) only where node or /usr/bin/chromium is absent.
add_test(NAME Designer.browser COMMAND sh ${PROJECT_SOURCE_DIR}/tests/browser/run_designer.sh
  $<TARGET_FILE:volsig_cli> ${CMAKE_CURRENT_BINARY_DIR}/designer-browser)
set_tests_properties(Designer.browser PROPERTIES SKIP_RETURN_CODE 77
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 600)

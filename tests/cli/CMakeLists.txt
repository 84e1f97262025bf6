# SPDX-License-Identifier: MIT
volsig_add_test(volsig_cli_tests LIBS volsig nlohmann_json::nlohmann_json SOURCES
  test_info.cpp
  test_convert.cpp
  test_synth_cmd.cpp
  test_broken_inputs.cpp
  test_demo.cpp
  test_memory.cpp
  test_hist_cmd.cpp
  test_hist_shared_data.cpp
)
add_dependencies(volsig_cli_tests volsig_cli)

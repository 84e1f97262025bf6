# SPDX-License-Identifier: MIT
# The volsig command: main.cpp dispatches, one file per subcommand (as Teem's unu).
add_executable(volsig_cli
  main.cpp
  cli_common.cpp
  cmd_info.cpp
  cmd_convert.cpp
  cmd_synth.cpp
  cmd_demo.cpp
  cmd_hist.cpp
  cmd_arcs.cpp
  cmd_simplify.cpp
  cmd_derive.cpp
  cmd_study.cpp
  cmd_tf.cpp
  cmd_tf_design.cpp
  cmd_tf_output.cpp
  tf_cli.cpp
  cmd_render.cpp
  cmd_methods.cpp
  cmd_serve.cpp
  stats_options.cpp
  field_flags.cpp
)
set_target_properties(volsig_cli PROPERTIES OUTPUT_NAME volsig)
target_compile_definitions(volsig_cli PRIVATE VOLSIG_VERSION="${PROJECT_VERSION}")
target_link_libraries(volsig_cli PRIVATE volsig volsig_server CLI11::CLI11 nlohmann_json::nlohmann_json
  volsig_warnings)

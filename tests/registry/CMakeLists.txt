# SPDX-License-Identifier: MIT
volsig_add_test(test_registry LIBS volsig_registry nlohmann_json::nlohmann_json SOURCES
  test_registry.cpp
  test_methods_page.cpp
  test_request_options.cpp
)

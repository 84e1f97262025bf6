# SPDX-License-Identifier: MIT
# The designer's server (docs/SERVER.md): Boost.Beast (header-only, Debian's libboost-dev),
# libjpeg-turbo for frames while dragging, and the page (web/designer/) built in.
find_package(Boost 1.74 REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)

file(GLOB_RECURSE VOLSIG_PAGE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/designer/*)
set(VOLSIG_PAGE_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_page.cpp)
add_custom_command(OUTPUT ${VOLSIG_PAGE_CPP}
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/web/designer -DOUT=${VOLSIG_PAGE_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${VOLSIG_PAGE_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the designer's page")

# Beast is header-only: every target that includes it must see it configured the same
# way (two differently configured copies of its inline functions in one binary are an ODR
# violation that crashes), so the configuration is one INTERFACE target.
add_library(volsig_beast INTERFACE)
target_include_directories(volsig_beast SYSTEM INTERFACE ${Boost_INCLUDE_DIRS})
target_compile_definitions(volsig_beast INTERFACE BOOST_BEAST_USE_STD_STRING_VIEW BOOST_ASIO_NO_DEPRECATED)

add_library(volsig_server STATIC
  server.cpp
  connection.cpp
  hub.cpp
  workspace.cpp
  workspace_simplify.cpp
  request_json.cpp
  frame_encoding.cpp
  ${VOLSIG_PAGE_CPP}
)
target_include_directories(volsig_server PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(volsig_server PUBLIC volsig_session volsig_registry volsig_synth volsig_io volsig_simplify
  PRIVATE volsig_beast nlohmann_json::nlohmann_json PkgConfig::TURBOJPEG volsig_picture Threads::Threads volsig_warnings)

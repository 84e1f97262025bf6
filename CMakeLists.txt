# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(volsig VERSION 0.1.0 LANGUAGES C CXX)

option(VOLSIG_WERROR "Treat compiler warnings as errors" OFF)
option(VOLSIG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VOLSIG_BUILD_TESTS "Build the test suite" ON)
option(VOLSIG_BUILD_BENCH "Build the benchmarks" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(cmake/Dependencies.cmake)

# Warnings as an INTERFACE target so every volsig target opts in the same way. GCC's
# -Wmissing-field-initializers fires on designated initialisers that rely on member
# defaults, which is the style we want for options structs: it is switched off.
add_library(volsig_warnings INTERFACE)
target_compile_options(volsig_warnings INTERFACE -Wall -Wextra -Wpedantic
  -Wno-missing-field-initializers
  $<$<BOOL:${VOLSIG_WERROR}>:-Werror>)

add_library(volsig_sanitize INTERFACE)
if(VOLSIG_SANITIZE)
  target_compile_options(volsig_sanitize INTERFACE -fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(volsig_sanitize INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(src)
add_subdirectory(apps/volsig)

if(VOLSIG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VOLSIG_BUILD_BENCH)
  add_subdirectory(bench)
endif()

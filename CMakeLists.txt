# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(volsig VERSION 0.1.0 LANGUAGES C CXX)

option(VOLSIG_WERROR "Treat compiler warnings as errors" OFF)
option(VOLSIG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VOLSIG_BUILD_TESTS "Build the test suite" ON)
option(VOLSIG_BUILD_BENCH "Build the benchmarks" ON)
option(VOLSIG_BUILD_PYTHON "Build the Python module (python/)" ON)
# libFuzzer builds of the fuzz targets (clang only; `make fuzz`, fuzz/README.md).
option(VOLSIG_FUZZ "Build the fuzz targets with libFuzzer (clang)" OFF)
option(VOLSIG_COVERAGE "Clang source-based coverage in every volsig library (make fuzz-coverage)" OFF)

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
if(VOLSIG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VOLSIG_FUZZ needs clang (CXX=clang++-14)")
  endif()
  # Coverage for libFuzzer in every volsig library; the targets add -fsanitize=fuzzer.
  target_compile_options(volsig_sanitize INTERFACE -fsanitize=fuzzer-no-link)
  set(VOLSIG_SANITIZE ON)
endif()
if(VOLSIG_COVERAGE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VOLSIG_COVERAGE needs clang (CXX=clang++-14)")
  endif()
  target_compile_options(volsig_sanitize INTERFACE -fprofile-instr-generate -fcoverage-mapping)
  target_link_options(volsig_sanitize INTERFACE -fprofile-instr-generate)
endif()
if(VOLSIG_SANITIZE)
  target_compile_options(volsig_sanitize INTERFACE -fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(volsig_sanitize INTERFACE -fsanitize=address,undefined)
endif()

# The Python module is a shared object that links the static libraries: their code must
# be position-independent (the release build's -fPIE becomes -fPIC; the sanitizer build,
# without the module, keeps its flags).
#
# Debian's NumPy and pytest live in /usr/bin/python3's dist-packages; another python3
# earlier on PATH (pyenv) would see neither, so that interpreter is the default.
if(VOLSIG_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG REQUIRED)
endif()

add_subdirectory(src)
add_subdirectory(apps/volsig)
if(VOLSIG_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(VOLSIG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
if(VOLSIG_BUILD_BENCH)
  add_subdirectory(bench)
endif()

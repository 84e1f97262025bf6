# SPDX-License-Identifier: MIT
# Fuzz targets (fuzz/README.md). Built twice over:
#  - with VOLSIG_FUZZ=ON (clang-14, `make fuzz`): libFuzzer drives each target, with ASan
#    and UBSan, for FUZZ_SECONDS;
#  - in every other build: the same targets with replay_main.cpp, which CTest runs over
#    the checked-in corpus and every crash input ever found (Fuzz.<target>), so that a
#    finding stays fixed (under ASan + UBSan in `make test-sanitize` too).
set(VOLSIG_FUZZ_FORMATS nrrd vtk vti vtu vts pvd mha slc off nii dcm case exo)

function(volsig_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;DEFINES" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE ${F_DEFINES})
  target_link_libraries(${name} PRIVATE ${F_LIBS} volsig_warnings)
  if(VOLSIG_FUZZ)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(volsig_fuzz_targets ${name})
  else()
    target_sources(${name} PRIVATE replay_main.cpp)
    add_dependencies(volsig_fuzz_replays ${name})
    if(VOLSIG_BUILD_TESTS)
      set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
      set(crashes ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${name})
      add_test(NAME Fuzz.${name} COMMAND ${name} ${corpus} ${crashes})
      # Under the sanitizers the replays leave VTK's own leaks on malformed files to the
      # fuzzers' suppressions (lsan.supp: whole VTK libraries, such as MetaIO's), not to
      # the unit tests' narrower ones.
      set_tests_properties(Fuzz.${name} PROPERTIES TIMEOUT 300
        ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
    endif()
  endif()
endfunction()

if(VOLSIG_FUZZ)
  add_custom_target(volsig_fuzz_targets)
else()
  add_custom_target(volsig_fuzz_replays)  # the replay builds of every target (fuzz/coverage)
endif()

foreach(format ${VOLSIG_FUZZ_FORMATS})
  volsig_fuzz_target(fuzz_read_${format} SOURCES fuzz_read.cpp LIBS volsig_io
    DEFINES "VOLSIG_FUZZ_EXTENSION=\".${format}\"")
endforeach()
volsig_fuzz_target(fuzz_read_raw SOURCES fuzz_read_pair.cpp LIBS volsig_io DEFINES VOLSIG_FUZZ_RAW)
volsig_fuzz_target(fuzz_read_plot3d SOURCES fuzz_read_pair.cpp LIBS volsig_io DEFINES VOLSIG_FUZZ_PLOT3D)
volsig_fuzz_target(fuzz_tf_document SOURCES fuzz_tf_document.cpp LIBS volsig_tf)
volsig_fuzz_target(fuzz_tf_editor SOURCES fuzz_tf_editor.cpp LIBS volsig_tf)
volsig_fuzz_target(fuzz_server_request SOURCES fuzz_server_request.cpp LIBS volsig_server)

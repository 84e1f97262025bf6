# SPDX-License-Identifier: MIT
# VTK's heavy headers stay in src/io/vtk/; everything else here is light.
add_library(volsig_io STATIC
  io.cpp
  convert.cpp
  memory_limit.cpp
  nrrd_io.cpp
  off_io.cpp
  raw_reader.cpp
  grid_box.cpp
  block_reader.cpp
  series.cpp
  series_writer.cpp
  read_cancel.cpp
  dicom_io.cpp
  stderr_capture.cpp
  isolated.cpp
)
add_subdirectory(vtk)
target_include_directories(volsig_io PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(volsig_io SYSTEM PRIVATE ${GDCM_INCLUDE_DIRS})
target_link_libraries(volsig_io PUBLIC volsig_core PRIVATE volsig_teem ZLIB::ZLIB gdcmMSFF
  volsig_warnings)

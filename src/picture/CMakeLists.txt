# SPDX-License-Identifier: MIT
# Teem stays in counts_writer.cpp (NRRD counts), libpng in png_writer.cpp.
add_library(volsig_picture STATIC
  colormap.cpp
  font.cpp
  render_histogram.cpp
  png_writer.cpp
  counts_writer.cpp
)
target_link_libraries(volsig_picture PUBLIC volsig_hist PRIVATE PNG::PNG volsig_teem
  volsig_warnings)

# SPDX-License-Identifier: MIT
volsig_add_test(volsig_io_tests LIBS volsig_io volsig_deriv SOURCES
  test_nrrd.cpp
  test_nrrd_data.cpp
  test_off.cpp
  test_raw.cpp
  test_series.cpp
  test_memory_limit.cpp
  test_isolated.cpp
  test_netcdf_header_check.cpp
  test_vtk_legacy.cpp
  test_vtk_xml.cpp
  test_vtk_image_formats.cpp
  test_plot3d.cpp
  test_vtk_scan_formats.cpp
)
target_sources(volsig_io_tests PRIVATE test_vtk_writers.cpp)
# Teem reads the NRRD layouts too, as the reference volsig's own data reading must match.
target_link_libraries(volsig_io_tests PRIVATE volsig_teem ZLIB::ZLIB)
# The netCDF library writes the classic files the Exodus header check must accept.
find_library(VOLSIG_NETCDF_LIBRARY netcdf REQUIRED)
target_link_libraries(volsig_io_tests PRIVATE ${VOLSIG_NETCDF_LIBRARY})

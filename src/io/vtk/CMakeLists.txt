# SPDX-License-Identifier: MIT
target_sources(volsig_io PRIVATE
  vtk_capture.cpp
  vtk_convert.cpp
  vtk_legacy.cpp
  vtk_legacy_check.cpp
  vtk_xml_check.cpp
  vtk_xml.cpp
  vtk_pvd.cpp
  vtk_image_formats.cpp
  vtk_slc.cpp
  vtk_plot3d.cpp
  vtk_writers.cpp
  vtk_nifti.cpp
  vtk_mesh_series.cpp
  vtk_openfoam.cpp
  vtk_ensight.cpp
  vtk_exodus.cpp
  netcdf_header_check.cpp
)
target_link_libraries(volsig_io PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS volsig_io MODULES ${VTK_LIBRARIES})

# SPDX-License-Identifier: MIT
# Every third-party library volsig uses, found once (see docs/DEPENDENCIES.md).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(TBB REQUIRED)
# CGAL ships a FindEigen3.cmake without the Eigen3::Eigen target: ask for the config package.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel
  IOLegacy IOXML IOImage IOParallel IOGeometry IOEnSight IOExodus FiltersCore FiltersGeneral)

# GDCM reads DICOM (src/io/dicom_io.cpp); its config package also describes the VTK
# bridge (libvtkgdcm), which volsig does not use.
find_package(GDCM 3 REQUIRED)

# Teem's installed TeemConfig.cmake points at Debian's build folder: link the library directly.
find_library(TEEM_LIB teem REQUIRED)
find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
add_library(volsig_teem INTERFACE)
target_link_libraries(volsig_teem INTERFACE ${TEEM_LIB})
target_include_directories(volsig_teem SYSTEM INTERFACE ${TEEM_INCLUDE_DIR})

find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)

# MPI (OpenMPI, installed with libvtk9-dev) and DIY2 as vendored in VTK's headers
# (vtk-9.1/vtkdiy2, namespace vtkdiy2), for src/dist; docs/DISTRIBUTED.md. Without MPI
# the distributed code builds in DIY's one-process mode.
option(VOLSIG_MPI "Build the distributed statistics with MPI (DIY in one-process mode without)" ON)
find_path(VOLSIG_DIY2_INCLUDE_DIR vtk_diy2.h PATH_SUFFIXES vtk-9.1 REQUIRED)
if(VOLSIG_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  find_program(VOLSIG_MPIEXEC NAMES mpirun mpiexec REQUIRED)
endif()

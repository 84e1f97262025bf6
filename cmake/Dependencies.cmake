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

// SPDX-License-Identifier: MIT
#pragma once
// Internal: one reader/writer per format family, dispatched by io.cpp. Each throws
// volsig::Error naming the file and the field on bad input.
#include <filesystem>
#include <string>
#include <vector>

#include "volsig/io.hpp"

namespace volsig::io::detail {

namespace fs = std::filesystem;

// NRRD through Teem (nrrd_io.cpp): .nrrd and .nhdr (detached data, data file patterns),
// raw and gzip encodings, every scalar type, both endians, spacings/space directions/origin.
Dataset read_nrrd(const fs::path& path, const ReadOptions& options);
void write_nrrd(const Dataset& data, const fs::path& path, const WriteOptions& options);

// Our own small formats.
Dataset read_off(const fs::path& path, const ReadOptions& options);       // off_io.cpp
void write_off(const Dataset& data, const fs::path& path, const WriteOptions& options);
Dataset read_raw(const fs::path& path, const RawLayout& layout, const ReadOptions& options);
// Their box layouts (io::grid_layout): the same header checks, no data read.
std::optional<GridLayout> nrrd_layout(const fs::path& path, const ReadOptions& options);
GridLayout raw_layout(const fs::path& path, const RawLayout& layout, const ReadOptions& options);

// DICOM through GDCM (dicom_io.cpp): the files of one series, stacked by position;
// `what` names them in messages (the folder, or the first file).
Dataset read_dicom(const std::vector<fs::path>& files, const std::string& what,
                   const ReadOptions& options);
Dataset read_dicom_file(const fs::path& path, const ReadOptions& options);  // one file
bool is_dicom_file(const fs::path& path);  // "DICM" after the 128-byte preamble
std::vector<fs::path> dicom_files_in(const fs::path& folder);  // not recursive, sorted

// Through VTK (src/io/vtk/).
Dataset read_vtk_legacy(const fs::path& path, const ReadOptions& options);  // .vtk
Dataset read_vti(const fs::path& path, const ReadOptions& options);
Dataset read_vtu(const fs::path& path, const ReadOptions& options);
Dataset read_vts(const fs::path& path, const ReadOptions& options);  // → tets, 5 per hex
Dataset read_pvd(const fs::path& path, const ReadOptions& options);  // series
Dataset read_metaimage(const fs::path& path, const ReadOptions& options);  // .mhd/.mha
Dataset read_slc(const fs::path& path, const ReadOptions& options);
// PLOT3D grid file (`path`) plus options.q_file; scalar by options.array (default Density).
Dataset read_plot3d(const fs::path& path, const ReadOptions& options);
Dataset read_nifti(const fs::path& path, const ReadOptions& options);  // .nii, .nii.gz
// An OpenFOAM case: its folder, or any file in it (the .foam marker ParaView opens).
Dataset read_openfoam(const fs::path& path, const ReadOptions& options);
bool is_openfoam_case(const fs::path& folder);  // has constant/polyMesh or system/controlDict
Dataset read_ensight(const fs::path& path, const ReadOptions& options);  // .case
Dataset read_exodus(const fs::path& path, const ReadOptions& options);   // .e, .exo, .ex2
void write_vti(const Dataset& data, const fs::path& path, const WriteOptions& options);
void write_vtu(const Dataset& data, const fs::path& path, const WriteOptions& options);

}  // namespace volsig::io::detail

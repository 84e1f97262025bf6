// SPDX-License-Identifier: MIT
#pragma once
// Internal: one reader/writer per format family, dispatched by io.cpp. Each throws
// volsig::Error naming the file and the field on bad input.
#include <filesystem>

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
void write_vti(const Dataset& data, const fs::path& path, const WriteOptions& options);
void write_vtu(const Dataset& data, const fs::path& path, const WriteOptions& options);

}  // namespace volsig::io::detail

// SPDX-License-Identifier: MIT
#pragma once
// volsig::io: reading and writing datasets. The format is chosen by extension, or by
// content where the extension says nothing (.vtk legacy, .bin PLOT3D, raw).
//
// Readers (src/io/): NRRD .nrrd/.nhdr (Teem); VTK legacy .vtk, XML .vti/.vtu/.vts, .pvd
// series, MetaImage .mhd/.mha, SLC .slc, PLOT3D .xyz/.bin + --q, NIfTI .nii/.nii.gz,
// OpenFOAM cases (.foam or the case folder), EnSight .case, Exodus II .e/.exo/.ex2
// (VTK); .off tetrahedral
// meshes and headerless raw volumes (our own). Writers: .nrrd, .vti, .vtu, .off; only
// .vti and .vtu hold extra and vector arrays.
// Every failure is a volsig::Error naming the file and the field.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "volsig/dataset.hpp"

namespace volsig::io {

enum class Endian { little, big };

// Layout of a headerless raw volume (`--dims`, `--type`, `--endian`, `--spacing`).
struct RawLayout {
  Index3 dims{0, 0, 0};
  ScalarType type = ScalarType::u8;
  Endian endian = Endian::little;
  Vec3 spacing{1, 1, 1};
  std::uint64_t header_bytes = 0;  // bytes to skip at the start of the file
};

struct ReadOptions {
  std::string array;                 // scalar array by name; empty = first scalar array
  std::filesystem::path q_file;      // PLOT3D solution file for an .xyz/.bin grid
  std::optional<RawLayout> raw;      // read the file as a headerless raw volume
  // Sizes above this are refused before allocating (absurd headers, corrupt files).
  std::uint64_t max_samples = std::uint64_t{1} << 31;
  // The memory a read may fill, in bytes (the CLI's --max-memory); 0 = what the machine
  // has available when the read starts. Samples count 4 bytes each (the floats volsig
  // keeps), so a header whose sizes need more is refused before anything is allocated.
  std::uint64_t max_memory = 0;
};

// The bytes a read with these options may fill: max_memory, or the available memory.
std::uint64_t memory_limit(const ReadOptions& options);
// The number of samples a read with these options may hold: max_samples, lowered to
// max_memory (or the available memory) / 4 bytes.
std::uint64_t sample_limit(const ReadOptions& options);
// Bytes the machine has available now: MemAvailable of /proc/meminfo, else the free
// physical pages.
std::uint64_t available_memory();
// Parses a size for --max-memory: bytes, or a number with K, M, G or T (powers of 1024;
// "1.5G"); throws Error(field) on anything else.
std::uint64_t parse_memory_size(const std::string& text, const std::string& field);

// Reads one file (a .pvd reads the whole series it lists).
Dataset read(const std::filesystem::path& path, const ReadOptions& options = {});

// Reads a time series: each file one step with the same geometry. Times are the step
// indices unless the files say otherwise.
Dataset read_series(const std::vector<std::filesystem::path>& files,
                    const ReadOptions& options = {});

// What a user names on a command line: one file, a printf-style pattern of a series
// ("step_%03d.vti", when no file has that very name) or several files (a series).
Dataset read_inputs(const std::vector<std::string>& inputs, const ReadOptions& options = {});

// Expands a printf-style pattern with one integer conversion ("step_%03d.vti") into the
// files that exist, in numeric order, starting at 0 or 1, until the first missing index.
std::vector<std::filesystem::path> expand_pattern(const std::string& pattern);

// Where the samples of an uncompressed grid file lie, so that a box of it can be read
// without the rest (the distributed reads of volsig/dist.hpp).
struct GridLayout {
  GridGeometry geometry;
  std::string field = "scalars";  // the array's name
  std::filesystem::path data_file;
  std::uint64_t offset = 0;       // byte offset of node (0, 0, 0) in data_file
  ScalarType type = ScalarType::f32;
  bool swap = false;              // the values are in the other byte order
};
// The layout of a NRRD file with raw encoding (attached, or one detached data file) or of
// a headerless raw volume (options.raw), checked as read() checks them except for the
// sample and memory limits (no whole array is allocated). Nothing for any other format or
// encoding (gzip, ASCII, several data files): those are decoded whole. Throws
// volsig::Error for a file read() would refuse.
std::optional<GridLayout> grid_layout(const std::filesystem::path& path, const ReadOptions& options = {});
// The samples of the nodes [lo, hi) (x fastest), converted to float, into out (the box's
// size). Throws volsig::Error naming the file when it ends first or a read fails.
void read_grid_box(const GridLayout& layout, const Index3& lo, const Index3& hi, std::span<float> out);

// A per-sample array of several components (a gradient: 3), written beside the main
// scalar. `values` is interleaved: sample n's components at [n·components, (n + 1)·components).
struct VectorField {
  std::string name;             // array name in the file; must not repeat another array's
  int components = 3;           // ≥ 1
  std::vector<float> values;    // components × samples
};

struct WriteOptions {
  std::size_t step = 0;         // which time step to write (single-step formats)
  bool compress = true;         // zlib in .vti/.vtu, gzip in .nrrd
  // Extra per-sample arrays written beside the main scalar (e.g. analytic derivatives);
  // formats that hold one scalar only (.off, .nrrd) ignore them.
  std::vector<ScalarField> extra_arrays;
  // Multi-component arrays (.vti and .vtu only; the other formats refuse them with an
  // Error naming the array). The first 3-component one becomes the point data's active
  // vectors, which ParaView's glyphs and stream tracer use by default.
  std::vector<VectorField> vector_arrays;
};

// Writes atomically: to a temporary name beside `path`, renamed on success. Writing a
// structured dataset to .vtu/.off tetrahedralises it (5 tets per cell); writing a mesh
// to .nrrd/.vti is an error (no resampling is implied).
void write(const Dataset& data, const std::filesystem::path& path,
           const WriteOptions& options = {});

// Writes every time step: `target` is either a printf-style pattern with one integer
// conversion ("out/step_%03d.vti": one file per step, any writable extension) or a .pvd
// file (steps written beside it as <stem>_<NNN>.vti/.vtu, listed with their times).
void write_series(const Dataset& data, const std::string& target,
                  const WriteOptions& options = {});

// A folder read() opens as one dataset: an OpenFOAM case (constant/polyMesh or
// system/controlDict), or a folder holding DICOM files (the slices of one series).
bool is_dataset_folder(const std::filesystem::path& folder);
bool is_dicom_folder(const std::filesystem::path& folder);

// Formats by extension, for --help and error messages.
std::vector<std::string> readable_extensions();
std::vector<std::string> writable_extensions();

}  // namespace volsig::io

// SPDX-License-Identifier: MIT
// NIfTI-1 and NIfTI-2 (.nii, .nii.gz) through vtkNIFTIImageReader. The header is read
// here first (docs/FORMATS.md, "NIfTI"): the reader allocates what dim[] claims before
// it reads a byte of data, so the sizes are checked against the file and the memory
// limit, and the types volsig cannot hold (complex, RGB, vectors) are refused by name.
// VTK then reads the data, reverses the slices when the orientation is left-handed
// (qfac = −1), and gives the qform and sform as matrices on its own index order; the
// grid takes one of them as its direction and origin, and the stored values are scaled
// by scl_slope and scl_inter into the file's real units.
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNIFTIImageReader.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>

#include "io/convert.hpp"
#include "io/formats.hpp"
#include "io/vtk/vtk_capture.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

// What the header says, in the units volsig checks.
struct NiftiHeader {
  int version = 1;
  std::array<std::int64_t, 8> dim{};
  int datatype = 0;
  double vox_offset = 0;
  int qform_code = 0, sform_code = 0;
  int time_units = 0;  // xyzt_units & 0x38
  double time_step = 0;  // pixdim[4]
};

// The first `want` bytes of the (possibly gzip-compressed) file, and the total size of
// its uncompressed contents (inflated once, streamed, for a compressed file).
std::string read_head(const std::string& file, std::size_t want, std::uint64_t& total) {
  gzFile gz = gzopen(file.c_str(), "rb");
  if (gz == nullptr) throw Error(file, "", "cannot open");
  std::string head(want, '\0');
  const int got = gzread(gz, head.data(), static_cast<unsigned>(want));
  if (got < 0) {
    gzclose(gz);
    throw Error(file, "", "the gzip data is corrupt");
  }
  head.resize(static_cast<std::size_t>(got));
  total = static_cast<std::uint64_t>(got);
  std::vector<char> buffer(1 << 16);
  for (;;) {
    const int n = gzread(gz, buffer.data(), static_cast<unsigned>(buffer.size()));
    if (n < 0) {
      int code = 0;
      const char* msg = gzerror(gz, &code);
      const std::string text = msg != nullptr ? msg : "corrupt";
      gzclose(gz);
      throw Error(file, "", "the gzip data is truncated or corrupt (" + text + ")");
    }
    if (n == 0) break;
    total += static_cast<std::uint64_t>(n);
  }
  gzclose(gz);
  return head;
}

template <typename T>
T field_at(const std::string& h, std::size_t offset, bool swap) {
  T v;
  std::memcpy(&v, h.data() + offset, sizeof(T));
  if (swap) {
    auto* b = reinterpret_cast<unsigned char*>(&v);
    std::reverse(b, b + sizeof(T));
  }
  return v;
}

NiftiHeader parse_header(const std::string& file, const std::string& h) {
  if (h.size() < 348) throw Error(file, "sizeof_hdr", "the file is shorter than a NIfTI header");
  NiftiHeader out;
  const auto size_le = field_at<std::int32_t>(h, 0, false);
  const auto size_be = field_at<std::int32_t>(h, 0, true);
  bool swap = false;
  if (size_le == 348 || size_le == 540) {
    out.version = size_le == 348 ? 1 : 2;
  } else if (size_be == 348 || size_be == 540) {
    swap = true;
    out.version = size_be == 348 ? 1 : 2;
  } else {
    throw Error(file, "sizeof_hdr", "expected 348 (NIfTI-1) or 540 (NIfTI-2)");
  }
  if (out.version == 1) {
    const std::string magic = h.substr(344, 3);
    if (magic == "ni1")
      throw Error(file, "magic",
                  "a two-file NIfTI header (.hdr + .img); expected a single-file .nii");
    if (magic != "n+1") throw Error(file, "magic", "expected \"n+1\"");
    for (int i = 0; i < 8; ++i) out.dim[i] = field_at<std::int16_t>(h, 40 + 2 * i, swap);
    out.datatype = field_at<std::int16_t>(h, 70, swap);
    out.time_step = field_at<float>(h, 76 + 4 * 4, swap);
    out.vox_offset = field_at<float>(h, 108, swap);
    out.qform_code = field_at<std::int16_t>(h, 252, swap);
    out.sform_code = field_at<std::int16_t>(h, 254, swap);
    out.time_units = static_cast<unsigned char>(h[123]) & 0x38;
  } else {
    if (h.size() < 540) throw Error(file, "sizeof_hdr", "the file is shorter than a NIfTI-2 header");
    if (h.substr(4, 3) != "n+2") throw Error(file, "magic", "expected \"n+2\"");
    out.datatype = field_at<std::int16_t>(h, 12, swap);
    for (int i = 0; i < 8; ++i) out.dim[i] = field_at<std::int64_t>(h, 16 + 8 * i, swap);
    out.time_step = field_at<double>(h, 104 + 8 * 4, swap);
    out.vox_offset = static_cast<double>(field_at<std::int64_t>(h, 168, swap));
    out.qform_code = field_at<std::int32_t>(h, 344, swap);
    out.sform_code = field_at<std::int32_t>(h, 348, swap);
    out.time_units = field_at<std::int32_t>(h, 500, swap) & 0x38;
  }
  return out;
}

// Bytes per value of a NIfTI datatype volsig reads; 0 for the others.
std::uint64_t datatype_size(int datatype) {
  switch (datatype) {
    case 2: case 256: return 1;                   // uint8, int8
    case 4: case 512: return 2;                   // int16, uint16
    case 8: case 16: case 768: return 4;          // int32, float32, uint32
    case 64: case 1024: case 1280: return 8;      // float64, int64, uint64
    default: return 0;
  }
}

std::string datatype_name(int datatype) {
  switch (datatype) {
    case 32: return "complex64";
    case 128: return "RGB24";
    case 511: return "float128";
    case 1536: return "float128";
    case 1792: return "complex128";
    case 2048: return "complex256";
    case 2304: return "RGBA32";
    default: return "code " + std::to_string(datatype);
  }
}

// Checks the header against what volsig holds and the file holds; returns the number of
// time points.
std::int64_t check_header(const std::string& file, const NiftiHeader& h, std::uint64_t contents,
                          const ReadOptions& options) {
  if (h.dim[0] < 1 || h.dim[0] > 7)
    throw Error(file, "dim", "dim[0] = " + std::to_string(h.dim[0]) + ", expected 1 to 7");
  std::array<std::int64_t, 7> n{1, 1, 1, 1, 1, 1, 1};
  for (int i = 1; i <= h.dim[0]; ++i) {
    if (h.dim[i] < 1)
      throw Error(file, "dim", "dim[" + std::to_string(i) + "] = " + std::to_string(h.dim[i]) +
                                   ", expected at least 1");
    n[i - 1] = h.dim[i];
  }
  if (n[4] * n[5] * n[6] != 1)
    throw Error(file, "dim",
                "dims 5 to 7 are " + std::to_string(n[4]) + " × " + std::to_string(n[5]) +
                    " × " + std::to_string(n[6]) +
                    ": a vector or multi-valued image; volsig reads scalars (3D, or 4D as a time series)");
  const std::uint64_t esize = datatype_size(h.datatype);
  if (esize == 0)
    throw Error(file, "datatype",
                datatype_name(h.datatype) + " is not a scalar type volsig reads (expected an "
                                            "integer or a float32/float64)");
  const std::uint64_t samples = checked_product(n[0], n[1], n[2], options.max_samples, file, "dim");
  if (static_cast<std::uint64_t>(n[3]) > options.max_samples / samples)
    throw Error(file, "dim",
                std::to_string(n[3]) + " time points of " + std::to_string(samples) +
                    " voxels exceed the limit of " + std::to_string(options.max_samples) +
                    " values");
  if (!(h.vox_offset >= 0) || h.vox_offset > static_cast<double>(contents))
    throw Error(file, "vox_offset", "points past the end of the file");
  const std::uint64_t want = samples * static_cast<std::uint64_t>(n[3]) * esize;
  const auto offset = static_cast<std::uint64_t>(h.vox_offset);
  if (contents - offset < want)
    throw Error(file, "dim",
                "the header claims " + std::to_string(want) + " bytes of data, the file holds " +
                    std::to_string(contents - offset));
  return n[3];
}

// The 3×4 world matrix of VTK's index·spacing coordinates, or null.
vtkMatrix4x4* choose_orientation(vtkNIFTIImageReader* reader, const NiftiHeader& h) {
  // The sform first (what nibabel and most analysis packages report as the affine),
  // when it is set and is a rotation: volsig's grids hold orthonormal directions.
  vtkMatrix4x4* s = h.sform_code > 0 ? reader->GetSFormMatrix() : nullptr;
  if (s != nullptr) {
    bool orthonormal = true;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        double dot = 0;
        for (int r = 0; r < 3; ++r) dot += s->GetElement(r, a) * s->GetElement(r, b);
        orthonormal = orthonormal && std::abs(dot - (a == b ? 1.0 : 0.0)) < 1e-4;
      }
    if (orthonormal) return s;
  }
  return h.qform_code > 0 ? reader->GetQFormMatrix() : nullptr;
}

double seconds_per_unit(int time_units) {
  switch (time_units) {
    case 16: return 1e-3;  // NIFTI_UNITS_MSEC
    case 24: return 1e-6;  // NIFTI_UNITS_USEC
    default: return 1.0;   // seconds, or unknown: the file's own number
  }
}

}  // namespace

Dataset read_nifti(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  require_nonempty_file(file);
  std::uint64_t contents = 0;
  const NiftiHeader h = parse_header(file, read_head(file, 540, contents));
  const std::int64_t time_points = check_header(file, h, contents, options);

  VtkCapture capture(file, "");
  auto reader = vtkSmartPointer<vtkNIFTIImageReader>::New();
  capture.watch(reader);
  reader->SetFileName(file.c_str());
  reader->TimeAsVectorOn();  // every time point as one component: split into steps below
  reader->Update();
  capture.check(reader, "VTK could not read the NIfTI file");
  vtkImageData* image = reader->GetOutput();
  vtkDataArray* array = image != nullptr ? image->GetPointData()->GetScalars() : nullptr;
  if (array == nullptr || array->GetNumberOfComponents() != time_points)
    capture.fail("VTK read another number of time points than the header states");

  Dataset data;
  GridGeometry g = grid_from_image(image);
  checked_product(g.dims[0], g.dims[1], g.dims[2], options.max_samples, file, "dim");
  if (vtkMatrix4x4* m = choose_orientation(reader, h)) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) g.direction[static_cast<std::size_t>(3 * r + c)] = m->GetElement(r, c);
      g.origin[static_cast<std::size_t>(r)] = m->GetElement(r, 3);
    }
    orthonormalise(g.direction);  // the header's floats, to 1e-7
  }
  data.geometry = g;

  // scl_slope = 0 means "no scaling" (NIfTI-1 standard); VTK reports it as slope 1.
  const double slope = reader->GetRescaleSlope(), inter = reader->GetRescaleIntercept();
  const bool scaled = slope != 0 && (slope != 1 || inter != 0);
  const double step_seconds = h.time_step > 0 ? h.time_step * seconds_per_unit(h.time_units) : 1.0;
  const std::string name = array->GetName() != nullptr && *array->GetName() ? array->GetName()
                                                                            : "NIFTI";
  for (std::int64_t t = 0; t < time_points; ++t) {
    vtkSmartPointer<vtkDataArray> one;
    one.TakeReference(array->NewInstance());
    one->SetNumberOfComponents(1);
    one->SetNumberOfTuples(array->GetNumberOfTuples());
    one->CopyComponent(0, array, static_cast<int>(t));
    one->SetName(name.c_str());
    ScalarField f = field_from_array(one, file);
    if (scaled) {
      for (float& v : f.values.own()) v = static_cast<float>(v * slope + inter);
      f.stats = compute_stats(f.values);
    }
    f.time = time_points > 1 ? static_cast<double>(t) * step_seconds : 0.0;
    data.steps.push_back(std::move(f));
  }
  return data;
}

}  // namespace volsig::io::detail

// SPDX-License-Identifier: MIT
// DICOM image series through GDCM (docs/FORMATS.md, "DICOM"). GDCM scans the files' tags
// (series, position, orientation, sizes) without reading their pixels, so a folder that
// mixes series, or slices that do not stack evenly, is refused before anything large is
// allocated. Slices are ordered by their ImagePositionPatient along the slice normal
// (never by file name or InstanceNumber), the slice spacing is taken from those
// positions, and each slice's stored values become real units (Hounsfield units for CT)
// through its RescaleSlope and RescaleIntercept. GDCM decodes every transfer syntax it
// knows (JPEG, JPEG-LS, JPEG 2000, RLE) into plain pixels.
#include <gdcmDirectory.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmScanner.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/convert.hpp"
#include "io/formats.hpp"
#include "io/isolated.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

const gdcm::Tag kSeries(0x0020, 0x000e);       // SeriesInstanceUID
const gdcm::Tag kPosition(0x0020, 0x0032);     // ImagePositionPatient
const gdcm::Tag kOrientation(0x0020, 0x0037);  // ImageOrientationPatient
const gdcm::Tag kRows(0x0028, 0x0010);
const gdcm::Tag kColumns(0x0028, 0x0011);
const gdcm::Tag kPixelSpacing(0x0028, 0x0030);
const gdcm::Tag kFrames(0x0028, 0x0008);       // NumberOfFrames

std::vector<double> numbers(const char* text) {
  std::vector<double> out;
  if (text == nullptr) return out;
  std::string s(text);
  std::replace(s.begin(), s.end(), '\\', ' ');
  std::istringstream in(s);
  double v;
  while (in >> v) out.push_back(v);
  return out;
}

struct Slice {
  std::string file;
  double along = 0;  // position along the slice normal
};

std::string name_of(const std::string& what, const std::vector<std::string>& files) {
  return files.size() == 1 ? files.front() : what;
}

std::optional<ScalarType> scalar_type_of(const gdcm::PixelFormat& pf) {
  switch (pf.GetScalarType()) {
    case gdcm::PixelFormat::UINT8: return ScalarType::u8;
    case gdcm::PixelFormat::INT8: return ScalarType::i8;
    case gdcm::PixelFormat::UINT12:
    case gdcm::PixelFormat::UINT16: return ScalarType::u16;
    case gdcm::PixelFormat::INT12:
    case gdcm::PixelFormat::INT16: return ScalarType::i16;
    case gdcm::PixelFormat::UINT32: return ScalarType::u32;
    case gdcm::PixelFormat::INT32: return ScalarType::i32;
    case gdcm::PixelFormat::FLOAT32: return ScalarType::f32;
    case gdcm::PixelFormat::FLOAT64: return ScalarType::f64;
    default: return std::nullopt;
  }
}

// GDCM reports trouble on its own streams; volsig reports it as one Error instead.
struct QuietGdcm {
  QuietGdcm() {
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
    gdcm::Trace::DebugOff();
  }
};

}  // namespace

bool is_dicom_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char head[132] = {};
  in.read(head, sizeof head);
  return in.gcount() == 132 && std::string(head + 128, 4) == "DICM";
}

std::vector<fs::path> dicom_files_in(const fs::path& folder) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.is_regular_file(ec) && is_dicom_file(entry.path())) out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

Dataset read_dicom(const std::vector<fs::path>& paths, const std::string& what,
                   const ReadOptions& options) {
  static const QuietGdcm quiet;
  std::vector<std::string> files;
  for (const auto& p : paths) files.push_back(p.string());
  if (files.empty()) throw Error(what, "", "no DICOM files");
  const std::string label = name_of(what, files);

  // Debian's GDCM is built with its assertions on: a truncated or damaged file aborts the
  // process inside it. Everything below is done once in a child process first.
  std::uint64_t bytes = 0;
  for (const auto& f : files) {
    std::error_code ec;
    const auto size = fs::file_size(f, ec);
    if (!ec) bytes += size;
  }
  dry_run_isolated(
      label, "", bytes, options.max_memory,
      [&](const Progress& progress) {
        for (std::size_t i = 0; i < files.size(); ++i) {
          progress(static_cast<int>(i));
          gdcm::Scanner dry;  // one file at a time, so a crash names its file
          dry.AddTag(kSeries);
          dry.Scan({files[i]});
          gdcm::ImageReader r;
          r.SetFileName(files[i].c_str());
          if (!r.Read()) continue;
          const gdcm::Image& image = r.GetImage();
          const unsigned long length = image.GetBufferLength();
          if (length == 0 || length / 8 > options.max_samples) continue;  // refused below
          std::vector<char> pixels(length);
          image.GetBuffer(pixels.data());
        }
      },
      [&](int i) { return i >= 0 ? files[static_cast<std::size_t>(i)] : label; });

  gdcm::Scanner scanner;
  for (const gdcm::Tag& t : {kSeries, kPosition, kOrientation, kRows, kColumns, kPixelSpacing, kFrames})
    scanner.AddTag(t);
  if (!scanner.Scan(files)) throw Error(label, "", "GDCM could not scan the DICOM files");

  std::map<std::string, std::vector<std::string>> series;
  for (const std::string& f : files) {
    if (!scanner.IsKey(f.c_str())) throw Error(f, "", "not a DICOM file GDCM can read");
    const char* uid = scanner.GetValue(f.c_str(), kSeries);
    series[uid != nullptr ? uid : ""].push_back(f);
  }
  if (series.size() > 1) {
    std::string list;
    for (const auto& [uid, members] : series)
      list += (list.empty() ? "" : ", ") + (uid.empty() ? std::string("(none)") : uid) + " (" +
              std::to_string(members.size()) + " files)";
    throw Error(label, "SeriesInstanceUID",
                "the files hold " + std::to_string(series.size()) +
                    " series: " + list + "; give the files of one series");
  }

  // Every slice must share the first one's size and orientation.
  const std::string& first = files.front();
  const auto rows = numbers(scanner.GetValue(first.c_str(), kRows));
  const auto cols = numbers(scanner.GetValue(first.c_str(), kColumns));
  const auto iop = numbers(scanner.GetValue(first.c_str(), kOrientation));
  if (rows.size() != 1 || cols.size() != 1 || rows[0] < 1 || cols[0] < 1)
    throw Error(first, "Rows", "missing or not a positive size");
  const auto frames = numbers(scanner.GetValue(first.c_str(), kFrames));
  if (!frames.empty() && frames[0] > 1)
    throw Error(first, "NumberOfFrames",
                std::to_string(static_cast<long long>(frames[0])) +
                    " frames in one file (an enhanced multi-frame image); volsig reads series "
                    "of single-frame slices");
  Vec3 row_dir{1, 0, 0}, col_dir{0, 1, 0};
  if (files.size() > 1 || !iop.empty()) {
    if (iop.size() != 6)
      throw Error(first, "ImageOrientationPatient", "missing: expected 6 direction cosines");
    row_dir = {iop[0], iop[1], iop[2]};
    col_dir = {iop[3], iop[4], iop[5]};
  }
  auto normalise = [&](Vec3& v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(n > 0.5)) throw Error(first, "ImageOrientationPatient", "not unit direction cosines");
    for (double& c : v) c /= n;
  };
  normalise(row_dir);
  normalise(col_dir);
  const double cosine = row_dir[0] * col_dir[0] + row_dir[1] * col_dir[1] + row_dir[2] * col_dir[2];
  if (std::abs(cosine) > 1e-3)
    throw Error(first, "ImageOrientationPatient",
                "the row and column directions are not perpendicular (cosine " + format_number(cosine) + ")");
  Vec3 normal{row_dir[1] * col_dir[2] - row_dir[2] * col_dir[1],
              row_dir[2] * col_dir[0] - row_dir[0] * col_dir[2],
              row_dir[0] * col_dir[1] - row_dir[1] * col_dir[0]};
  normalise(normal);

  std::vector<Slice> slices;
  Vec3 origin{0, 0, 0};
  for (const std::string& f : files) {
    if (numbers(scanner.GetValue(f.c_str(), kRows)) != rows ||
        numbers(scanner.GetValue(f.c_str(), kColumns)) != cols)
      throw Error(f, "Rows", "the slice's size differs from " + first + "'s");
    const auto o = numbers(scanner.GetValue(f.c_str(), kOrientation));
    if (files.size() > 1) {
      if (o.size() != 6) throw Error(f, "ImageOrientationPatient", "missing");
      for (int i = 0; i < 6; ++i)
        if (std::abs(o[static_cast<std::size_t>(i)] - iop[static_cast<std::size_t>(i)]) > 1e-4)
          throw Error(f, "ImageOrientationPatient",
                      "the slice is not parallel to " + first + " (a localizer, or another series)");
    }
    const auto p = numbers(scanner.GetValue(f.c_str(), kPosition));
    if (p.size() != 3 && files.size() > 1)
      throw Error(f, "ImagePositionPatient", "missing: cannot place the slice in the stack");
    Slice s{f, 0};
    if (p.size() == 3) s.along = p[0] * normal[0] + p[1] * normal[1] + p[2] * normal[2];
    slices.push_back(s);
  }
  std::sort(slices.begin(), slices.end(),
            [](const Slice& a, const Slice& b) { return a.along < b.along; });
  double spacing_z = 1.0;
  if (slices.size() > 1) {
    std::vector<double> gaps;
    for (std::size_t k = 1; k < slices.size(); ++k) gaps.push_back(slices[k].along - slices[k - 1].along);
    std::vector<double> sorted = gaps;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2];
    for (std::size_t k = 0; k < gaps.size(); ++k) {
      if (gaps[k] < 1e-6 * std::max(1.0, std::abs(median)))
        throw Error(slices[k + 1].file, "ImagePositionPatient",
                    "the same position as " + slices[k].file + " (a duplicate slice, or two series)");
      if (std::abs(gaps[k] - median) > 1e-2 * median)
        throw Error(label, "ImagePositionPatient",
                    "uneven slices: " + slices[k].file + " and " + slices[k + 1].file + " are " +
                        format_number(gaps[k]) + " apart, the others " + format_number(median) +
                        (gaps[k] > 1.5 * median ? " (a missing slice?)" : ""));
    }
    spacing_z = (slices.back().along - slices.front().along) / static_cast<double>(gaps.size());
  }
  if (const auto p = numbers(scanner.GetValue(slices.front().file.c_str(), kPosition)); p.size() == 3)
    origin = {p[0], p[1], p[2]};

  const auto nx = static_cast<std::int64_t>(cols[0]), ny = static_cast<std::int64_t>(rows[0]);
  const auto nz = static_cast<std::int64_t>(slices.size());
  const std::uint64_t samples = checked_product(nx, ny, nz, options.max_samples, label, "Rows");

  GridGeometry g;
  g.dims = {nx, ny, nz};
  g.origin = origin;
  // PixelSpacing is (between rows, between columns): y first.
  const auto ps = numbers(scanner.GetValue(first.c_str(), kPixelSpacing));
  if (ps.size() == 2 && ps[0] > 0 && ps[1] > 0) g.spacing = {ps[1], ps[0], spacing_z};
  else g.spacing = {1, 1, spacing_z};
  for (int r = 0; r < 3; ++r) {
    g.direction[static_cast<std::size_t>(3 * r + 0)] = row_dir[static_cast<std::size_t>(r)];
    g.direction[static_cast<std::size_t>(3 * r + 1)] = col_dir[static_cast<std::size_t>(r)];
    g.direction[static_cast<std::size_t>(3 * r + 2)] = normal[static_cast<std::size_t>(r)];
  }
  orthonormalise(g.direction);  // cosines stored to a few decimals

  ScalarField field;
  field.name = "DICOM";
  std::vector<float>& values = field.values.own();
  values.resize(static_cast<std::size_t>(samples));
  ScalarStats stored;
  std::vector<char> buffer;
  const std::size_t per_slice = static_cast<std::size_t>(nx * ny);
  for (std::size_t k = 0; k < slices.size(); ++k) {
    const std::string& f = slices[k].file;
    gdcm::ImageReader reader;
    reader.SetFileName(f.c_str());
    try {
      if (!reader.Read()) throw Error(f, "PixelData", "GDCM could not read the image");
      const gdcm::Image& image = reader.GetImage();
      const gdcm::PixelFormat& pf = image.GetPixelFormat();
      if (pf.GetSamplesPerPixel() != 1)
        throw Error(f, "SamplesPerPixel",
                    std::to_string(pf.GetSamplesPerPixel()) + " samples per pixel (colour); expected 1");
      const auto type = scalar_type_of(pf);
      if (!type) throw Error(f, "BitsAllocated", "a pixel type volsig does not read");
      if (image.GetColumns() != static_cast<unsigned>(nx) || image.GetRows() != static_cast<unsigned>(ny))
        throw Error(f, "Rows", "the image's size differs from its header's");
      const std::size_t bytes = image.GetBufferLength();
      // GDCM reads a file cut short inside its pixels without a word; the element must
      // hold every byte (uncompressed data; a compressed stream fails to decode).
      if (!image.GetTransferSyntax().IsEncapsulated()) {
        const gdcm::ByteValue* stored_bytes = image.GetDataElement().GetByteValue();
        std::error_code ec;
        const auto file_size = fs::file_size(f, ec);
        if (stored_bytes == nullptr || stored_bytes->GetLength() < bytes || ec || file_size < bytes)
          throw Error(f, "PixelData",
                      "holds " + std::to_string(stored_bytes ? static_cast<std::uint64_t>(stored_bytes->GetLength()) : std::uint64_t{0}) +
                          " bytes of pixels in a file of " + std::to_string(ec ? 0 : file_size) +
                          ", expected " + std::to_string(bytes) + " (a truncated file?)");
      }
      if (bytes != per_slice * scalar_type_size(*type))
        throw Error(f, "PixelData",
                    "holds " + std::to_string(bytes) + " bytes, expected " +
                        std::to_string(per_slice * scalar_type_size(*type)));
      buffer.resize(bytes);
      if (!image.GetBuffer(buffer.data())) throw Error(f, "PixelData", "GDCM could not decode the pixels");
      field.original_type = *type;
      float* out = values.data() + k * per_slice;
      convert_chunk(buffer.data(), *type, per_slice, false, out, stored);
      const double slope = image.GetSlope(), intercept = image.GetIntercept();
      if (slope != 1.0 || intercept != 0.0)
        for (std::size_t n = 0; n < per_slice; ++n)
          out[n] = static_cast<float>(out[n] * slope + intercept);
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      throw Error(f, "PixelData", std::string("GDCM: ") + e.what());
    }
  }
  finish_field(field, stored);

  Dataset data;
  data.geometry = g;
  data.steps.push_back(std::move(field));
  return data;
}

Dataset read_dicom_file(const fs::path& path, const ReadOptions& options) {
  return read_dicom({path}, path.string(), options);
}

}  // namespace volsig::io::detail

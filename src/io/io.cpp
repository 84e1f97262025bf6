// SPDX-License-Identifier: MIT
// Format dispatch. One table maps extensions to readers and writers; read()/write(),
// the --help lists and the error messages all come from it, so they cannot disagree.
// Files whose extension says nothing are recognised by their first bytes.
#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>

#include "io/formats.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::io {

namespace {

namespace fs = std::filesystem;
using Reader = Dataset (*)(const fs::path&, const ReadOptions&);
using Writer = void (*)(const Dataset&, const fs::path&, const WriteOptions&);

struct Format {
  std::string_view extension;  // lower case, with the dot
  Reader reader;               // never null
  Writer writer;               // null: read-only
  bool vector_arrays = false;  // the writer holds WriteOptions::vector_arrays
  bool may_be_empty = false;   // a marker file (OpenFOAM's .foam): the data is beside it
};

constexpr std::array<Format, 21> kFormats{{
    {".nrrd", detail::read_nrrd, detail::write_nrrd},
    {".nhdr", detail::read_nrrd, nullptr},
    {".vtk", detail::read_vtk_legacy, nullptr},
    {".vti", detail::read_vti, detail::write_vti, true},
    {".vtu", detail::read_vtu, detail::write_vtu, true},
    {".vts", detail::read_vts, nullptr},
    {".pvd", detail::read_pvd, nullptr},
    {".mhd", detail::read_metaimage, nullptr},
    {".mha", detail::read_metaimage, nullptr},
    {".slc", detail::read_slc, nullptr},
    {".off", detail::read_off, detail::write_off},
    {".xyz", detail::read_plot3d, nullptr},
    {".bin", detail::read_plot3d, nullptr},
    {".nii", detail::read_nifti, nullptr},
    {".nii.gz", detail::read_nifti, nullptr},
    {".foam", detail::read_openfoam, nullptr, false, true},
    {".case", detail::read_ensight, nullptr},
    {".e", detail::read_exodus, nullptr},
    {".exo", detail::read_exodus, nullptr},
    {".ex2", detail::read_exodus, nullptr},
    {".dcm", detail::read_dicom_file, nullptr},
}};

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  // The one two-part extension volsig reads: a gzip-compressed NIfTI file.
  if (ext == ".gz") {
    std::string stem = p.stem().extension().string();
    std::transform(stem.begin(), stem.end(), stem.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (stem == ".nii") return ".nii.gz";
  }
  return ext;
}

const Format* find_format(std::string_view ext) {
  for (const Format& f : kFormats)
    if (f.extension == ext) return &f;
  return nullptr;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " ") + s;
  return out;
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// The tetrahedral .off has no magic: "npoints ntets" on the first line and four numbers
// on the next is specific enough among the formats volsig reads.
bool looks_like_tet_off(std::string_view head) {
  auto line = [&](std::size_t& pos) {
    const std::size_t end = std::min(head.find('\n', pos), head.size());
    std::string_view l = head.substr(pos, end - pos);
    pos = end + 1;
    return l;
  };
  auto count_numbers = [](std::string_view l) {
    int n = 0;
    std::size_t i = 0;
    while (i < l.size()) {
      while (i < l.size() && std::isspace(static_cast<unsigned char>(l[i]))) ++i;
      if (i == l.size()) break;
      const std::size_t b = i;
      while (i < l.size() && !std::isspace(static_cast<unsigned char>(l[i]))) ++i;
      const std::string_view t = l.substr(b, i - b);
      if (t.find_first_not_of("0123456789+-.eE") != std::string_view::npos) return -1;
      ++n;
    }
    return n;
  };
  std::size_t pos = 0;
  const std::string_view first = line(pos);
  if (first.find_first_not_of("0123456789 \t\r") != std::string_view::npos) return false;
  if (count_numbers(first) != 2 || pos >= head.size()) return false;
  return count_numbers(line(pos)) == 4;
}

// Chooses a reader from the first kilobyte; null when nothing matches.
Reader sniff(const fs::path& path, const std::string& file) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(file, "", "cannot open for reading");
  std::string head(1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::string_view h = head;
  if (starts_with(h, "\xEF\xBB\xBF")) h.remove_prefix(3);  // UTF-8 byte-order mark
  const std::size_t first = h.find_first_not_of(" \t\r\n");
  const std::string_view t = first == std::string_view::npos ? "" : h.substr(first);
  if (starts_with(h, "NRRD000")) return detail::read_nrrd;
  if (h.size() >= 132 && h.substr(128, 4) == "DICM") return detail::read_dicom_file;
  if (starts_with(h, "# vtk DataFile")) return detail::read_vtk_legacy;
  if (starts_with(t, "<?xml") || starts_with(t, "<VTKFile")) {
    if (h.find("type=\"ImageData\"") != std::string_view::npos) return detail::read_vti;
    if (h.find("type=\"UnstructuredGrid\"") != std::string_view::npos) return detail::read_vtu;
    if (h.find("type=\"StructuredGrid\"") != std::string_view::npos) return detail::read_vts;
    if (h.find("type=\"Collection\"") != std::string_view::npos) return detail::read_pvd;
    throw Error(file, "", "an XML file, but not a VTK ImageData, UnstructuredGrid, "
                          "StructuredGrid or Collection (.pvd) file");
  }
  if (starts_with(h, "ObjectType") || starts_with(h, "NDims")) return detail::read_metaimage;
  // SLC's magic is a line holding only 11111 (a tet .off could start "11111 4000").
  if (starts_with(h, "11111") && h.find_first_not_of(" \t\r", 5) == h.find('\n'))
    return detail::read_slc;
  // read_off takes an optional OFF/TOFF keyword line and refuses Geomview's surface
  // OFF with a message saying so.
  if (starts_with(t, "OFF\n") || starts_with(t, "OFF\r") || starts_with(t, "TOFF"))
    return detail::read_off;
  if (looks_like_tet_off(h)) return detail::read_off;
  return nullptr;
}

}  // namespace

bool is_dicom_folder(const fs::path& folder) {
  std::error_code ec;
  int looked = 0;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end && looked < 16; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    ++looked;
    if (detail::is_dicom_file(it->path())) return true;
  }
  return false;
}

bool is_dataset_folder(const fs::path& folder) {
  std::error_code ec;
  return fs::is_directory(folder, ec) && (detail::is_openfoam_case(folder) || is_dicom_folder(folder));
}

std::vector<std::string> readable_extensions() {
  std::vector<std::string> out;
  for (const Format& f : kFormats) out.emplace_back(f.extension);
  return out;
}

std::vector<std::string> writable_extensions() {
  std::vector<std::string> out;
  for (const Format& f : kFormats)
    if (f.writer) out.emplace_back(f.extension);
  return out;
}

Dataset read(const fs::path& path, const ReadOptions& given) {
  const std::string file = path.string();
  // Every reader checks its sizes against max_samples: lower it to the memory limit once.
  ReadOptions options = given;
  options.max_samples = sample_limit(given);
  options.max_memory = memory_limit(given);  // resolved once: the reads below keep it
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw Error(file, "", "no such file");
  const Format* format = find_format(lower_extension(path));
  const bool case_folder = fs::is_directory(st) && detail::is_openfoam_case(path);
  std::vector<fs::path> dicom;
  if (fs::is_directory(st) && !case_folder) {
    dicom = detail::dicom_files_in(path);
    if (dicom.empty())
      throw Error(file, "",
                  "is a directory, expected a data file, a folder of DICOM files or an OpenFOAM "
                  "case folder");
  }
  const bool folder = case_folder || !dicom.empty();
  if (!folder && !fs::is_regular_file(st)) throw Error(file, "", "not a regular file");
  if (!folder && fs::file_size(path, ec) == 0 && !ec && !(format && format->may_be_empty))
    throw Error(file, "", "empty file");
  if (!options.q_file.empty() && !fs::is_regular_file(options.q_file, ec))
    throw Error(options.q_file.string(), "", "no such file (the PLOT3D solution given with --q)");

  try {
    Dataset data;
    if (case_folder) {
      data = detail::read_openfoam(path, options);
    } else if (!dicom.empty()) {
      data = detail::read_dicom(dicom, file, options);
    } else if (options.raw) {
      data = detail::read_raw(path, *options.raw, options);
    } else if (!options.q_file.empty()) {
      data = detail::read_plot3d(path, options);
    } else if (format != nullptr) {
      data = format->reader(path, options);
    } else if (const Reader r = sniff(path, file)) {
      data = r(path, options);
    } else {
      throw Error(file, "",
                  "unknown format: expected one of " + joined(readable_extensions()) +
                      " (or --dims/--type for a raw volume)");
    }
    data.source = file;
    data.validate();
    return data;
  } catch (const Error& e) {
    throw e.with_file(file);
  } catch (const std::bad_alloc&) {
    throw Error(file, "", "out of memory while reading");
  } catch (const std::length_error&) {
    // VTK's XML parser sizes vectors from the file's compression header unchecked.
    throw Error(file, "", "a size in the file is impossibly large (a damaged header?)");
  } catch (const std::filesystem::filesystem_error& e) {
    // File-system trouble is the input's (or the output folder's); any other exception
    // is a bug and reaches the CLI as an internal error (exit 1).
    throw Error(file, "", e.code().message());
  } catch (const std::ios_base::failure& e) {
    throw Error(file, "", e.what());
  }
}

void write(const Dataset& data, const fs::path& path, const WriteOptions& options) {
  const std::string file = path.string();
  const std::string ext = lower_extension(path);
  const Format* f = find_format(ext);
  if (!f || !f->writer)
    throw Error(file, "",
                "cannot write " + (ext.empty() ? std::string("a file without extension")
                                               : "\"" + ext + "\"") +
                    ": writable formats are " + joined(writable_extensions()));
  if (options.step >= data.steps.size())
    throw Error(file, "step",
                "time step " + std::to_string(options.step) + " does not exist (the data has " +
                    std::to_string(data.steps.size()) + ")");
  if (!f->vector_arrays && !options.vector_arrays.empty()) {
    const VectorField& v = options.vector_arrays.front();
    throw Error(file, v.name.empty() ? "vector array" : v.name,
                "a " + std::to_string(v.components) + "-component array cannot be written to " + ext +
                    ", which holds one scalar per sample: write .vti or .vtu");
  }
  std::error_code ec;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec))
    throw Error(file, "", "the folder " + dir.string() + " does not exist");
  try {
    f->writer(data, path, options);
  } catch (const Error& e) {
    throw e.with_file(file);
  } catch (const std::bad_alloc&) {
    throw Error(file, "", "out of memory while writing");
  } catch (const std::filesystem::filesystem_error& e) {
    // File-system trouble is the input's (or the output folder's); any other exception
    // is a bug and reaches the CLI as an internal error (exit 1).
    throw Error(file, "", e.code().message());
  } catch (const std::ios_base::failure& e) {
    throw Error(file, "", e.what());
  }
}

}  // namespace volsig::io

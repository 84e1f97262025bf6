// SPDX-License-Identifier: MIT
// NRRD through Teem's nrrd library: .nrrd (attached header) and .nhdr (detached data,
// including "data file: quarter.%d 1 93 1" lists), raw/gzip (and whatever else the
// installed Teem decodes), every scalar type, both endians (Teem swaps to host order).
//
// Teem parses the header first, with nio->skipData (no data allocation), so that an
// absurd header never reaches an allocator: the sizes are checked against
// options.max_samples. Raw and gzip data in one file (what volsig, ITK and 3D Slicer
// write) are then streamed by volsig into the float array (io/block_reader.hpp); other
// encodings are loaded by Teem, whose native array is freed right after conversion to
// float (METHODS.md §1), so at most native + float exist at once.
// Teem reports errors through biff; the text is captured into the volsig::Error and
// never printed.
#include <teem/nrrd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

// GCC says __SANITIZE_ADDRESS__, clang (the fuzz build) __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VOLSIG_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define VOLSIG_ASAN 1
#endif
#if defined(VOLSIG_ASAN) && __has_include(<sanitizer/lsan_interface.h>)
#include <sanitizer/lsan_interface.h>
#define VOLSIG_LSAN 1
#endif

#include "io/block_reader.hpp"
#include "io/convert.hpp"
#include "io/formats.hpp"
#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

// Teem keeps process-wide state (biff's message stacks, nrrdStateVerboseIO), so calls
// into it are serialised; the float conversion is cheap next to the file I/O.
std::mutex g_teem_mutex;

// Teem 1.12 leaks on some of its error paths: its gzip decoder does not close its zlib
// state (_nrrdGzOpen's buffers, ~24-56 KB per corrupt stream; one reason volsig reads
// gzip data itself, own_data below), and its header parser keeps a few hundred bytes
// (an airArray and a string) when it refuses a field out of order ("centers" before
// "dimension", found by fuzzing). Neither can be freed from here, so under LeakSanitizer
// the allocations made inside nrrdLoad are not leak-checked; everything volsig allocates
// still is.
int load(Nrrd* n, const std::string& file, NrrdIoState* nio) {
#ifdef VOLSIG_LSAN
  __lsan_disable();
#endif
  const int rc = nrrdLoad(n, file.c_str(), nio);
#ifdef VOLSIG_LSAN
  __lsan_enable();
#endif
  return rc;
}

struct NrrdNuker {
  void operator()(Nrrd* n) const { nrrdNuke(n); }
};
struct NrrdNixer {  // for a nrrd wrapped around memory volsig owns
  void operator()(Nrrd* n) const { nrrdNix(n); }
};
struct IoNixer {
  void operator()(NrrdIoState* s) const { nrrdIoStateNix(s); }
};
using NrrdPtr = std::unique_ptr<Nrrd, NrrdNuker>;
using IoPtr = std::unique_ptr<NrrdIoState, IoNixer>;

// Takes biff's accumulated NRRD messages (and frees them). Teem's text is a stack of
// "[nrrd] function: message" lines, outermost first; the deepest informative line says
// what was wrong, and the parser function's name says which header field.
struct BiffText {
  std::string field, message;
};
BiffText take_biff() {
  char* raw = biffGetDone(NRRD);
  std::string text = raw ? raw : "";
  std::free(raw);
  BiffText out;
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  for (const std::string& line : lines) {
    for (const char* prefix : {"_nrrdReadNrrdParse_", "_nrrdFieldCheck_"}) {
      const std::size_t at = line.find(prefix);
      if (at == std::string::npos || !out.field.empty()) continue;
      std::size_t b = at + std::char_traits<char>::length(prefix), e = b;
      while (e < line.size() && line[e] != ':' && line[e] != ' ') ++e;
      out.field = line.substr(b, e - b);
      for (char& c : out.field)
        if (c == '_') c = ' ';
    }
  }
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    std::string msg = *it;
    if (const std::size_t close = msg.rfind("] "); close != std::string::npos)
      msg = msg.substr(close + 2);
    if (const std::size_t colon = msg.find(": "); colon != std::string::npos &&
                                                  msg.find(' ') > colon)
      msg = msg.substr(colon + 2);  // drop "function: "
    if (msg.empty() || msg == "trouble") continue;
    out.message = msg;
    break;
  }
  if (out.message.empty()) out.message = "Teem could not read it";
  for (char& c : out.message)  // Teem echoes header text, which may hold any byte
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  // Checks made after parsing (e.g. "type (float) and encoding (raw) require endian
  // info") name their field only in the text.
  for (const char* key : {"endian", "encoding", "dimension", "sizes", "type"})
    if (out.field.empty() && out.message.find(key) != std::string::npos) out.field = key;
  if (out.field.empty()) {
    const bool data = text.find("_nrrdEncoding") != std::string::npos ||
                      out.message.find("data") != std::string::npos;
    out.field = data ? "data" : "header";
  }
  return out;
}

[[noreturn]] void throw_biff(const std::string& file, const std::string& what) {
  const BiffText b = take_biff();
  throw Error(file, b.field, what + ": " + b.message);
}

std::optional<ScalarType> to_scalar_type(int nrrd_type) {
  switch (nrrd_type) {
    case nrrdTypeChar: return ScalarType::i8;
    case nrrdTypeUChar: return ScalarType::u8;
    case nrrdTypeShort: return ScalarType::i16;
    case nrrdTypeUShort: return ScalarType::u16;
    case nrrdTypeInt: return ScalarType::i32;
    case nrrdTypeUInt: return ScalarType::u32;
    case nrrdTypeLLong: return ScalarType::i64;
    case nrrdTypeULLong: return ScalarType::u64;
    case nrrdTypeFloat: return ScalarType::f32;
    case nrrdTypeDouble: return ScalarType::f64;
    default: return std::nullopt;
  }
}

// Header checks that need no data: dimension, axis kinds, type, sizes (before Teem
// allocates anything), returning the scalar type.
ScalarType check_header(const Nrrd* n, const std::string& file, const ReadOptions& options) {
  if (n->dim != 3)
    throw Error(file, "dimension",
                "expected a 3-D scalar volume, got dimension " + std::to_string(n->dim));
  for (unsigned a = 0; a < 3; ++a) {
    const int kind = n->axis[a].kind;
    if (kind != nrrdKindUnknown && !nrrdKindIsDomain(kind))
      throw Error(file, "kinds",
                  "expected a 3-D scalar volume, axis " + std::to_string(a) + " has kind \"" +
                      airEnumStr(nrrdKind, kind) + "\" (a vector/tensor axis)");
  }
  const auto type = to_scalar_type(n->type);
  if (!type)
    throw Error(file, "type",
                std::string("unsupported scalar type \"") + airEnumStr(nrrdType, n->type) + "\"");
  for (unsigned a = 0; a < 3; ++a)
    if (n->axis[a].size > static_cast<std::size_t>(INT64_MAX))
      throw Error(file, "sizes", "size on axis " + std::to_string(a) + " is absurd");
  checked_product(static_cast<std::int64_t>(n->axis[0].size),
                  static_cast<std::int64_t>(n->axis[1].size),
                  static_cast<std::int64_t>(n->axis[2].size), options.max_samples, file, "sizes");
  return *type;
}

// Spacing/direction/origin, per axis as NRRD defines it: an axis with a "space
// directions" vector gets spacing = its norm and direction = the normalised vector; an
// axis without one (spaceDim 0, or "none") uses "spacings" (absent = 1) along its own
// coordinate axis. quarter.nhdr has "space:" but only "spacings".
GridGeometry header_geometry(const Nrrd* n, const std::string& file) {
  GridGeometry g;
  for (int a = 0; a < 3; ++a) g.dims[a] = static_cast<std::int64_t>(n->axis[a].size);
  if (n->spaceDim != 0 && n->spaceDim != 3)
    throw Error(file, "space dimension", "expected a 3-D space, got " + std::to_string(n->spaceDim));
  for (int a = 0; a < 3; ++a) {
    const double* d = n->axis[a].spaceDirection;
    if (n->spaceDim == 3 && !(std::isnan(d[0]) && std::isnan(d[1]) && std::isnan(d[2]))) {
      const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (!(std::isfinite(norm) && norm > 0))
        throw Error(file, "space directions",
                    "axis " + std::to_string(a) + " has a zero or non-finite direction vector");
      g.spacing[a] = norm;
      for (int r = 0; r < 3; ++r) g.direction[3 * r + a] = d[r] / norm;
      continue;
    }
    const double s = n->axis[a].spacing;
    if (std::isnan(s)) continue;  // not given: unit spacing
    if (!(std::isfinite(s) && s > 0))
      throw Error(file, "spacings",
                  "expected a positive spacing on every axis, got " + format_number(s) +
                      " on axis " + std::to_string(a));
    g.spacing[a] = s;
  }
  for (int r = 0; r < 3; ++r) {
    const double o = n->spaceDim == 3 ? n->spaceOrigin[r] : n->axis[r].min;  // "axis mins"
    if (std::isnan(o)) continue;
    if (!std::isfinite(o))
      throw Error(file, n->spaceDim == 3 ? "space origin" : "axis mins", "expected finite values");
    g.origin[r] = o;
  }
  return g;
}

void check_magic(const fs::path& path, const std::string& file) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(file, "", "no such file");
  if (!fs::is_regular_file(path, ec)) throw Error(file, "", "not a regular file");
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 7);
  if (in.gcount() == 0) throw Error(file, "magic", "empty file, expected a NRRD header");
  if (std::string(magic, static_cast<std::size_t>(in.gcount())) != "NRRD000")
    throw Error(file, "magic", "not a NRRD file: expected it to start with \"NRRD000\"");
}

// Where the data of a parsed header lie, when volsig reads them itself: raw or gzip, in
// the header's own file (after its blank line) or in one detached file, after "line
// skip" lines and "byte skip" bytes (-1 for raw: the data end the file). Teem's gzip
// decoder leaks its zlib state on a corrupt stream, and its readers copy the whole
// native array before volsig converts it; the rest (ASCII, hex, bzip2, file lists,
// per-file skips) stays Teem's.
struct DataAt {
  fs::path file;
  std::uint64_t offset = 0;
  BlockEncoding encoding = BlockEncoding::raw;
};

std::optional<DataAt> own_data(const fs::path& header_path, const NrrdIoState* nio, std::uint64_t bytes) {
  DataAt at;
  if (nio->encoding == nrrdEncodingRaw) at.encoding = BlockEncoding::raw;
  else if (nio->encoding == nrrdEncodingGzip) at.encoding = BlockEncoding::gzip;
  else return std::nullopt;
  if (nio->dataFSkip != nullptr || nio->dataFNFormat != nullptr) return std::nullopt;
  const unsigned files = nio->dataFNArr != nullptr ? nio->dataFNArr->len : 0;
  if (files > 1) return std::nullopt;
  if (at.encoding == BlockEncoding::gzip && nio->byteSkip != 0) return std::nullopt;  // skips inflated bytes
  std::uint64_t start = 0;
  if (files == 0) {
    // Attached: the data begin after the line that ends the header (an empty one).
    at.file = header_path;
    std::ifstream in(header_path, std::ios::binary);
    std::string line;
    bool ended = false;
    while (std::getline(in, line)) {
      if (line.empty() || line == "\r") {
        ended = true;
        break;
      }
    }
    if (!ended) return std::nullopt;
    start = static_cast<std::uint64_t>(in.tellg());
  } else {
    const std::string name = nio->dataFN[0] != nullptr ? nio->dataFN[0] : "";
    if (name.empty() || name == "-") return std::nullopt;
    const fs::path p(name);
    at.file = p.is_absolute() ? p : header_path.parent_path() / p;
  }
  std::error_code ec;
  const std::uint64_t size = fs::file_size(at.file, ec);
  if (ec) return std::nullopt;  // Teem reports it
  // "line skip": whole lines of the data file before the data.
  if (nio->lineSkip > 0) {
    std::ifstream in(at.file, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(start));
    for (unsigned i = 0; i < nio->lineSkip; ++i)
      if (!in.ignore(std::numeric_limits<std::streamsize>::max(), '\n'))
        throw Error(at.file.string(), "line skip", "the file has fewer than " + std::to_string(nio->lineSkip) + " lines to skip");
    start = in.tellg() < 0 ? size : static_cast<std::uint64_t>(in.tellg());
  }
  if (nio->byteSkip == -1) {
    if (at.encoding != BlockEncoding::raw) return std::nullopt;
    if (size < bytes)
      throw Error(at.file.string(), "data",
                  "the file holds " + std::to_string(size) + " bytes, expected at least " + std::to_string(bytes));
    at.offset = size - bytes;
  } else if (nio->byteSkip < 0) {
    return std::nullopt;  // Teem refuses it
  } else {
    at.offset = start + static_cast<std::uint64_t>(nio->byteSkip);
  }
  if (at.encoding == BlockEncoding::raw && (at.offset > size || size - at.offset < bytes))
    throw Error(at.file.string(), "data",
                "the file holds " + std::to_string(at.offset > size ? 0 : size - at.offset) +
                    " bytes of data, expected " + std::to_string(bytes));
  return at;
}

}  // namespace

std::optional<GridLayout> nrrd_layout(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  check_magic(path, file);
  const std::lock_guard<std::mutex> lock(g_teem_mutex);
  nrrdStateVerboseIO = 0;
  NrrdPtr header(nrrdNew());
  IoPtr nio(nrrdIoStateNew());
  nio->skipData = AIR_TRUE;
  if (load(header.get(), file, nio.get()) != 0) throw_biff(file, "cannot read the NRRD header");
  const ScalarType type = check_header(header.get(), file, options);
  const GridGeometry g = header_geometry(header.get(), file);
  const auto at = own_data(path, nio.get(), g.node_count() * scalar_type_size(type));
  if (!at || at->encoding != BlockEncoding::raw) return std::nullopt;
  GridLayout out;
  out.geometry = g;
  out.field = (header->content && *header->content) ? header->content : "scalars";
  out.data_file = at->file;
  out.offset = at->offset;
  out.type = type;
  out.swap = scalar_type_size(type) > 1 && nio->endian != airMyEndian();
  return out;
}

Dataset read_nrrd(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  check_magic(path, file);
  const std::lock_guard<std::mutex> lock(g_teem_mutex);
  nrrdStateVerboseIO = 0;  // Teem would otherwise narrate progress on stderr

  // Phase 1: header only. Teem does not allocate the data (and checks that detached
  // data files can be opened).
  {
    NrrdPtr header(nrrdNew());
    IoPtr nio(nrrdIoStateNew());
    nio->skipData = AIR_TRUE;
    if (load(header.get(), file, nio.get()) != 0)
      throw_biff(file, "cannot read the NRRD header");
    const ScalarType type = check_header(header.get(), file, options);
    GridGeometry g = header_geometry(header.get(), file);
    // Raw and gzip data in one file are read here, straight into the float array.
    if (const auto at = own_data(path, nio.get(), g.node_count() * scalar_type_size(type))) {
      ScalarField field;
      field.name = (header->content && *header->content) ? header->content : "scalars";
      const bool swap = scalar_type_size(type) > 1 && nio->endian != airMyEndian();
      read_block(at->file, at->offset, at->encoding, type, g.node_count(), swap, field,
                 at->file == path ? file : at->file.string());
      Dataset data;
      data.geometry = g;
      data.steps.push_back(std::move(field));
      data.source = file;
      return data;
    }
  }

  // Phase 2: the data, through Teem (ASCII, hex, bzip2, several data files).
  NrrdPtr n(nrrdNew());
  if (load(n.get(), file, nullptr) != 0) throw_biff(file, "cannot read the NRRD data");
  const ScalarType type = check_header(n.get(), file, options);  // same file, re-checked
  Dataset data;
  GridGeometry g = header_geometry(n.get(), file);
  ScalarField field;
  field.name = (n->content && *n->content) ? n->content : "scalars";
  convert_to_field(n->data, type, g.node_count(), /*swap_bytes=*/false, field);
  n.reset();  // free the native array before anything else is allocated
  data.geometry = g;
  data.steps.push_back(std::move(field));
  data.source = file;
  return data;
}

void write_nrrd(const Dataset& data, const fs::path& path, const WriteOptions& options) {
  const std::string file = path.string();
  if (!data.structured())
    throw Error(file, "", "NRRD holds regular grids only; write a mesh to .vtu or .off");
  if (options.step >= data.steps.size())
    throw Error(file, "step",
                "time step " + std::to_string(options.step) + " does not exist (the data has " +
                    std::to_string(data.steps.size()) + ")");
  const GridGeometry& g = data.grid();
  const ScalarField& field = data.steps[options.step];
  if (field.values.size() != g.node_count())
    throw Error(file, field.name, "value count does not match the grid");

  const std::lock_guard<std::mutex> lock(g_teem_mutex);
  // Teem wants a non-const pointer but only reads it when saving; nrrdNix leaves our
  // memory alone.
  std::unique_ptr<Nrrd, NrrdNixer> n(nrrdNew());
  if (nrrdWrap_va(n.get(), const_cast<float*>(field.values.data()), nrrdTypeFloat, 3u,
                  static_cast<std::size_t>(g.dims[0]), static_cast<std::size_t>(g.dims[1]),
                  static_cast<std::size_t>(g.dims[2])) != 0)
    throw_biff(file, "cannot describe the array");
  // Orientation is written as a general 3-D space (no anatomical frame is implied):
  // space directions = direction columns scaled by spacing, plus the origin.
  if (nrrdSpaceDimensionSet(n.get(), 3) != 0) throw_biff(file, "cannot set the space");
  for (int a = 0; a < 3; ++a) {
    for (int r = 0; r < 3; ++r)
      n->axis[a].spaceDirection[r] = g.direction[3 * r + a] * g.spacing[a];
    n->axis[a].kind = nrrdKindSpace;
    n->axis[a].center = nrrdCenterNode;
    n->spaceOrigin[a] = g.origin[a];
  }
  std::string content = field.name;  // one header line: no control characters
  for (char& c : content)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  if (!content.empty()) n->content = airStrdup(content.c_str());  // freed by nrrdNix

  AtomicFile out(path);
  IoPtr nio(nrrdIoStateNew());
  nio->encoding = (options.compress && nrrdEncodingGzip->available()) ? nrrdEncodingGzip
                                                                       : nrrdEncodingRaw;
  nio->zlibLevel = 6;
  if (nrrdSave(out.temporary().string().c_str(), n.get(), nio.get()) != 0)
    throw_biff(file, "cannot write");
  out.commit();
}

}  // namespace volsig::io::detail

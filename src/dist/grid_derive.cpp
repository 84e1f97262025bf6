// SPDX-License-Identifier: MIT
// The distributed `derive` (dist.hpp): every rank differentiates its blocks (with the ghost
// layers their stencils need, as the histograms do) and writes its blocks' rows of each
// array straight into one VTK XML image (.vti, raw appended data) at their offsets, so that
// no rank ever holds more than a block. Rank 0 writes the XML header and the arrays' size
// words, the file is a temporary one until every rank is done, then renamed.
#include <fcntl.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "dist/agreed.hpp"
#include "dist/box_reader.hpp"
#include "dist/diy_layer.hpp"
#include "volsig/atomic_file.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"

namespace volsig::dist {

namespace {

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else if (static_cast<unsigned char>(c) < 0x20) out += ' ';
    else out += c;
  }
  return out;
}

std::string numbers(const double* v, int n) {
  std::string s;
  char buf[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", v[i]);
    if (i > 0) s += ' ';
    s += buf;
  }
  return s;
}

struct ArrayAt {
  std::string name;
  int components;
  std::uint64_t offset;  // of its size word, from the first byte after the '_'
};

// The header of a .vti whose point arrays follow as raw appended data, and where each
// array's size word sits; `data_start` is the file offset of the first byte after the '_'.
std::string vti_header(const GridGeometry& g, const std::vector<ArrayAt>& arrays, const std::string& scalars) {
  const std::string extent = "0 " + std::to_string(g.dims[0] - 1) + " 0 " + std::to_string(g.dims[1] - 1) +
                             " 0 " + std::to_string(g.dims[2] - 1);
  std::string h = "<?xml version=\"1.0\"?>\n"
                  "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  h += "  <ImageData WholeExtent=\"" + extent + "\" Origin=\"" + numbers(g.origin.data(), 3) + "\" Spacing=\"" +
       numbers(g.spacing.data(), 3) + "\" Direction=\"" + numbers(g.direction.data(), 9) + "\">\n";
  h += "    <Piece Extent=\"" + extent + "\">\n";
  h += "      <PointData Scalars=\"" + xml_escaped(scalars) + "\" Vectors=\"gradient\">\n";
  for (const ArrayAt& a : arrays)
    h += "        <DataArray type=\"Float32\" Name=\"" + xml_escaped(a.name) + "\" NumberOfComponents=\"" +
         std::to_string(a.components) + "\" format=\"appended\" offset=\"" + std::to_string(a.offset) + "\"/>\n";
  h += "      </PointData>\n      <CellData>\n      </CellData>\n    </Piece>\n  </ImageData>\n"
       "  <AppendedData encoding=\"raw\">\n   _";
  return h;
}

void pwrite_all(int fd, const void* from, std::uint64_t bytes, std::uint64_t offset, const std::string& file) {
  const auto* p = static_cast<const char*>(from);
  while (bytes > 0) {
    const ssize_t put = ::pwrite(fd, p, static_cast<std::size_t>(std::min<std::uint64_t>(bytes, 1u << 30)),
                                 static_cast<off_t>(offset));
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) throw Error(file, "", std::string("cannot write: ") + std::strerror(errno));
    p += put;
    bytes -= static_cast<std::uint64_t>(put);
    offset += static_cast<std::uint64_t>(put);
  }
}

}  // namespace

void derive(const GridSource& source, const stats::DeriveRequest& r, const std::filesystem::path& output,
            const Options& options, Report* report) {
  const auto t_start = std::chrono::steady_clock::now();
  static_assert(std::endian::native == std::endian::little, "the .vti says LittleEndian");
  Report rep;
  rep.ranks = layer::size();
  std::vector<layer::Block> blocks;
  const deriv::Gradient gradient = r.estimator.gradient.value_or(deriv::GridDerivativeOptions{}.gradient);
  const bool d2 = r.estimator.second != deriv::SecondDerivative::none;
  detail::agreed([&] {
    if (output.extension() != ".vti")
      throw Error(output.string(), "output", "a distributed derive writes a .vti (raw appended data)");
    Dataset shape;
    shape.geometry = source.geometry;
    shape.steps.resize(source.steps);
    shape.source = source.name;
    r.estimator.validate(shape);
    if (r.time_step >= source.steps)
      throw Error("", "derive/time_step", "expected a step below " + std::to_string(source.steps));
    rep.blocks = detail::checked_blocks(options, source.geometry.node_count(), rep.ranks);
    rep.ghost_layers = options.ghost_layers >= 0 ? options.ghost_layers
                                                 : detail::stencil_ghost_layers(r.estimator.smooth_levels, true, d2);
    blocks = layer::all_blocks(source.geometry.dims, rep.blocks);
  });

  // The arrays in the order the serial `volsig derive` writes them.
  const GridGeometry& g = source.geometry;
  const std::uint64_t n = g.node_count();
  std::vector<ArrayAt> arrays{{source.field, 1, 0}, {"gradmag", 1, 0}};
  if (d2) arrays.push_back({"d2", 1, 0});
  arrays.push_back({"gradient", 3, 0});
  std::uint64_t at = 0;
  for (ArrayAt& a : arrays) {
    a.offset = at;
    at += 8 + n * static_cast<std::uint64_t>(a.components) * 4;
  }
  const std::uint64_t appended = at;

  // Rank 0 makes the temporary file: the header, the size words, the whole length.
  std::optional<AtomicFile> file;
  std::string temporary, start_text;
  detail::agreed([&] {
    if (layer::rank() != 0) return;
    file.emplace(output);
    const std::string header = vti_header(g, arrays, source.field);
    const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
    const int fd = ::open(file->temporary().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw Error(output.string(), "", std::string("cannot create: ") + std::strerror(errno));
    try {
      pwrite_all(fd, header.data(), header.size(), 0, output.string());
      for (const ArrayAt& a : arrays) {
        const std::uint64_t bytes = n * static_cast<std::uint64_t>(a.components) * 4;
        pwrite_all(fd, &bytes, 8, header.size() + a.offset, output.string());
      }
      pwrite_all(fd, tail.data(), tail.size(), header.size() + appended, output.string());
    } catch (...) {
      ::close(fd);
      throw;
    }
    ::close(fd);
    temporary = file->temporary().string();
    start_text = std::to_string(header.size());
  });
  layer::broadcast(temporary);
  layer::broadcast(start_text);
  const std::uint64_t data_start = std::stoull(start_text);

  // Every rank writes its blocks' rows of every array.
  std::uint64_t nodes_read = 0;
  const detail::BoxReader reader(source, rep.ghost_layers, r.estimator.smooth_levels, nodes_read);
  const std::vector<int> units = layer::local_units(rep.blocks);
  detail::agreed([&] {
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) throw Error(output.string(), "", std::string("cannot open the temporary file: ") + std::strerror(errno));
    try {
      for (const int u : units) {
        const layer::Block& b = blocks[static_cast<std::size_t>(u)];
        const detail::BoxReader::Box box = reader.read(b, r.time_step);
        const deriv::Derivatives dv =
            deriv::grid_derivatives(box.geometry, box.values, {.gradient = gradient, .second = r.estimator.second});
        const std::int64_t row = b.hi[0] - b.lo[0];
        std::vector<float> tuples(static_cast<std::size_t>(3 * row));
        for (std::int64_t k = b.lo[2]; k < b.hi[2]; ++k)
          for (std::int64_t j = b.lo[1]; j < b.hi[1]; ++j) {
            const std::size_t from = box.geometry.index(b.lo[0] - box.lo[0], j - box.lo[1], k - box.lo[2]);
            const std::uint64_t node = g.index(b.lo[0], j, k);
            const auto put = [&](const ArrayAt& a, const float* p) {
              pwrite_all(fd, p, static_cast<std::uint64_t>(row * a.components) * 4,
                         data_start + a.offset + 8 + node * static_cast<std::uint64_t>(a.components) * 4,
                         output.string());
            };
            put(arrays[0], box.values.data() + from);
            put(arrays[1], dv.gradmag.data() + from);
            if (d2) put(arrays[2], dv.d2.data() + from);
            for (std::int64_t i = 0; i < row; ++i) {
              tuples[static_cast<std::size_t>(3 * i)] = dv.gx[from + static_cast<std::size_t>(i)];
              tuples[static_cast<std::size_t>(3 * i + 1)] = dv.gy[from + static_cast<std::size_t>(i)];
              tuples[static_cast<std::size_t>(3 * i + 2)] = dv.gz[from + static_cast<std::size_t>(i)];
            }
            put(arrays.back(), tuples.data());
          }
      }
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) throw Error(output.string(), "", std::string("cannot write: ") + std::strerror(errno));
  });
  // Everyone has written: rank 0 renames the file into place.
  layer::barrier();
  detail::agreed([&] {
    if (file) file->commit();
  });

  std::vector<std::uint64_t> read{nodes_read};
  layer::all_sum(read);
  rep.nodes_read = read[0];
  rep.passes = 1;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (report) *report = rep;
}

}  // namespace volsig::dist

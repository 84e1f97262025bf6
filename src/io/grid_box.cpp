// SPDX-License-Identifier: MIT
// Boxes of uncompressed grid files (io::grid_layout, io::read_grid_box): the header parsed
// as read() parses it, then only the bytes of the box read with pread at their offsets.
// Slabs whole in x (the whole box, where x and y are whole) are one contiguous run each.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "io/convert.hpp"
#include "io/formats.hpp"
#include "volsig/error.hpp"

namespace volsig::io {

namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

class FileDescriptor {
 public:
  FileDescriptor(const std::filesystem::path& path) : fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
    if (fd_ < 0) throw Error(path.string(), "", std::string("cannot open: ") + std::strerror(errno));
  }
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// All `bytes` at `offset`, or an Error naming the file.
void pread_all(int fd, void* to, std::uint64_t bytes, std::uint64_t offset, const std::string& file) {
  auto* p = static_cast<char*>(to);
  while (bytes > 0) {
    const std::size_t ask = static_cast<std::size_t>(std::min<std::uint64_t>(bytes, std::uint64_t{1} << 30));
    const ssize_t got = ::pread(fd, p, ask, static_cast<off_t>(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw Error(file, "data", std::string("read failed: ") + std::strerror(errno));
    if (got == 0) throw Error(file, "data", "the file ends before the data the header describes");
    p += got;
    bytes -= static_cast<std::uint64_t>(got);
    offset += static_cast<std::uint64_t>(got);
  }
}

}  // namespace

std::optional<GridLayout> grid_layout(const std::filesystem::path& path, const ReadOptions& options) {
  // No whole array is allocated: the sample limits of a whole read do not apply.
  ReadOptions unlimited = options;
  unlimited.max_samples = std::numeric_limits<std::uint64_t>::max();
  try {
    if (options.raw) return detail::raw_layout(path, *options.raw, unlimited);
    const std::string ext = lower_extension(path);
    if (ext == ".nrrd" || ext == ".nhdr") return detail::nrrd_layout(path, unlimited);
    return std::nullopt;
  } catch (const Error& e) {
    throw e.with_file(path.string());
  }
}

void read_grid_box(const GridLayout& layout, const Index3& lo, const Index3& hi, std::span<float> out) {
  const std::string file = layout.data_file.string();
  const Index3& n = layout.geometry.dims;
  std::uint64_t count = 1;
  for (int a = 0; a < 3; ++a) {
    if (!(0 <= lo[a] && lo[a] < hi[a] && hi[a] <= n[a]))
      throw Error(file, "box", "the box is not inside the grid");
    count *= static_cast<std::uint64_t>(hi[a] - lo[a]);
  }
  if (out.size() != count) throw Error(file, "box", "the output's size is not the box's");
  const std::uint64_t size = scalar_type_size(layout.type);
  const FileDescriptor fd(layout.data_file);
  const bool direct = layout.type == ScalarType::f32 && !layout.swap;
  // Runs longer than this are converted in pieces, so the native buffer stays small.
  constexpr std::uint64_t kPiece = std::uint64_t{1} << 22;
  std::vector<unsigned char> native;
  ScalarStats ignored;
  float* to = out.data();
  // `nodes` consecutive nodes from `node` on, into `dst`.
  const auto read_run = [&](std::uint64_t node, std::uint64_t nodes, float* dst) {
    const std::uint64_t at = layout.offset + node * size;
    if (direct) {
      pread_all(fd.get(), dst, nodes * size, at, file);
      return;
    }
    native.resize(static_cast<std::size_t>(std::min(nodes, kPiece) * size));
    for (std::uint64_t done = 0; done < nodes;) {
      const std::uint64_t piece = std::min(kPiece, nodes - done);
      pread_all(fd.get(), native.data(), piece * size, at + done * size, file);
      detail::convert_chunk(native.data(), layout.type, static_cast<std::size_t>(piece), layout.swap, dst + done, ignored);
      done += piece;
    }
  };
  const auto first = [&](std::int64_t j, std::int64_t k) {
    return static_cast<std::uint64_t>(layout.geometry.index(lo[0], j, k));
  };
  // The longest runs of consecutive nodes: the whole box where x and y are whole, slabs
  // where x is, else groups of rows (or single rows, where the groups would read too much).
  const auto row = static_cast<std::uint64_t>(hi[0] - lo[0]);
  const auto rows = static_cast<std::uint64_t>(hi[1] - lo[1]);
  if (lo[0] == 0 && hi[0] == n[0] && lo[1] == 0 && hi[1] == n[1]) {
    read_run(first(0, lo[2]), count, to);
  } else if (lo[0] == 0 && hi[0] == n[0]) {
    for (std::int64_t k = lo[2]; k < hi[2]; ++k, to += row * rows) read_run(first(lo[1], k), row * rows, to);
  } else if (static_cast<std::uint64_t>(n[0]) <= 4 * row) {
    // Rows part of x: one read per group of rows, over the whole rows between them (at most
    // 4× the box's bytes), then the box's part of each; a pread per short row costs more.
    const auto nx = static_cast<std::uint64_t>(n[0]);
    const std::uint64_t group = std::max<std::uint64_t>(1, kPiece / nx);
    std::vector<float> span_buffer;
    for (std::int64_t k = lo[2]; k < hi[2]; ++k)
      for (std::int64_t j = lo[1]; j < hi[1];) {
        const std::int64_t rows_here = std::min<std::int64_t>(static_cast<std::int64_t>(group), hi[1] - j);
        const std::uint64_t span = (static_cast<std::uint64_t>(rows_here) - 1) * nx + row;
        span_buffer.resize(static_cast<std::size_t>(span));
        read_run(first(j, k), span, span_buffer.data());
        for (std::int64_t r = 0; r < rows_here; ++r, to += row)
          std::copy_n(span_buffer.data() + static_cast<std::size_t>(r) * nx, row, to);
        j += rows_here;
      }
  } else {
    for (std::int64_t k = lo[2]; k < hi[2]; ++k)
      for (std::int64_t j = lo[1]; j < hi[1]; ++j, to += row) read_run(first(j, k), row, to);
  }
}

}  // namespace volsig::io

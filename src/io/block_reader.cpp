// SPDX-License-Identifier: MIT
#include "io/block_reader.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <vector>

#include "io/convert.hpp"
#include "volsig/error.hpp"
#include "volsig/huge_pages.hpp"
#include "volsig/read_cancel.hpp"

namespace volsig::io::detail {

namespace {

constexpr std::size_t kChunkBytes = std::size_t{4} << 20;  // 4 MiB, a multiple of 8

struct GzCloser {
  void operator()(gzFile_s* g) const { gzclose(g); }
};

}  // namespace

void read_block(const std::filesystem::path& path, std::uint64_t offset, BlockEncoding encoding,
                ScalarType type, std::uint64_t count, bool swap, ScalarField& field,
                const std::string& file) {
  const std::size_t type_size = scalar_type_size(type);
  field.original_type = type;
  resize_on_huge_pages(field.values.own(), static_cast<std::size_t>(count));
  // Floats in the host's byte order are read straight into the field: no buffer, no
  // conversion, and one pass for both ranges after (docs/FORMATS.md, "NRRD data").
  const bool direct = type == ScalarType::f32 && !swap;
  std::vector<char> buffer(direct ? 0 : static_cast<std::size_t>(std::min<std::uint64_t>(kChunkBytes, count * type_size)));
  const std::size_t per_chunk = (direct ? kChunkBytes : buffer.size()) / type_size;
  float* const out = field.values.own().data();
  ScalarStats acc;
  // Where the next chunk's bytes go, and what becomes of them there.
  const auto destination = [&](std::size_t done) { return direct ? reinterpret_cast<char*>(out + done) : buffer.data(); };
  const auto store = [&](std::size_t done, std::size_t n) {
    if (!direct) convert_chunk(buffer.data(), type, n, swap, out + done, acc);
  };
  std::size_t done = 0;
  const auto ended = [&](std::uint64_t got) {
    return Error(file, "data",
                 std::string(encoding == BlockEncoding::gzip ? "the gzip data hold " : "the file holds ") +
                     std::to_string(got) + " bytes of data, expected " + std::to_string(count * type_size));
  };
  if (encoding == BlockEncoding::raw) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path.string(), "", "cannot open for reading");
    in.seekg(static_cast<std::streamoff>(offset));
    while (done < count) {
      check_read_cancelled();
      const std::size_t n = std::min<std::size_t>(per_chunk, static_cast<std::size_t>(count) - done);
      in.read(destination(done), static_cast<std::streamsize>(n * type_size));
      const auto got = static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0));
      if (got != n * type_size) throw ended(done * type_size + got);
      store(done, n);
      done += n;
    }
  } else {
    // gzdopen reads from the descriptor's position, where the stream starts; zlib owns
    // (and closes) the descriptor once gzdopen succeeds.
    const int fd = ::open(path.string().c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw Error(path.string(), "", "cannot open for reading");
    if (::lseek(fd, static_cast<off_t>(offset), SEEK_SET) < 0) {
      ::close(fd);
      throw Error(path.string(), "", "cannot seek to the data");
    }
    std::unique_ptr<gzFile_s, GzCloser> gz(gzdopen(fd, "rb"));
    if (!gz) {
      ::close(fd);
      throw Error(file, "data", "cannot start reading the gzip data");
    }
    gzbuffer(gz.get(), 1 << 17);
    // zlib passes data that is not gzip through as it is; Teem would refuse it, and so
    // does volsig.
    if (gzdirect(gz.get()) == 1) throw Error(file, "data", "the data are not gzip-compressed");
    while (done < count) {
      check_read_cancelled();
      const std::size_t n = std::min<std::size_t>(per_chunk, static_cast<std::size_t>(count) - done);
      const int got = gzread(gz.get(), destination(done), static_cast<unsigned>(n * type_size));
      if (got < 0) {
        int code = 0;
        const char* message = gzerror(gz.get(), &code);
        throw Error(file, "data", std::string("the gzip data are corrupt: ") + (message ? message : "zlib error"));
      }
      if (static_cast<std::size_t>(got) != n * type_size) throw ended(done * type_size + static_cast<std::size_t>(got));
      store(done, n);
      done += n;
    }
  }
  if (direct)
    finish_float_field(field);
  else
    finish_field(field, acc);
}

}  // namespace volsig::io::detail

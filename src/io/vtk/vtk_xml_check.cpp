// SPDX-License-Identifier: MIT
// The VTK XML header walk of vtk_xml_check.hpp. The XML part is scanned tag by tag
// (attributes only; the text between tags is passed over) up to <AppendedData>; then
// each binary array's header is read where vtkXMLDataParser will read it:
//  - appended raw: at the byte after the '_' marker plus the array's offset;
//  - appended base64, and inline binary: the same words, base64-decoded from there;
//  - the header is one word (the byte count) without a compressor, or
//    [blocks, block size, last block size, compressed size × blocks] with one, in words
//    of header_type (UInt32 unless the file says UInt64) and the file's byte order.
#include "io/vtk/vtk_xml_check.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

namespace fs = std::filesystem;

struct Tag {
  std::string name;  // "" for a closing tag, a comment or a declaration
  std::map<std::string, std::string> attributes;
  std::uint64_t end = 0;  // offset just past '>'
};

// Sequential reader over the file with a small window; enough for tags and headers.
class Bytes {
 public:
  Bytes(const fs::path& path, std::string file) : in_(path, std::ios::binary), file_(std::move(file)) {
    std::error_code ec;
    size_ = fs::file_size(path, ec);
    if (!in_ || ec) throw Error(file_, "", "cannot open");
  }
  std::uint64_t size() const { return size_; }
  // The byte at `at`, or -1 past the end.
  int at(std::uint64_t pos) {
    if (pos >= size_) return -1;
    if (pos < base_ || pos >= base_ + len_) {
      base_ = pos;
      in_.clear();
      in_.seekg(static_cast<std::streamoff>(pos));
      in_.read(buf_.data(), static_cast<std::streamsize>(buf_.size()));
      len_ = static_cast<std::uint64_t>(std::max<std::streamsize>(in_.gcount(), 0));
      if (len_ == 0) return -1;
    }
    return static_cast<unsigned char>(buf_[pos - base_]);
  }
  // The first `c` at or after `pos`, or size() (memchr over the window: the text between
  // tags can be megabytes of inline data).
  std::uint64_t find(std::uint64_t pos, char c) {
    while (at(pos) != -1) {
      const char* from = buf_.data() + (pos - base_);
      const auto n = static_cast<std::size_t>(base_ + len_ - pos);
      if (const void* hit = std::memchr(from, c, n)) return pos + static_cast<std::uint64_t>(static_cast<const char*>(hit) - from);
      pos += n;
    }
    return size_;
  }

 private:
  std::ifstream in_;
  std::string file_;
  std::uint64_t size_ = 0, base_ = 0, len_ = 0;
  std::array<char, 1 << 16> buf_{};
};

bool space(int c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
// vtkXMLParser::IsSpace (isspace: XML's four and \v, \f), which finds where data begins.
bool vtk_space(int c) { return space(c) || c == '\v' || c == '\f'; }

// The tag starting at `pos` (a '<'). Comments, declarations and closing tags come back
// with no name.
Tag read_tag(Bytes& b, std::uint64_t pos, const std::string& file) {
  Tag t;
  std::uint64_t p = pos + 1;
  const int first = b.at(p);
  if (first == '!' || first == '?' || first == '/') {
    // Up to the next '>' (a comment holds no '>' in the files VTK writes; a '>' inside
    // one would only make the scan look at its rest as text).
    while (b.at(p) != -1 && b.at(p) != '>') ++p;
    t.end = p + 1;
    return t;
  }
  while (b.at(p) != -1 && !space(b.at(p)) && b.at(p) != '>' && b.at(p) != '/') {
    t.name += static_cast<char>(b.at(p++));
    if (t.name.size() > 64) throw Error(file, "XML", "a tag name longer than 64 characters");
  }
  while (true) {
    while (space(b.at(p))) ++p;
    const int c = b.at(p);
    if (c == -1) throw Error(file, "XML", "the file ends inside the <" + t.name + "> tag");
    if (c == '>') break;
    if (c == '/') {
      ++p;
      continue;
    }
    std::string key, value;
    while (b.at(p) != -1 && b.at(p) != '=' && !space(b.at(p)) && b.at(p) != '>') {
      key += static_cast<char>(b.at(p++));
      if (key.size() > 256) throw Error(file, "XML", "an attribute name longer than 256 characters in <" + t.name + ">");
    }
    while (space(b.at(p))) ++p;
    if (b.at(p) != '=') continue;  // a bare word: the XML parser's to refuse
    ++p;
    while (space(b.at(p))) ++p;
    const int quote = b.at(p);
    if (quote != '"' && quote != '\'') continue;
    ++p;
    while (b.at(p) != -1 && b.at(p) != quote) {
      value += static_cast<char>(b.at(p++));
      if (value.size() > 1 << 20) throw Error(file, "XML", "an attribute value longer than 1 MiB in <" + t.name + ">");
    }
    if (b.at(p) == -1) throw Error(file, "XML", "the file ends inside an attribute of <" + t.name + ">");
    ++p;
    t.attributes[key] = value;
  }
  t.end = p + 1;
  return t;
}

std::string attribute(const Tag& t, const std::string& key) {
  const auto it = t.attributes.find(key);
  return it == t.attributes.end() ? std::string() : it->second;
}

int base64_value(int c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  if (c == '=') return 0;
  return -1;
}

// The data of one binary array as vtkXMLDataParser's stream sees it: raw bytes, or
// base64 decoded four characters at a time (it stops at the first group with a
// character outside the alphabet, or with padding).
class Stream {
 public:
  Stream(Bytes& b, std::uint64_t start, bool base64) : b_(b), pos_(start), base64_(base64) {}
  // Reads n bytes; false when the data end first (VTK then reports an error, no harm).
  bool read(unsigned char* out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!base64_) {
        const int c = b_.at(pos_++);
        if (c < 0) return false;
        out[i] = static_cast<unsigned char>(c);
        continue;
      }
      if (have_ == next_) {
        if (ended_) return false;
        int v[4];
        int raw[4];
        for (int k = 0; k < 4; ++k) {
          raw[k] = b_.at(pos_++);
          v[k] = raw[k] < 0 ? -1 : base64_value(raw[k]);
          if (v[k] < 0) return false;
        }
        group_[0] = static_cast<unsigned char>((v[0] << 2) | (v[1] >> 4));
        group_[1] = static_cast<unsigned char>(((v[1] << 4) & 0xF0) | (v[2] >> 2));
        group_[2] = static_cast<unsigned char>(((v[2] << 6) & 0xC0) | v[3]);
        have_ = raw[2] == '=' ? 1 : raw[3] == '=' ? 2 : 3;
        ended_ = have_ < 3;
        next_ = 0;
      }
      out[i] = group_[next_++];
    }
    return true;
  }
  // Bytes of data at most left after this point (base64: what its characters decode to).
  std::uint64_t left() const {
    const std::uint64_t rest = b_.size() > pos_ ? b_.size() - pos_ : 0;
    return base64_ ? rest / 4 * 3 + 3 : rest;
  }

 private:
  Bytes& b_;
  std::uint64_t pos_;
  bool base64_;
  unsigned char group_[3]{};
  int have_ = 0, next_ = 0;
  bool ended_ = false;
};

struct Layout {
  int word = 4;               // header_type UInt32 or UInt64
  bool big_endian = false;
  std::uint64_t ratio = 0;    // the compressor's largest inflation factor; 0: none
};

std::optional<std::uint64_t> word(Stream& s, const Layout& l) {
  unsigned char b[8];
  if (!s.read(b, static_cast<std::size_t>(l.word))) return std::nullopt;
  std::uint64_t v = 0;
  for (int i = 0; i < l.word; ++i) {
    const int k = l.big_endian ? i : l.word - 1 - i;
    v = (v << 8) | b[k];
  }
  return v;
}

// One array's header at its stream; throws naming the array.
void check_array(Stream s, const Layout& l, const std::string& file, const std::string& name,
                          std::uint64_t max_bytes) {
  const auto fail = [&](const std::string& what) {
    return Error(file, "DataArray", "\"" + name.substr(0, 64) + "\": " + what);
  };
  const auto first = word(s, l);
  if (!first) return;  // VTK stops at a header it cannot read
  if (l.ratio == 0) {
    if (*first > s.left())
      throw fail("its header states " + std::to_string(*first) + " bytes, but only " +
                 std::to_string(s.left()) + " follow");
    return;
  }
  const std::uint64_t blocks = *first;
  const auto block = word(s, l), last = word(s, l);
  if (!block || !last) return;
  if (blocks > s.left() / static_cast<std::uint64_t>(l.word))
    throw fail("its compression header states " + std::to_string(blocks) +
               " blocks, more than the file has bytes for");
  if (blocks > 0 && *block == 0) throw fail("its compression header states blocks of 0 bytes");
  // No blocks but block sizes: VTK computes the total as 0·size − size + last, which wraps
  // around, and reads a block that is not there.
  if (blocks == 0 && (*block != 0 || *last != 0))
    throw fail("its compression header states no blocks, but blocks of " + std::to_string(*block) + " bytes");
  if (*last > *block) throw fail("its last block is larger than its blocks");
  std::uint64_t compressed = 0, total = 0;
  for (std::uint64_t i = 0; i < blocks; ++i) {
    const auto c = word(s, l);
    if (!c) return;
    const std::uint64_t size = (i + 1 == blocks && *last != 0) ? *last : *block;
    if (*c > s.left() || compressed + *c > s.left())
      throw fail("block " + std::to_string(i) + " of " + std::to_string(blocks) + " ends past the end of the file");
    if (size > *c * l.ratio + 1024)
      throw fail("block " + std::to_string(i) + " states " + std::to_string(size) + " bytes from " +
                 std::to_string(*c) + " compressed, more than the compressor can produce");
    compressed += *c;
    total += size;
    if (total > max_bytes)
      throw fail("its blocks state more than " + std::to_string(max_bytes) +
                 " bytes (refused before allocating)");
  }
}

// Six whole numbers, as vtkXMLDataElement reads an extent (operator>> on ints).
std::array<long long, 6> extent_of(const Tag& t, const std::string& key, const std::string& file) {
  std::istringstream in(attribute(t, key));
  std::array<long long, 6> e{};
  for (long long& v : e)
    if (!(in >> v) || v < INT_MIN || v > INT_MAX)
      throw Error(file, key, "expected six whole numbers");
  return e;
}

std::string attribute_text(const std::array<long long, 6>& e) {
  std::string out;
  for (const long long v : e) out += (out.empty() ? "" : " ") + std::to_string(v);
  return out;
}

}  // namespace

void check_xml_data_headers(const fs::path& path, const std::string& file, std::uint64_t max_bytes) {
  Bytes b(path, file);
  Layout layout;
  struct Pending {
    std::string name;
    std::uint64_t offset;
  };
  std::vector<Pending> appended;
  std::uint64_t p = 0;
  bool seen_root = false;
  std::optional<std::array<long long, 6>> whole;  // the structured kinds' WholeExtent
  while (true) {
    p = b.find(p, '<');  // the text between tags
    if (p >= b.size()) break;
    const Tag t = read_tag(b, p, file);
    p = t.end;
    if (t.name.empty()) continue;
    if (t.name == "VTKFile") {
      seen_root = true;
      const std::string header = attribute(t, "header_type");
      layout.word = header == "UInt64" ? 8 : 4;
      if (!header.empty() && header != "UInt32" && header != "UInt64")
        return;  // VTK refuses the file itself
      layout.big_endian = attribute(t, "byte_order") == "BigEndian";
      const std::string c = attribute(t, "compressor");
      // The largest inflation each can produce: deflate 1032:1, LZ4 255:1; LZMA has no
      // fixed bound, and 7,000:1 is what xz reaches on zeros: 20,000 leaves room.
      layout.ratio = c.empty() ? 0 : c == "vtkZLibDataCompressor" ? 1032 : c == "vtkLZ4DataCompressor" ? 256 : 20000;
    } else if ((t.name == "ImageData" || t.name == "StructuredGrid" || t.name == "RectilinearGrid") &&
               seen_root && t.attributes.count("WholeExtent") != 0) {
      whole = extent_of(t, "WholeExtent", file);
    } else if (t.name == "Piece" && whole && t.attributes.count("Extent") != 0) {
      // A piece's extent must be one (min ≤ max) inside the whole extent: an inverted one,
      // or one reaching past the whole, made vtkXMLStructuredDataReader read a piece's
      // values into an array it had not allocated (a crash found by fuzzing).
      const std::array<long long, 6> e = extent_of(t, "Extent", file);
      for (int a = 0; a < 3; ++a)
        if (e[2 * a] > e[2 * a + 1] || e[2 * a] < (*whole)[2 * a] || e[2 * a + 1] > (*whole)[2 * a + 1])
          throw Error(file, "Extent",
                      "a piece's extent " + attribute_text(e) + " is not an extent inside the WholeExtent " +
                          attribute_text(*whole));
    } else if (t.name == "DataArray" && seen_root) {
      const std::string format = attribute(t, "format");
      const std::string name = attribute(t, "Name");
      // VTK takes an array with an "offset" as appended whatever its "format" says (a
      // damaged "format" made it read a header this check had passed over: fuzzing).
      if (t.attributes.count("offset") != 0) {
        // Read as VTK reads it (operator>>: "3w44" is 3), so that the header checked is
        // the one VTK will read.
        std::istringstream o(attribute(t, "offset"));
        long long v = -1;
        if (!(o >> v) || v < 0)
          throw Error(file, "DataArray", "\"" + name.substr(0, 64) + "\": its offset is not a number");
        appended.push_back({name, static_cast<std::uint64_t>(v)});
      } else if (format == "binary") {
        // Inline: base64 text from the first non-space character after the tag.
        std::uint64_t q = t.end;
        while (vtk_space(b.at(q))) ++q;
        check_array(Stream(b, q, true), layout, file, name, max_bytes);
      }
    } else if (t.name == "AppendedData") {
      const bool base64 = attribute(t, "encoding") != "raw";
      // vtkXMLDataParser takes the data to start one byte after the first non-space
      // character past the tag, whatever that character is: anything but the '_' marker
      // there (fuzzing: a '$' before it) makes VTK read every header from the wrong bytes.
      std::uint64_t q = t.end;
      while (vtk_space(b.at(q))) ++q;
      if (b.at(q) != '_')
        throw Error(file, "AppendedData", "expected the '_' that marks the start of the data after the tag");
      const std::uint64_t start = q + 1;
      for (const Pending& a : appended) {
        if (a.offset >= b.size() - start)
          throw Error(file, "DataArray",
                      "\"" + a.name.substr(0, 64) + "\": its offset " + std::to_string(a.offset) +
                          " is past the end of the file");
        check_array(Stream(b, start + a.offset, base64), layout, file, a.name, max_bytes);
      }
      return;
    }
  }
}

}  // namespace volsig::io::detail

// SPDX-License-Identifier: MIT
// Baked TF tables as NRRD through Teem (tf/picture.hpp): float, axis 0 the four channels
// (kind RGBA, so Teem-aware tools know it is a colour), then one axis per table axis, x
// fastest, with the quantity name as label and the range as min/max. Cell centring: min
// and max are the outer edges and entry i sits at min + (i + ½)(max − min)/n, exactly the
// Table convention (tf/bake.hpp), so a reader that honours NRRD centring places entries where
// volsig does. Raw encoding, written atomically; read back for round trips and tests.
#include <teem/nrrd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/picture.hpp"

namespace volsig::tf {

namespace {

static_assert(sizeof(Rgba) == 4 * sizeof(float) && std::is_standard_layout_v<Rgba>,
              "Table::rgba is wrapped as a float array of 4 channels per entry");

constexpr const char* kContent = "volsig TF table";

// Teem keeps process-wide state (biff's message stacks), so our calls into it are
// serialised.
std::mutex g_teem_mutex;

struct NrrdNixer {  // a nrrd wrapped around memory volsig owns
  void operator()(Nrrd* n) const { nrrdNix(n); }
};
struct NrrdNuker {  // a nrrd that owns its data
  void operator()(Nrrd* n) const { nrrdNuke(n); }
};
struct IoNixer {
  void operator()(NrrdIoState* s) const { nrrdIoStateNix(s); }
};

// Teem's error text (and frees it, as biff requires); the last informative line.
std::string biff_message() {
  char* raw = biffGetDone(NRRD);
  std::string s = raw != nullptr ? raw : "";
  std::free(raw);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  if (const std::size_t nl = s.rfind('\n'); nl != std::string::npos) s = s.substr(nl + 1);
  if (const std::size_t close = s.rfind("] "); close != std::string::npos) s = s.substr(close + 2);
  for (char& c : s)  // Teem echoes header text, which may hold any byte
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return s.empty() ? "unknown Teem error" : s;
}

}  // namespace

void write_table_nrrd(const Table& table, const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::size_t naxes = table.axes.size();
  if (naxes < 1 || naxes > 3) throw Error(file, "axes", "a TF table has 1 to 3 axes");
  std::size_t entries = 1;
  for (const SpaceAxis& a : table.axes) entries *= static_cast<std::size_t>(std::max(a.bins, 0));
  if (entries == 0 || entries != table.rgba.size())
    throw Error(file, "sizes", "the table's entries do not match its axes");

  const unsigned dim = static_cast<unsigned>(naxes + 1);
  std::array<std::size_t, 4> sizes{4, 1, 1, 1};
  std::array<double, 4> mins{NAN, NAN, NAN, NAN}, maxs{NAN, NAN, NAN, NAN};
  std::array<int, 4> centers{nrrdCenterUnknown, nrrdCenterCell, nrrdCenterCell, nrrdCenterCell};
  std::array<int, 4> kinds{nrrdKindRGBAColor, nrrdKindDomain, nrrdKindDomain, nrrdKindDomain};
  std::array<const char*, 4> labels{nullptr, nullptr, nullptr, nullptr};
  for (std::size_t a = 0; a < naxes; ++a) {
    sizes[a + 1] = static_cast<std::size_t>(table.axes[a].bins);
    mins[a + 1] = table.axes[a].min;
    maxs[a + 1] = table.axes[a].max;
    labels[a + 1] = quantity_name(table.axes[a].quantity);
  }

  // The temporary is renamed into place, so the data must be in the same file.
  if (path.extension() == ".nhdr")
    throw Error(file, "", "tables are written with an attached header: use .nrrd, not .nhdr");

  AtomicFile out(path);
  std::string err;
  {
    const std::lock_guard lock(g_teem_mutex);
    std::unique_ptr<Nrrd, NrrdNixer> nrrd(nrrdNew());
    // nrrdWrap takes a non-const pointer, but nrrdSave only reads through it.
    void* data = const_cast<Rgba*>(table.rgba.data());
    if (nrrdWrap_nva(nrrd.get(), data, nrrdTypeFloat, dim, sizes.data()) != 0) {
      err = biff_message();
    } else {
      nrrdAxisInfoSet_nva(nrrd.get(), nrrdAxisInfoMin, mins.data());
      nrrdAxisInfoSet_nva(nrrd.get(), nrrdAxisInfoMax, maxs.data());
      nrrdAxisInfoSet_nva(nrrd.get(), nrrdAxisInfoCenter, centers.data());
      nrrdAxisInfoSet_nva(nrrd.get(), nrrdAxisInfoKind, kinds.data());
      nrrdAxisInfoSet_nva(nrrd.get(), nrrdAxisInfoLabel, labels.data());
      nrrd->content = airStrdup(kContent);  // freed by nrrdNix
      std::unique_ptr<NrrdIoState, IoNixer> nio(nrrdIoStateNew());
      nio->encoding = nrrdEncodingRaw;
      nio->format = nrrdFormatNRRD;  // whatever the extension (Teem would guess from it)
      if (nrrdSave(out.temporary().c_str(), nrrd.get(), nio.get()) != 0) err = biff_message();
    }
  }
  if (!err.empty()) throw Error(file, "", "NRRD write failed: " + err);
  out.commit();
}

namespace {

// The header checks: what a volsig TF table is (the reverse of write_table_nrrd).
std::vector<SpaceAxis> table_axes(const Nrrd* n, const std::string& file) {
  if (n->type != nrrdTypeFloat)
    throw Error(file, "type",
                std::string("expected float, got \"") + airEnumStr(nrrdType, n->type) + "\"");
  if (n->dim < 2 || n->dim > 4)
    throw Error(file, "dimension",
                "expected 2 to 4 (RGBA + 1 to 3 table axes), got " + std::to_string(n->dim));
  if (n->axis[0].size != 4 || n->axis[0].kind != nrrdKindRGBAColor)
    throw Error(file, "kinds",
                std::string("axis 0 must be the 4 RGBA channels (kind RGBA-color), got size ") +
                    std::to_string(n->axis[0].size) + " and kind \"" +
                    airEnumStr(nrrdKind, n->axis[0].kind) + "\"");
  std::vector<SpaceAxis> axes;
  for (unsigned a = 1; a < n->dim; ++a) {
    const NrrdAxisInfo& ax = n->axis[a];
    const std::string which = "axis " + std::to_string(a);
    const char* label = ax.label != nullptr ? ax.label : "";
    const auto q = parse_quantity(label);
    if (!q || *q == Quantity::time)
      throw Error(file, "labels",
                  which + ": expected a quantity (value, gradmag, d2, cov), got \"" + label + "\"");
    if (!std::isfinite(ax.min)) throw Error(file, "axis mins", which + " has no finite min");
    if (!std::isfinite(ax.max)) throw Error(file, "axis maxs", which + " has no finite max");
    if (ax.center == nrrdCenterNode)
      throw Error(file, "centers", which + ": expected cell centering (entries are bins)");
    if (ax.size < 1 || ax.size > (std::size_t{1} << 28))
      throw Error(file, "sizes", which + " has size " + std::to_string(ax.size));
    axes.push_back({.quantity = *q, .min = ax.min, .max = ax.max, .bins = static_cast<int>(ax.size)});
  }
  return axes;
}

}  // namespace

Table read_table_nrrd(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::lock_guard lock(g_teem_mutex);
  // Two phases, so that an absurd header never reaches an allocator: the header alone
  // (skipData), its checks, then the data.
  std::unique_ptr<Nrrd, NrrdNuker> header(nrrdNew());
  {
    std::unique_ptr<NrrdIoState, IoNixer> nio(nrrdIoStateNew());
    nio->skipData = AIR_TRUE;
    if (nrrdLoad(header.get(), file.c_str(), nio.get()) != 0)
      throw Error(file, "header", "cannot read as NRRD: " + biff_message());
  }
  Table table = make_table(table_axes(header.get(), file));
  std::unique_ptr<Nrrd, NrrdNuker> n(nrrdNew());
  if (nrrdLoad(n.get(), file.c_str(), nullptr) != 0)
    throw Error(file, "data", "cannot read the data: " + biff_message());
  if (table_axes(n.get(), file) != table.axes || nrrdElementNumber(n.get()) != 4 * table.rgba.size())
    throw Error(file, "header", "the file changed while it was read");
  std::memcpy(table.rgba.data(), n->data, table.rgba.size() * sizeof(Rgba));
  return table;
}

}  // namespace volsig::tf

// SPDX-License-Identifier: MIT
// Raw histogram counts for other tools (METHODS.md §5), chosen by extension:
//   .csv  — comment header "# x=value[min,max] bins=N; y=...", then one line per y bin with
//           the x bins across; 3D histograms as one block per z bin, each after a
//           "# z=<k>" line. Ranges are printed with 17 digits so they read back exactly.
//   .nrrd — through Teem: uint64 ("unsigned long long") counts, one NRRD axis per histogram
//           axis, x fastest, with the axis name as label and the range as min/max (cell
//           centring: min and max are the outer bin edges).
// Both write a temporary and rename it into place (volsig::AtomicFile).
#include <teem/nrrd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"

namespace volsig::picture {

namespace {

std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string csv_header(const hist::Histogram& h) {
  static constexpr std::array<char, 3> kNames{'x', 'y', 'z'};
  std::string s = "#";
  for (std::size_t a = 0; a < h.axes.size(); ++a) {
    const auto& ax = h.axes[a];
    s += (a == 0 ? " " : "; ");
    s += std::string(1, kNames[a]) + "=" + quantity_name(ax.quantity) + "[" + exact(ax.min) + "," +
         exact(ax.max) + "] bins=" + std::to_string(ax.bins);
  }
  return s + "\n";
}

void write_csv(const hist::Histogram& h, const std::filesystem::path& path) {
  AtomicFile out(path);
  {
    std::ofstream f(out.temporary(), std::ios::binary);
    if (!f) throw Error(path.string(), "", "cannot open for writing");
    f << csv_header(h);
    const std::size_t nx = static_cast<std::size_t>(h.axes[0].bins);
    const std::size_t ny = h.axes.size() > 1 ? static_cast<std::size_t>(h.axes[1].bins) : 1;
    const std::size_t nz = h.axes.size() > 2 ? static_cast<std::size_t>(h.axes[2].bins) : 1;
    std::string line;
    for (std::size_t z = 0; z < nz; ++z) {
      if (h.axes.size() > 2) f << "# z=" << z << "\n";
      for (std::size_t y = 0; y < ny; ++y) {
        line.clear();
        for (std::size_t x = 0; x < nx; ++x) {
          if (x > 0) line += ',';
          line += std::to_string(h.counts[x + nx * (y + ny * z)]);
        }
        line += '\n';
        f << line;
      }
    }
    f.flush();
    if (!f) throw Error(path.string(), "", "write failed (disk full?)");
  }
  out.commit();
}

// Teem's error text for `key`, freed as Teem requires.
std::string biff_message(const char* key) {
  char* err = biffGetDone(key);
  std::string s = err != nullptr ? err : "unknown Teem error";
  std::free(err);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

void write_nrrd(const hist::Histogram& h, const std::filesystem::path& path) {
  AtomicFile out(path);
  const unsigned dim = static_cast<unsigned>(h.axes.size());
  std::array<std::size_t, 3> sizes{};
  std::array<double, 3> mins{}, maxs{};
  std::array<int, 3> centers{};
  std::array<const char*, 3> labels{};
  for (unsigned a = 0; a < dim; ++a) {
    sizes[a] = static_cast<std::size_t>(h.axes[a].bins);
    mins[a] = h.axes[a].min;
    maxs[a] = h.axes[a].max;
    centers[a] = nrrdCenterCell;
    labels[a] = quantity_name(h.axes[a].quantity);
  }
  Nrrd* nrrd = nrrdNew();
  // nrrdWrap takes a non-const pointer, but nrrdSave only reads through it.
  void* data = const_cast<std::uint64_t*>(h.counts.data());
  std::string err;
  if (nrrdWrap_nva(nrrd, data, nrrdTypeULLong, dim, sizes.data()) != 0) {
    err = biff_message(NRRD);
  } else {
    nrrdAxisInfoSet_nva(nrrd, nrrdAxisInfoMin, mins.data());
    nrrdAxisInfoSet_nva(nrrd, nrrdAxisInfoMax, maxs.data());
    nrrdAxisInfoSet_nva(nrrd, nrrdAxisInfoCenter, centers.data());
    nrrdAxisInfoSet_nva(nrrd, nrrdAxisInfoLabel, labels.data());
    if (nrrdSave(out.temporary().c_str(), nrrd, nullptr) != 0) err = biff_message(NRRD);
  }
  nrrdNix(nrrd);  // the counts stay ours
  if (!err.empty()) throw Error(path.string(), "", "NRRD write failed: " + err);
  out.commit();
}

}  // namespace

void write_counts(const hist::Histogram& h, const std::filesystem::path& path) {
  if (h.axes.empty() || h.axes.size() > 3)
    throw Error(path.string(), "", "a histogram needs 1 to 3 axes");
  std::size_t nbins = 1;
  for (const auto& a : h.axes) nbins *= static_cast<std::size_t>(std::max(a.bins, 0));
  if (nbins != h.counts.size())
    throw Error(path.string(), "", "histogram counts do not match its axes");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".csv") return write_csv(h, path);
  if (ext == ".nrrd") return write_nrrd(h, path);
  throw Error(path.string(), "", "unknown counts format '" + ext + "' (use .csv or .nrrd)");
}

}  // namespace volsig::picture

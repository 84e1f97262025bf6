// SPDX-License-Identifier: MIT
// ParaView .pvd collections: <VTKFile type="Collection"><Collection><DataSet timestep=
// file=/>…: one step per DataSet, sorted by timestep, every file read by the readers
// above. A time series shares one geometry, so every step must match the first.
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "io/formats.hpp"
#include "io/vtk/vtk_capture.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

struct Entry {
  double time = 0;
  fs::path file;
  std::size_t order = 0;  // position in the .pvd, to keep equal-time entries stable
};

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

Dataset read_step(const fs::path& p, const ReadOptions& options) {
  const std::string e = lower_ext(p);
  if (e == ".vti") return read_vti(p, options);
  if (e == ".vtu") return read_vtu(p, options);
  if (e == ".vts") return read_vts(p, options);
  if (e == ".vtk") return read_vtk_legacy(p, options);
  throw Error(p.string(), "file", "unsupported step format \"" + e +
                                      "\" in a .pvd: expected .vti, .vtu, .vts or .vtk");
}

bool close(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
}

// Empty when `d` has the same geometry as `first`, else what differs.
std::string geometry_difference(const Dataset& first, const Dataset& d) {
  if (first.kind() != d.kind())
    return std::string("is ") + kind_name(d.kind()) + ", the first step is " +
           kind_name(first.kind());
  if (first.structured()) {
    const GridGeometry &a = first.grid(), &b = d.grid();
    if (a.dims != b.dims)
      return "dims " + std::to_string(b.dims[0]) + "×" + std::to_string(b.dims[1]) + "×" +
             std::to_string(b.dims[2]) + " differ from the first step's " +
             std::to_string(a.dims[0]) + "×" + std::to_string(a.dims[1]) + "×" +
             std::to_string(a.dims[2]);
    for (int i = 0; i < 3; ++i) {
      if (!close(a.spacing[static_cast<std::size_t>(i)], b.spacing[static_cast<std::size_t>(i)]))
        return "spacing differs from the first step's";
      if (!close(a.origin[static_cast<std::size_t>(i)], b.origin[static_cast<std::size_t>(i)]))
        return "origin differs from the first step's";
    }
    return {};
  }
  const TetMesh &a = first.mesh(), &b = d.mesh();
  if (a.points.size() != b.points.size() || a.tets.size() != b.tets.size())
    return std::to_string(b.points.size()) + " points and " + std::to_string(b.tets.size()) +
           " tets differ from the first step's " + std::to_string(a.points.size()) + " and " +
           std::to_string(a.tets.size());
  return {};
}

}  // namespace

Dataset read_pvd(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  require_nonempty_file(file);
  std::vector<Entry> entries;
  {
    VtkCapture capture(file, "");
    auto parser = vtkSmartPointer<vtkXMLDataParser>::New();
    capture.watch(parser);
    parser->SetFileName(file.c_str());
    if (parser->Parse() == 0 || capture.failed()) capture.fail("not a valid XML file");
    vtkXMLDataElement* root = parser->GetRootElement();
    if (root == nullptr || std::string(root->GetName()) != "VTKFile" ||
        root->GetAttribute("type") == nullptr ||
        std::string(root->GetAttribute("type")) != "Collection")
      throw Error(file, "VTKFile", "expected <VTKFile type=\"Collection\">");
    vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
    if (collection == nullptr) throw Error(file, "Collection", "missing <Collection> element");
    const fs::path folder = path.parent_path();
    for (int i = 0; i < collection->GetNumberOfNestedElements(); ++i) {
      vtkXMLDataElement* e = collection->GetNestedElement(i);
      if (std::string(e->GetName()) != "DataSet") continue;
      const char* f = e->GetAttribute("file");
      if (f == nullptr || *f == '\0')
        throw Error(file, "DataSet", "entry " + std::to_string(i) + " has no file= attribute");
      Entry entry;
      entry.order = entries.size();
      entry.time = static_cast<double>(entries.size());
      if (const char* t = e->GetAttribute("timestep")) {
        char* end = nullptr;
        entry.time = std::strtod(t, &end);
        if (end == t || !std::isfinite(entry.time))
          throw Error(file, "timestep", std::string("expected a number, got \"") + t + "\"");
      }
      const fs::path rel(f);
      entry.file = rel.is_absolute() ? rel : folder / rel;
      entries.push_back(std::move(entry));
    }
  }
  if (entries.empty()) throw Error(file, "Collection", "lists no DataSet entries");
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.time < b.time; });
  for (std::size_t i = 1; i < entries.size(); ++i)
    if (entries[i].time == entries[i - 1].time)
      throw Error(file, "timestep",
                  "two DataSet entries share timestep " + std::to_string(entries[i].time) +
                      " (" + entries[i - 1].file.string() + ", " + entries[i].file.string() +
                      "): multi-part collections are not supported");

  Dataset result = read_step(entries[0].file, options);
  result.source = file;
  result.steps.front().time = entries[0].time;
  for (std::size_t i = 1; i < entries.size(); ++i) {
    Dataset d = read_step(entries[i].file, options);
    const std::string diff = geometry_difference(result, d);
    if (!diff.empty()) throw Error(entries[i].file.string(), "geometry", diff);
    ScalarField f = std::move(d.steps.front());
    f.time = entries[i].time;
    result.steps.push_back(std::move(f));
  }
  return result;
}

}  // namespace volsig::io::detail

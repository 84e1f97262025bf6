// SPDX-License-Identifier: MIT
// Time series (METHODS.md §1, §6): several files, one geometry, new scalars per step.
// Each file is read with io::read; its geometry must equal the first file's, since the
// coefficient of variation over time compares a sample with itself across steps.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <new>
#include <string>

#include "io/formats.hpp"
#include "volsig/error.hpp"
#include "volsig/read_cancel.hpp"
#include "volsig/io.hpp"

namespace volsig::io {

namespace {

namespace fs = std::filesystem;

// Coordinates are compared with a tolerance relative to the data's extent: the same grid
// written through different text formats may differ in the last digits.
bool close(double a, double b, double scale) {
  return std::abs(a - b) <= 1e-9 * std::max({1.0, scale, std::abs(a), std::abs(b)});
}

std::string vec_text(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g", v[0], v[1], v[2]);
  return buf;
}

// Throws naming `file` when `other` does not have `first`'s geometry.
void check_same_geometry(const Dataset& first, const Dataset& other, const std::string& file,
                         const std::string& first_file) {
  const std::string vs = " (the first file, " + first_file + ", has ";
  if (first.kind() != other.kind())
    throw Error(file, "geometry",
                std::string("is ") + kind_name(other.kind()) + vs + kind_name(first.kind()) +
                    " data): a series needs one geometry");
  if (first.structured()) {
    const GridGeometry &a = first.grid(), &b = other.grid();
    if (a.dims != b.dims)
      throw Error(file, "dims",
                  "are " + std::to_string(b.dims[0]) + "×" + std::to_string(b.dims[1]) + "×" +
                      std::to_string(b.dims[2]) + vs + std::to_string(a.dims[0]) + "×" +
                      std::to_string(a.dims[1]) + "×" + std::to_string(a.dims[2]) + ")");
    for (int i = 0; i < 3; ++i)
      if (!close(a.spacing[i], b.spacing[i], 0))
        throw Error(file, "spacing", "is " + vec_text(b.spacing) + vs + vec_text(a.spacing) + ")");
    const double extent =
        std::max({a.spacing[0] * static_cast<double>(a.dims[0]),
                  a.spacing[1] * static_cast<double>(a.dims[1]),
                  a.spacing[2] * static_cast<double>(a.dims[2])});
    for (int i = 0; i < 3; ++i)
      if (!close(a.origin[i], b.origin[i], extent))
        throw Error(file, "origin", "is " + vec_text(b.origin) + vs + vec_text(a.origin) + ")");
    for (int i = 0; i < 9; ++i)
      if (!close(a.direction[i], b.direction[i], 0))
        throw Error(file, "direction", "differs from the first file's (" + first_file + ")");
    return;
  }
  const TetMesh &a = first.mesh(), &b = other.mesh();
  if (a.points.size() != b.points.size() || a.tets.size() != b.tets.size())
    throw Error(file, "geometry",
                "has " + std::to_string(b.points.size()) + " points and " +
                    std::to_string(b.tets.size()) + " tetrahedra" + vs +
                    std::to_string(a.points.size()) + " and " + std::to_string(a.tets.size()) +
                    ")");
  const auto box = first.bounds();
  const double extent = std::max({box[1] - box[0], box[3] - box[2], box[5] - box[4]});
  for (std::size_t i = 0; i < a.points.size(); ++i)
    for (int c = 0; c < 3; ++c)
      if (!close(a.points[i][c], b.points[i][c], extent))
        throw Error(file, "points",
                    "point " + std::to_string(i) + " is at " + vec_text(b.points[i]) +
                        vs + vec_text(a.points[i]) + " there)");
  for (std::size_t t = 0; t < a.tets.size(); ++t)
    if (a.tets[t] != b.tets[t])
      throw Error(file, "cells",
                  "tetrahedron " + std::to_string(t) + " differs from the first file's (" +
                      first_file + ")");
}

}  // namespace

Dataset read_series(const std::vector<fs::path>& files, const ReadOptions& given) {
  if (files.empty()) throw Error("", "files", "expected at least one file for a time series");
  // One limit for the whole series, fixed before the first read (the available memory
  // shrinks as the steps arrive).
  ReadOptions options = given;
  options.max_samples = sample_limit(given);
  options.max_memory = memory_limit(given);  // resolved once: the reads below keep it
  Dataset series = read(files.front(), options);
  const std::string first_file = files.front().string();
  // Every file holds at least as many samples as the first's geometry: refuse a series
  // that cannot fit before reading the rest of it.
  const std::uint64_t per_step = series.sample_count();
  const std::uint64_t steps_at_least = series.steps.size() + (files.size() - 1);
  if (per_step != 0 && steps_at_least > options.max_samples / per_step)
    throw Error(first_file, "steps",
                "the series of " + std::to_string(files.size()) + " files holds at least " +
                    std::to_string(steps_at_least) + " steps of " + std::to_string(per_step) +
                    " samples, more than the limit of " + std::to_string(options.max_samples) +
                    " samples (--max-memory sets it, by default the available memory): "
                    "refused before reading the rest");
  std::uint64_t held = per_step * series.steps.size();
  for (std::size_t i = 1; i < files.size(); ++i) {
    check_read_cancelled();
    Dataset d = read(files[i], options);
    held += per_step * d.steps.size();
    if (held > options.max_samples)
      throw Error(files[i].string(), "steps",
                  "the series now holds " + std::to_string(held) + " samples, more than the limit of " +
                      std::to_string(options.max_samples) + " (--max-memory sets it)");
    check_same_geometry(series, d, files[i].string(), first_file);
    for (ScalarField& s : d.steps) series.steps.push_back(std::move(s));
  }
  // A file "carries a time" when any step has a non-zero one (.pvd timesteps, VTK
  // TimeValue); otherwise the times are the step indices.
  const bool carried = std::any_of(series.steps.begin(), series.steps.end(),
                                   [](const ScalarField& s) { return s.time != 0.0; });
  if (!carried)
    for (std::size_t i = 0; i < series.steps.size(); ++i)
      series.steps[i].time = static_cast<double>(i);
  series.source = first_file;
  series.validate();
  return series;
}

Dataset read_inputs(const std::vector<std::string>& inputs, const ReadOptions& given) {
  if (inputs.empty()) throw Error("", "inputs", "expected an input file");
  ReadOptions options = given;
  options.max_samples = sample_limit(given);
  options.max_memory = memory_limit(given);  // resolved once: the reads below keep it
  if (inputs.size() > 1) {
    std::vector<fs::path> files(inputs.begin(), inputs.end());
    // Several DICOM files are the slices of one volume, not a time series.
    if (std::all_of(files.begin(), files.end(), [](const fs::path& f) {
          std::error_code ec;
          return fs::is_regular_file(f, ec) && detail::is_dicom_file(f);
        })) {
      try {
        Dataset data = detail::read_dicom(files, files.front().string(), options);
        data.source = files.front().parent_path().string();
        data.validate();
        return data;
      } catch (const std::bad_alloc&) {
        throw Error(files.front().string(), "", "out of memory while reading");
      }
    }
    return read_series(files, options);
  }
  const std::string& one = inputs.front();
  if (one.find('%') != std::string::npos && !fs::exists(one)) return read_series(expand_pattern(one), options);
  return read(one, options);
}

std::vector<fs::path> expand_pattern(const std::string& pattern) {
  // Exactly one integer conversion: %d, %Nd or %0Nd ("%%" is a literal percent).
  std::string prefix, suffix;
  int conversions = 0, width = 0;
  bool zero_pad = false;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    std::string& out = conversions == 0 ? prefix : suffix;
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    const bool zero = j < pattern.size() && pattern[j] == '0';
    if (zero) ++j;
    int w = 0;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) && w < 100)
      w = w * 10 + (pattern[j++] - '0');
    if (j >= pattern.size() || pattern[j] != 'd' || w >= 100)
      throw Error(pattern, "pattern",
                  "expected one integer conversion (%d, %3d or %03d), got \"" +
                      pattern.substr(i, std::min(j + 1, pattern.size()) - i) + "\"");
    ++conversions;
    zero_pad = zero;
    width = w;
    i = j;
  }
  if (conversions != 1)
    throw Error(pattern, "pattern",
                "expected exactly one integer conversion (%d, %3d or %03d), found " +
                    std::to_string(conversions));
  auto name = [&](long long index) {
    std::string digits = std::to_string(index);
    if (static_cast<int>(digits.size()) < width)
      digits.insert(0, static_cast<std::size_t>(width) - digits.size(), zero_pad ? '0' : ' ');
    return fs::path(prefix + digits + suffix);
  };
  std::error_code ec;
  long long index = 0;
  if (!fs::is_regular_file(name(0), ec)) {
    index = 1;
    if (!fs::is_regular_file(name(1), ec))
      throw Error(pattern, "pattern",
                  "no file matches (tried " + name(0).string() + " and " + name(1).string() + ")");
  }
  std::vector<fs::path> files;
  for (; fs::is_regular_file(name(index), ec); ++index) files.push_back(name(index));
  return files;
}

}  // namespace volsig::io

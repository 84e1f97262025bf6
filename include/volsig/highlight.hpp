// SPDX-License-Identifier: MIT
#pragma once
// Histogram ↔ space linking (METHODS.md §11, the source work's feature viewer): the samples
// that fall in a region of the value × |∇f| histogram, drawn at their 3D positions over a
// rendering in their own colour and opacity.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "volsig/camera.hpp"
#include "volsig/dataset.hpp"
#include "volsig/render.hpp"

namespace volsig::render {

// A value range × |∇f| range (either may be open: -inf/inf), or a polygon over
// (value, |∇f|) (at least 3 vertices; even–odd rule).
struct Region {
  double value_min = -INFINITY, value_max = INFINITY;
  double gradmag_min = -INFINITY, gradmag_max = INFINITY;
  std::vector<std::array<double, 2>> polygon;  // when not empty, used instead of the ranges
  bool contains(double value, double gradmag) const;
};
// "value=0.4:0.6,gradmag=10:inf" (either part may be left out; "inf", "-inf" allowed) or
// "polygon=v:g;v:g;v:g…". Throws volsig::Error(field = option) on bad text.
Region parse_region(const std::string& text, const std::string& option = "--highlight");

// Indices of the samples in the region (needs channels.value and, unless the region leaves
// |∇f| open, channels.gradmag).
std::vector<std::size_t> select_samples(const SampleChannels& channels, const Region& region);
// World positions of samples (grid nodes or mesh vertices) of a dataset.
std::vector<Vec3> sample_positions(const Dataset& data, const std::vector<std::size_t>& samples);

struct HighlightStyle {
  std::array<float, 3> colour{1.0f, 0.25f, 0.1f};
  float opacity = 0.8f;  // 0: invisible, 1: opaque
  int radius = 1;        // pixels (a disc of this radius around each projected sample)
};
// Blends each projected sample over the image: C ← (1 − o)·C + o·colour, A ← A + (1 − A)·o.
// Samples behind the eye or outside the image are left out. Returns how many were drawn.
std::size_t draw_highlight(RgbaFloatImage& image, const View& view, const std::vector<Vec3>& positions,
                           const HighlightStyle& style);

}  // namespace volsig::render

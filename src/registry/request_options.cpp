// SPDX-License-Identifier: MIT
#include "volsig/request_options.hpp"

#include <sstream>

#include "volsig/error.hpp"
#include "volsig/registry.hpp"
#include "volsig/session.hpp"
#include "volsig/statistics.hpp"

namespace volsig::registry {

namespace {

template <class T>
std::string text_of(const T& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::vector<RequestOption> build() {
  const stats::EstimatorOptions e;
  const stats::HistogramRequest h;
  const RenderRequest r;
  const std::string bins = text_of(h.bins_x) + "x" + text_of(h.bins_y);
  return {
      // What is read.
      {"array", "--array", "Scalar array by name", "the first scalar array"},
      {"q_file", "--q", "PLOT3D solution (.q) file for a PLOT3D grid (.xyz/.bin)", ""},
      {"max_memory", "--max-memory",
       "Memory a read may fill (bytes, or 512M, 8G, ...): a file whose sizes need more is refused before allocating",
       "the available memory"},
      // The histogram's axes.
      {"x", "--x", "x axis: value, gradmag, d2 or cov", quantity_name(h.x)},
      {"y", "--y", "y axis: gradmag, d2, cov, time or none (a 1D histogram)", quantity_name(*h.y)},
      {"z", "--z", "z axis: d2, with y gradmag, for the histogram volume", "none"},
      {"bins", "--bins", "Bins per axis (at most 1024)", bins},
      {"range_x", "--range-x", "x range: auto (the data's; a |∇f| or f'' axis ends before a vanishing tail), exact, a:b, or percentiles pLO:pHI", "auto"},
      {"range_y", "--range-y", "y range: auto (the data's; a |∇f| or f'' axis ends before a vanishing tail), exact, a:b, or percentiles pLO:pHI", "auto"},
      {"range_z", "--range-z", "z range: auto (the data's; a |∇f| or f'' axis ends before a vanishing tail), exact, a:b, or percentiles pLO:pHI", "auto"},
      // How the statistics are estimated (METHODS.md §2–§4).
      {"gradient", "--gradient",
       "Gradient estimator: " + choice_list("gradient") + " (default: " +
           std::string(deriv::gradient_name(deriv::GridDerivativeOptions{}.gradient)) + " on grids, " +
           std::string(deriv::gradient_name(deriv::MeshDerivativeOptions{}.gradient)) + " on meshes)",
       ""},
      {"second", "--d2", "f'' estimator: " + choice_list("second-derivative"),
       std::string(deriv::second_derivative_name(e.second))},
      {"k", "--k", "Mesh neighbourhood size (k nearest neighbours), also the mesh smoothing's", text_of(e.k)},
      {"neighbourhood", "--neighbourhood", "Mesh neighbourhood: " + choice_list("neighbourhood"),
       std::string(deriv::neighbourhood_name(e.neighbourhood))},
      {"smooth", "--smooth", "Levels of Gaussian smoothing first (docs/METHODS.md §3)", text_of(e.smooth_levels)},
      {"outlier", "--outlier",
       "Drop samples with | |∇f| − mean | > N standard deviations (METHODS.md §4; the source used 10)", "off"},
      {"levels", "--levels", "Times the smoothing filter is applied (docs/METHODS.md §3)", ""},
      {"step", "--time", "Time step index", "0"},
      {"all_steps", "--all-steps", "Pool the samples of every time step", "off"},
      // The render.
      {"node", "--node", "TF, ensemble or 'timeline' to draw", "the document's output"},
      {"azimuth", "--azimuth", "Camera degrees about +z (0 looks along +y)", text_of(r.camera.azimuth)},
      {"elevation", "--elevation", "Camera degrees above the horizontal", text_of(r.camera.elevation)},
      {"zoom", "--zoom", "Camera zoom: > 1 moves closer", text_of(r.camera.zoom)},
      {"orthographic", "--orthographic", "Parallel projection", r.camera.orthographic ? "on" : "off"},
      {"width", "--size", "Image width in pixels", text_of(r.camera.width)},
      {"height", "--size", "Image height in pixels", text_of(r.camera.height)},
      {"shading", "--shading", "Blinn–Phong shading from the gradient", r.shading ? "on" : "off"},
      {"jitter", "--jitter", "Grids: start each pixel's samples a fixed fraction of a step in, so no wood-grain rings show", r.jitter ? "on" : "off"},
      {"step_length", "--step", "Ray step in voxels (grids) or mean edges (meshes)", text_of(r.step_length)},
      {"time", "--time", "Time of the TF's timeline; the series step nearest it is drawn", ""},
      {"threads", "--threads", "Threads (0: all)", text_of(r.threads)},
      {"table_size", "--table-size", "Entries per TF table axis (0: the space's bins)", text_of(r.table_size)},
  };
}

[[noreturn]] void unknown(std::string_view text, std::string_view field, std::string_view category) {
  throw Error("", std::string(field),
              "expected " + choice_list(category) + ", got '" + std::string(text) + "'");
}

}  // namespace

const std::vector<RequestOption>& request_options() {
  static const std::vector<RequestOption> options = build();
  return options;
}

const RequestOption& request_option(std::string_view name) {
  for (const RequestOption& o : request_options())
    if (o.name == name) return o;
  throw Error("", "registry/options", "no request option '" + std::string(name) + "'");
}

std::string summary(std::string_view name) { return request_option(name).summary; }

deriv::Gradient gradient_named(std::string_view text, std::string_view field) {
  const auto g = deriv::parse_gradient(text);
  if (!g) unknown(text, field, "gradient");
  return *g;
}

deriv::SecondDerivative second_derivative_named(std::string_view text, std::string_view field) {
  const auto s = deriv::parse_second_derivative(text);
  if (!s) unknown(text, field, "second-derivative");
  return *s;
}

deriv::NeighbourhoodKind neighbourhood_named(std::string_view text, std::string_view field) {
  const auto n = deriv::parse_neighbourhood(text);
  if (!n) unknown(text, field, "neighbourhood");
  return *n;
}

Quantity quantity_named(std::string_view text, std::string_view field) {
  const auto q = parse_quantity(text);
  if (!q)
    throw Error("", std::string(field), "expected value, gradmag, d2, cov or time, got '" + std::string(text) + "'");
  return *q;
}

}  // namespace volsig::registry

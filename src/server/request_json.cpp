// SPDX-License-Identifier: MIT
// JSON bodies → library requests, with JSON paths in every error (docs/SERVER.md).
#include "request_json.hpp"

#include <cmath>

#include "hub.hpp"
#include "volsig/camera.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/error.hpp"
#include "volsig/json_limits.hpp"
#include "volsig/neighbours.hpp"
#include "volsig/request_options.hpp"

namespace volsig::server::detail {

namespace {

[[noreturn]] void bad(const std::string& path, const std::string& message) {
  throw Error("", path, message);
}

std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

double finite_number(const json& v, const std::string& path) {
  if (!v.is_number()) bad(path, "must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) bad(path, "must be finite");
  return d;
}

const json* array_member(const json& j, const std::string& key) {
  const json* m = member(j, key);
  if (m == nullptr || m->is_null()) return nullptr;
  if (!m->is_array()) bad(key, "must be an array");
  return m;
}

}  // namespace

json parse_object(const std::string& text) {
  check_json_limits(text, "", "", kMaxBodyBytes);
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) throw Error("", "", "the body is not valid JSON");
  if (!j.is_object()) throw Error("", "", "expected a JSON object");
  return j;
}

WsMessage read_ws_message(const std::string& text, std::size_t max_bytes) {
  WsMessage m;
  try {
    check_json_limits(text, "", "", max_bytes);
  } catch (const Error& e) {
    m.error = e.detail();
    return m;
  }
  m.body = json::parse(text, nullptr, false);
  if (m.body.is_discarded() || !m.body.is_object()) {
    m.body = nullptr;
    m.error = "the message is not a JSON object";
    return m;
  }
  if (const auto it = m.body.find("id"); it != m.body.end()) m.id = *it;
  const auto type = m.body.find("type");
  if (type == m.body.end() || !type->is_string()) {
    m.error = "the message needs a string 'type'", m.field = "type";
    return m;
  }
  const std::string t = type->get<std::string>();
  if (t != "render" && t != "histogram" && t != "cancel" && t != "edit") {
    m.error = "unknown message type '" + t + "': expected render, histogram, cancel or edit", m.field = "type";
    return m;
  }
  m.type = t;
  return m;
}

std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

const json* member(const json& object, const std::string& key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

double number_member(const json& object, const std::string& path, const std::string& key,
                     double fallback) {
  const json* m = member(object, key);
  return m == nullptr ? fallback : finite_number(*m, join_path(path, key));
}

long long integer_member(const json& object, const std::string& path, const std::string& key,
                         long long fallback, long long min, long long max) {
  const json* m = member(object, key);
  if (m == nullptr) return fallback;
  const std::string p = join_path(path, key);
  if (!m->is_number_integer() && !(m->is_number_float() && std::floor(m->get<double>()) == m->get<double>()))
    bad(p, "must be an integer");
  const double d = m->get<double>();
  if (d < static_cast<double>(min) || d > static_cast<double>(max))
    bad(p, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return static_cast<long long>(d);
}

bool bool_member(const json& object, const std::string& path, const std::string& key, bool fallback) {
  const json* m = member(object, key);
  if (m == nullptr) return fallback;
  if (!m->is_boolean()) bad(join_path(path, key), "must be true or false");
  return m->get<bool>();
}

std::string string_member(const json& object, const std::string& path, const std::string& key,
                          const std::string& fallback) {
  const json* m = member(object, key);
  if (m == nullptr) return fallback;
  if (!m->is_string()) bad(join_path(path, key), "must be a string");
  return m->get<std::string>();
}

std::string required_string(const json& object, const std::string& path, const std::string& key) {
  if (member(object, key) == nullptr) bad(join_path(path, key), "is required");
  return string_member(object, path, key, {});
}

stats::EstimatorOptions estimator_from_json(const json& j, stats::EstimatorOptions e,
                                            const Dataset& data) {
  if (const json* g = member(j, "gradient")) {
    if (g->is_null()) {
      e.gradient.reset();
    } else {
      if (!g->is_string()) bad("gradient", "must be a string or null");
      e.gradient = registry::gradient_named(g->get<std::string>(), "gradient");
    }
  }
  if (member(j, "second") != nullptr) {
    e.second = registry::second_derivative_named(string_member(j, "", "second", {}), "second");
  }
  e.k = static_cast<std::size_t>(integer_member(j, "", "k", static_cast<long long>(e.k),
                                                static_cast<long long>(stats::kMinNeighbours),
                                                static_cast<long long>(stats::kMaxNeighbours)));
  if (member(j, "neighbourhood") != nullptr) {
    e.neighbourhood = registry::neighbourhood_named(string_member(j, "", "neighbourhood", {}), "neighbourhood");
  }
  e.smooth_levels = static_cast<int>(integer_member(j, "", "smooth", e.smooth_levels, 0,
                                                    stats::kMaxSmoothLevels));
  if (const json* o = member(j, "outlier")) {
    if (o->is_null() || (o->is_boolean() && !o->get<bool>())) e.outlier_sigmas.reset();
    else e.outlier_sigmas = finite_number(*o, "outlier");
  }
  try {
    e.validate(data);
  } catch (const Error& err) {
    // The library names fields "estimator/k": the API's paths are the members.
    std::string field = err.field();
    if (field.rfind("estimator/", 0) == 0) field = field.substr(10);
    throw Error("", field, err.detail());
  }
  return e;
}

json estimator_to_json(const stats::EstimatorOptions& e, const Dataset& data) {
  return json{{"gradient", e.gradient ? json(std::string(deriv::gradient_name(*e.gradient))) : json(nullptr)},
              {"gradient_used", std::string(deriv::gradient_name(e.gradient_for(data)))},
              {"second", std::string(deriv::second_derivative_name(e.second))},
              {"k", e.k},
              {"neighbourhood", std::string(deriv::neighbourhood_name(e.neighbourhood))},
              {"smooth", e.smooth_levels},
              {"outlier", e.outlier_sigmas ? json(*e.outlier_sigmas) : json(nullptr)}};
}

stats::HistogramRequest histogram_from_json(const json& j, const stats::EstimatorOptions& estimator,
                                            const Dataset& data) {
  stats::HistogramRequest r;
  r.estimator = estimator;
  const json* q = array_member(j, "quantities");
  if (q == nullptr) bad("quantities", "is required: 1 to 3 of value, gradmag, d2, cov, time");
  if (q->empty() || q->size() > 3) bad("quantities", "must hold 1 to 3 quantities");
  std::vector<Quantity> quantities;
  for (std::size_t i = 0; i < q->size(); ++i) {
    const json& v = (*q)[i];
    if (!v.is_string()) bad(index_path("quantities", i), "must be a string");
    const auto parsed = parse_quantity(v.get<std::string>());
    if (!parsed) bad(index_path("quantities", i), "expected value, gradmag, d2, cov or time");
    quantities.push_back(*parsed);
  }
  r.x = quantities[0];
  r.y = quantities.size() > 1 ? std::optional<Quantity>(quantities[1]) : std::nullopt;
  r.z = quantities.size() > 2 ? std::optional<Quantity>(quantities[2]) : std::nullopt;

  int* bins[3] = {&r.bins_x, &r.bins_y, &r.bins_z};
  hist::RangeSpec* ranges[3] = {&r.range_x, &r.range_y, &r.range_z};
  if (const json* b = array_member(j, "bins")) {
    if (b->size() != quantities.size()) bad("bins", "must hold one count per quantity");
    for (std::size_t i = 0; i < b->size(); ++i) {
      const json& v = (*b)[i];
      if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > hist::kMaxBins)
        bad(index_path("bins", i), "must be an integer in [1, " + std::to_string(hist::kMaxBins) + "]");
      *bins[i] = v.get<int>();
    }
  } else {
    r.bins_x = 256;
    r.bins_y = 128;
    r.bins_z = 64;
  }
  const auto read_pairs = [&](const char* key, hist::RangeSpec::Kind kind) {
    const json* a = array_member(j, key);
    if (a == nullptr) return;
    if (a->size() != quantities.size()) bad(key, "must hold one entry (null or [a, b]) per quantity");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const json& v = (*a)[i];
      const std::string p = index_path(key, i);
      if (v.is_null()) continue;
      if (!v.is_array() || v.size() != 2) bad(p, "must be null or [a, b]");
      const double lo = finite_number(v[0], p + "[0]"), hi = finite_number(v[1], p + "[1]");
      if (!(lo < hi)) bad(p, "must have a < b");
      if (kind == hist::RangeSpec::Kind::percentile && (lo < 0 || hi > 100))
        bad(p, "percentiles must lie in [0, 100]");
      *ranges[i] = {.kind = kind, .a = lo, .b = hi};
    }
  };
  read_pairs("ranges", hist::RangeSpec::Kind::given);
  read_pairs("percentile", hist::RangeSpec::Kind::percentile);
  // "exact": [false, true]: the data's whole range on those axes, with no tail cut.
  if (const json* e = array_member(j, "exact")) {
    if (e->size() != quantities.size()) bad("exact", "must hold one boolean per quantity");
    for (std::size_t i = 0; i < e->size(); ++i) {
      const json& v = (*e)[i];
      if (!v.is_boolean()) bad(index_path("exact", i), "must be true or false");
      if (!v.get<bool>()) continue;
      if (ranges[i]->kind != hist::RangeSpec::Kind::automatic)
        bad(index_path("exact", i), "cannot go with a given or percentile range");
      *ranges[i] = {.kind = hist::RangeSpec::Kind::exact};
    }
  }
  const long long steps = static_cast<long long>(data.steps.size());
  if (member(j, "step") != nullptr)
    r.time_step = static_cast<std::size_t>(integer_member(j, "", "step", 0, 0, steps - 1));
  r.all_steps = bool_member(j, "", "all_steps", false);
  try {
    r.validate(data);
  } catch (const Error& err) {
    throw Error("", err.field(), err.detail());
  }
  return r;
}

RenderSpec render_from_json(const json& j, const Dataset& data) {
  RenderSpec spec;
  RenderRequest& r = spec.request;
  render::Camera& c = r.camera;
  if (const json* cam = member(j, "camera")) {
    if (!cam->is_object()) bad("camera", "must be an object");
    c.azimuth = number_member(*cam, "camera", "azimuth", c.azimuth);
    c.elevation = number_member(*cam, "camera", "elevation", c.elevation);
    if (!(std::abs(c.elevation) < 90)) bad("camera.elevation", "must lie in (-90, 90)");
    c.zoom = number_member(*cam, "camera", "zoom", c.zoom);
    if (!(c.zoom > 0 && c.zoom <= 1000)) bad("camera.zoom", "must lie in (0, 1000]");
    c.width = static_cast<int>(integer_member(*cam, "camera", "width", 512, 1, 4096));
    c.height = static_cast<int>(integer_member(*cam, "camera", "height", 512, 1, 4096));
    c.orthographic = bool_member(*cam, "camera", "orthographic", false);
    if (const json* pan = member(*cam, "pan")) {
      if (!pan->is_array() || pan->size() != 2) bad("camera.pan", "must be [x, y]");
      const double px = finite_number((*pan)[0], "camera.pan[0]");
      const double py = finite_number((*pan)[1], "camera.pan[1]");
      if (px != 0 || py != 0) {
        // Pan moves the look-at point in the view plane by (x, y) bounding-sphere radii
        // over the zoom, so one unit of pan is the same fraction of the view at any zoom.
        const auto b = data.bounds();
        const Vec3 centre{(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
        const double radius = 0.5 * std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                                               (b[5] - b[4]) * (b[5] - b[4]));
        const render::View view(c, b);
        const double s = radius / c.zoom;
        c.look_at = Vec3{centre[0] + s * (px * view.right()[0] + py * view.up()[0]),
                         centre[1] + s * (px * view.right()[1] + py * view.up()[1]),
                         centre[2] + s * (px * view.right()[2] + py * view.up()[2])};
      }
    }
  }
  spec.quality = string_member(j, "", "quality", "full");
  if (spec.quality != "preview" && spec.quality != "full" && spec.quality != "progressive")
    bad("quality", "expected preview, full or progressive");
  spec.format = string_member(j, "", "format", "");
  if (!spec.format.empty() && spec.format != "png" && spec.format != "jpeg")
    bad("format", "expected png or jpeg");
  r.shading = bool_member(j, "", "shading", true);
  r.jitter = bool_member(j, "", "jitter", true);
  r.step_length = number_member(j, "", "step_length", 0.5);
  if (!(r.step_length >= 0.05 && r.step_length <= 8)) bad("step_length", "must lie in [0.05, 8]");
  r.node = string_member(j, "", "node", "");
  if (member(j, "step") != nullptr)
    r.step = static_cast<std::size_t>(
        integer_member(j, "", "step", 0, 0, static_cast<long long>(data.steps.size()) - 1));
  if (member(j, "time") != nullptr) r.time = number_member(j, "", "time", 0);
  r.preview_subsample = static_cast<int>(integer_member(j, "", "preview_subsample", 4, 2, 8));
  if (r.preview_subsample != 2 && r.preview_subsample != 4 && r.preview_subsample != 8)
    bad("preview_subsample", "must be 2, 4 or 8");
  return spec;
}

}  // namespace volsig::server::detail

// SPDX-License-Identifier: MIT
#pragma once
// The API's JSON bodies read into library requests (docs/SERVER.md). Every problem is a
// volsig::Error whose field is the JSON path of the member ("camera.width",
// "patch[0].op"), which the server answers as 400 {"error", "field"}.
#include <nlohmann/json.hpp>
#include <string>

#include "volsig/session.hpp"

namespace volsig::server::detail {

using json = nlohmann::json;

// Parses a body; volsig::Error(field "") when it is not JSON, or not an object.
json parse_object(const std::string& text);

// Members of an object, type-checked: nullptr / the fallback when absent.
const json* member(const json& object, const std::string& key);
double number_member(const json& object, const std::string& path, const std::string& key, double fallback);
long long integer_member(const json& object, const std::string& path, const std::string& key,
                         long long fallback, long long min, long long max);
bool bool_member(const json& object, const std::string& path, const std::string& key, bool fallback);
std::string string_member(const json& object, const std::string& path, const std::string& key,
                          const std::string& fallback);
std::string required_string(const json& object, const std::string& path, const std::string& key);
std::string join_path(const std::string& path, const std::string& key);

// Estimator settings: the members present change `base` (docs/SERVER.md "Estimator").
stats::EstimatorOptions estimator_from_json(const json& j, stats::EstimatorOptions base,
                                            const Dataset& data);
json estimator_to_json(const stats::EstimatorOptions& e, const Dataset& data);

// A histogram request (docs/SERVER.md "Histogram request"), with the session's estimator.
stats::HistogramRequest histogram_from_json(const json& j, const stats::EstimatorOptions& estimator,
                                            const Dataset& data);

// A render request (docs/SERVER.md "Render request").
struct RenderSpec {
  RenderRequest request;
  std::string quality = "full";  // preview, full, progressive
  std::string format;            // png, jpeg; empty: JPEG for previews, PNG for full frames
};
RenderSpec render_from_json(const json& j, const Dataset& data);

// A WebSocket message as the socket dispatches it (docs/SERVER.md "WebSocket"): a JSON
// object within the limits (at most max_bytes) with a string "type" of render, histogram,
// cancel or edit. For one the socket refuses, `error` and `field` say why and `type` is
// empty; `id` is the message's "id" wherever it has one (null otherwise).
struct WsMessage {
  json body, id;
  std::string type, error, field;
};
WsMessage read_ws_message(const std::string& text, std::size_t max_bytes);

}  // namespace volsig::server::detail

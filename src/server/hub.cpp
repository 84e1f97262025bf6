// SPDX-License-Identifier: MIT
// Access checks, the page's files and the HTTP API routes (docs/SERVER.md).
#include "hub.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>

#include "embedded_files.hpp"
#include "frame_encoding.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/registry.hpp"
#include "volsig/render.hpp"

namespace volsig::server::detail {

namespace fs = std::filesystem;

namespace {

std::string content_type(std::string_view path) {
  const auto ends = [&](std::string_view e) { return path.ends_with(e); };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".js") || ends(".mjs")) return "text/javascript; charset=utf-8";
  if (ends(".json")) return "application/json";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  if (ends(".ico")) return "image/x-icon";
  if (ends(".woff2")) return "font/woff2";
  return "application/octet-stream";
}

// Constant-time comparison: the time taken does not tell how much of a guess was right.
bool same_secret(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

Response download(std::string body, const std::string& type, const std::string& filename) {
  Response r{.status = 200, .content_type = type, .body = std::move(body)};
  r.headers.push_back({"Content-Disposition", "attachment; filename=\"" + filename + "\""});
  return r;
}

}  // namespace

Response json_response(const json& j, unsigned status) {
  return Response{.status = status, .content_type = "application/json", .body = j.dump()};
}

Response error_response(unsigned status, const std::string& message, const std::string& field) {
  return json_response(json{{"error", message}, {"field", field}}, status);
}

std::string url_decode(std::string_view t) {
  std::string out;
  out.reserve(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '+') {
      out.push_back(' ');
    } else if (t[i] == '%' && i + 2 < t.size() && std::isxdigit(static_cast<unsigned char>(t[i + 1])) &&
               std::isxdigit(static_cast<unsigned char>(t[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(std::string(t.substr(i + 1, 2)), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(t[i]);
    }
  }
  return out;
}

std::map<std::string, std::string> parse_query(std::string_view q) {
  std::map<std::string, std::string> out;
  while (!q.empty()) {
    const std::size_t amp = q.find('&');
    const std::string_view part = q.substr(0, amp);
    const std::size_t eq = part.find('=');
    if (!part.empty())
      out[url_decode(part.substr(0, eq))] = eq == std::string_view::npos ? "" : url_decode(part.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    q.remove_prefix(amp + 1);
  }
  return out;
}

std::string request_token(const Request& r) {
  if (const auto it = r.query.find("token"); it != r.query.end()) return it->second;
  if (r.authorization.rfind("Bearer ", 0) == 0) return r.authorization.substr(7);
  std::string_view c = r.cookie;
  while (!c.empty()) {
    const std::size_t semi = c.find(';');
    std::string_view part = c.substr(0, semi);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    if (part.rfind("volsig_token=", 0) == 0) return std::string(part.substr(13));
    if (semi == std::string_view::npos) break;
    c.remove_prefix(semi + 1);
  }
  return {};
}

Hub::Hub(std::string token, std::vector<std::string> allowed_hosts, fs::path web_dir, bool quiet)
    : token_(std::move(token)), allowed_hosts_(std::move(allowed_hosts)), web_dir_(std::move(web_dir)),
      quiet_(quiet) {}

std::optional<Response> Hub::check_access(const Request& r) const {
  // DNS rebinding: a page from another site that resolves its name to 127.0.0.1 still
  // sends its own name in Host, and its origin in Origin.
  const std::string host = lower(r.host);
  if (std::find(allowed_hosts_.begin(), allowed_hosts_.end(), host) == allowed_hosts_.end())
    return error_response(403, "the Host header '" + r.host + "' is not this server's address", "Host");
  if (!r.origin.empty()) {
    const std::string origin = lower(r.origin);
    const bool ok = origin.rfind("http://", 0) == 0 &&
                    std::find(allowed_hosts_.begin(), allowed_hosts_.end(), origin.substr(7)) != allowed_hosts_.end();
    if (!ok) return error_response(403, "requests from the origin '" + r.origin + "' are refused", "Origin");
  }
  const std::string t = request_token(r);
  if (t.empty()) return error_response(401, "the access token is missing: open the URL volsig serve printed", "token");
  if (!same_secret(t, token_)) return error_response(403, "the access token is wrong", "token");
  return std::nullopt;
}

bool Hub::page_request(const Request& r) const { return r.path.rfind("/api/", 0) != 0 && r.path != "/api"; }

Response Hub::page(const Request& r) const {
  if (r.method != "GET" && r.method != "HEAD") return error_response(405, "the page's files take GET only", "method");
  std::string rel = r.path == "/" ? "index.html" : r.path.substr(1);
  if (rel.find("..") != std::string::npos || rel.find('\0') != std::string::npos)
    return error_response(404, "no such file", "path");
  Response out{.status = 200, .content_type = content_type(rel)};
  out.headers.push_back({"Cache-Control", "no-cache"});
  if (!web_dir_.empty()) {
    std::ifstream in(web_dir_ / rel, std::ios::binary);
    if (!in || fs::is_directory(web_dir_ / rel)) return error_response(404, "no such file: " + rel, "path");
    std::ostringstream s;
    s << in.rdbuf();
    out.body = s.str();
    return out;
  }
  for (std::size_t i = 0; i < kEmbeddedFileCount; ++i)
    if (rel == kEmbeddedFiles[i].path) {
      out.body.assign(reinterpret_cast<const char*>(kEmbeddedFiles[i].data), kEmbeddedFiles[i].size);
      return out;
    }
  return error_response(404, "no such file: " + rel, "path");
}

Response Hub::api(const Request& r) {
  Workspace& w = workspace();
  const auto route = [&](const char* method, const char* path) { return r.path == path && r.method == method; };
  const auto known = {"/api/methods", "/api/state", "/api/datasets", "/api/open", "/api/info", "/api/document",
                      "/api/document/file", "/api/estimator", "/api/histogram", "/api/render",
                      "/api/export/paraview", "/api/presets", "/api/presets/thumbnail", "/api/simplify", "/api/ws"};
  const auto body = [&] { return parse_object(r.body); };
  const auto query = [&](const char* key) {
    const auto it = r.query.find(key);
    return it == r.query.end() ? std::string() : it->second;
  };
  if (route("GET", "/api/methods")) return {.body = registry::to_json()};
  if (route("GET", "/api/state")) return json_response(w.state());
  if (route("GET", "/api/datasets")) return json_response(w.datasets());
  if (route("POST", "/api/open")) return json_response(w.open(body()));
  if (route("GET", "/api/info")) return json_response(w.info());
  if (route("GET", "/api/document")) return json_response(w.document_state());
  if (route("POST", "/api/document")) {
    w.operate(body());
    return json_response(w.document_state());
  }
  if (route("GET", "/api/document/file")) {
    std::string name = fs::path(w.dataset()).filename().string();
    return download(w.document_file(), "application/json", name + ".tf.json");
  }
  if (route("POST", "/api/estimator")) return json_response(w.set_estimator(body()));
  if (route("POST", "/api/histogram")) {
    const auto s = w.session();
    const json j = body();
    const auto t0 = std::chrono::steady_clock::now();
    const stats::HistogramResult h = s->histogram(histogram_from_json(j, s->estimator(), s->dataset()));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return {.content_type = "application/octet-stream",
            .body = histogram_message(j.contains("id") ? j["id"] : json(nullptr), h, ms)};
  }
  if (route("POST", "/api/render")) {
    const auto s = w.session();
    RenderSpec spec = render_from_json(body(), s->dataset());
    if (spec.quality == "progressive") throw Error("", "quality", "progressive renders are for the WebSocket");
    spec.request.lane = RenderRequest::kOwnLane;
    const auto t0 = std::chrono::steady_clock::now();
    const Frame f = s->render(spec.request, spec.quality == "preview" ? Quality::preview : Quality::full);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const std::string format = spec.format.empty() ? (spec.quality == "preview" ? "jpeg" : "png") : spec.format;
    const std::vector<std::uint8_t> bytes = encode_frame(f, format);
    Response out{.content_type = format == "png" ? "image/png" : "image/jpeg",
                 .body = std::string(bytes.begin(), bytes.end())};
    out.headers.push_back({"X-Volsig-Frame", json{{"type", "frame"}, {"quality", spec.quality}, {"format", format},
                                                  {"width", f.image.width}, {"height", f.image.height},
                                                  {"revision", f.revision}, {"step", f.step}, {"ms", ms},
                                                  {"samples", f.stats.samples}}.dump()});
    return out;
  }
  if (route("GET", "/api/export/paraview")) {
    const std::string node = query("node");
    return download(w.export_paraview(node), "application/json", (node.empty() ? std::string("volsig") : node) + ".paraview.json");
  }
  if (route("POST", "/api/simplify")) return json_response(w.simplify(body()));
  if (route("GET", "/api/presets")) return json_response(w.presets());
  if (route("POST", "/api/presets")) return json_response(w.save_preset(body()));
  if (route("GET", "/api/presets/thumbnail")) {
    const std::vector<std::uint8_t> png = w.preset_thumbnail(query("name"));
    Response out{.content_type = "image/png", .body = std::string(png.begin(), png.end())};
    out.headers.push_back({"Cache-Control", "max-age=60"});
    return out;
  }
  for (const char* p : known)
    if (r.path == p) return error_response(405, "method " + r.method + " is not allowed on " + r.path, "method");
  return error_response(404, "no such API path: " + r.path, "path");
}

void Hub::join(std::weak_ptr<Socket> s) {
  std::lock_guard lock(sockets_mutex_);
  std::erase_if(sockets_, [](const std::weak_ptr<Socket>& w) { return w.expired(); });
  sockets_.push_back(std::move(s));
}

void Hub::broadcast(const json& message) {
  json m = message;
  std::string text = m.dump();
  if (text.size() > kMaxPushedDocument && m.contains("document")) {
    m.erase("document");
    text = m.dump();
  }
  std::vector<std::shared_ptr<Socket>> live;
  {
    std::lock_guard lock(sockets_mutex_);
    std::erase_if(sockets_, [](const std::weak_ptr<Socket>& w) { return w.expired(); });
    for (const auto& w : sockets_)
      if (auto s = w.lock()) live.push_back(std::move(s));
  }
  for (const auto& s : live) s->send_text(text);
}

std::string histogram_message(const json& id, const stats::HistogramResult& r, double ms) {
  const hist::Histogram& h = r.histogram;
  json axes = json::array();
  for (const hist::Axis& a : h.axes) {
    json axis{{"quantity", quantity_name(a.quantity)}, {"min", a.min}, {"max", a.max}, {"bins", a.bins}};
    if (a.clipped) axis["exact"] = {a.exact_min, a.exact_max};  // the robust rule cut a tail
    axes.push_back(std::move(axis));
  }
  // The samples beyond the last axis, per bin of the others (hist::Histogram::overflow).
  const auto row = [](const std::vector<std::uint64_t>& r) { return r.empty() ? json(nullptr) : json(r); };
  const json header{{"type", "histogram"}, {"id", id}, {"axes", axes}, {"samples", h.samples},
                    {"overflow", row(h.overflow)}, {"underflow", row(h.underflow)},
                    {"out_of_range", h.out_of_range}, {"nonfinite", h.nonfinite}, {"excluded", h.excluded},
                    {"max_count", h.max_count()}, {"gradient", r.gradient}, {"outliers", r.outliers},
                    {"degenerate", r.degenerate}, {"widened", r.widened}, {"ms", ms}};
  std::vector<double> counts(h.counts.begin(), h.counts.end());
  return binary_message(header.dump(), counts.data(), counts.size() * sizeof(double));
}

std::vector<std::uint8_t> encode_frame(const Frame& f, const std::string& format) {
  const Rgb8Image img = render::to_picture(f.image);
  return format == "png" ? picture::encode_png(img) : encode_jpeg(img);
}

std::string frame_message(const json& id, const Frame& f, const std::string& format, double ms,
                          const std::vector<std::uint8_t>& bytes) {
  const json header{{"type", "frame"}, {"id", id}, {"quality", f.quality == Quality::preview ? "preview" : "full"},
                    {"format", format}, {"width", f.image.width}, {"height", f.image.height},
                    {"revision", f.revision}, {"step", f.step}, {"ms", ms}, {"samples", f.stats.samples}};
  return binary_message(header.dump(), bytes.data(), bytes.size());
}

}  // namespace volsig::server::detail

// SPDX-License-Identifier: MIT
#pragma once
// What every connection shares: the workspace, the token and allowed hosts, the worker
// pool, the open WebSockets (for pushing changes to every tab). Beast-free, so the API
// routes compile without it.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "request_json.hpp"
#include "workspace.hpp"

namespace volsig::server::detail {

inline constexpr std::size_t kMaxBodyBytes = 8u << 20;     // HTTP request bodies
inline constexpr std::size_t kMaxMessageBytes = 1u << 20;  // WebSocket messages
inline constexpr std::size_t kMaxHeaderBytes = 16u << 10;
// A change message carries the document when it is at most this long; else the page
// asks GET /api/document (a sampled TF can make a document megabytes long).
inline constexpr std::size_t kMaxPushedDocument = 256u << 10;

// One open WebSocket, as the hub sees it.
class Socket {
 public:
  virtual ~Socket() = default;
  virtual void send_text(std::string text) = 0;  // thread-safe
};

struct Request {
  std::string method;  // "GET", "POST", …
  std::string path;    // decoded, without the query
  std::map<std::string, std::string> query;
  std::string body;
  std::string host, origin, authorization, cookie;
};

struct Response {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

Response json_response(const json& j, unsigned status = 200);
Response error_response(unsigned status, const std::string& message, const std::string& field = {});

class Hub {
 public:
  Hub(std::string token, std::vector<std::string> allowed_hosts, std::filesystem::path web_dir, bool quiet);
  void set_workspace(Workspace* w) { workspace_ = w; }
  Workspace& workspace() { return *workspace_; }
  const std::string& token() const { return token_; }
  bool quiet() const { return quiet_; }
  std::uint64_t next_lane() { return ++lanes_; }

  // 401/403 when the request lacks the token or comes from a foreign host or origin.
  std::optional<Response> check_access(const Request& r) const;
  bool page_request(const Request& r) const;  // not under /api/
  Response page(const Request& r) const;      // the page's files
  Response api(const Request& r);             // runs on a worker thread

  void join(std::weak_ptr<Socket> s);
  void broadcast(const json& message);

 private:
  Workspace* workspace_ = nullptr;
  std::string token_;
  std::vector<std::string> allowed_hosts_;
  std::filesystem::path web_dir_;
  bool quiet_;
  std::atomic<std::uint64_t> lanes_{0};
  std::mutex sockets_mutex_;
  std::vector<std::weak_ptr<Socket>> sockets_;
};

// Splits "a=1&b=x%20y" into decoded pairs.
std::map<std::string, std::string> parse_query(std::string_view query);
std::string url_decode(std::string_view text);
// The token of a request: query, Authorization: Bearer, or the volsig_token cookie.
std::string request_token(const Request& r);

// The histogram and frame messages of docs/SERVER.md.
std::string histogram_message(const json& id, const stats::HistogramResult& h, double ms);
std::string frame_message(const json& id, const Frame& f, const std::string& format, double ms,
                          const std::vector<std::uint8_t>& bytes);
// Encodes a frame: JPEG, or PNG when format is "png".
std::vector<std::uint8_t> encode_frame(const Frame& f, const std::string& format);

}  // namespace volsig::server::detail

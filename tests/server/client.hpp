// SPDX-License-Identifier: MIT
#pragma once
// A small HTTP and WebSocket client for the server's tests (Boost.Beast), talking to
// 127.0.0.1:port as the page does (docs/SERVER.md). Every call is synchronous for the
// test; inside, each runs as asynchronous operations on the client's own io_context with
// a deadline, so a server that never answers fails the test instead of hanging it.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace volsig::test {

using Json = nlohmann::json;

// How long one exchange may take before the client gives up (a hang guard, not a timing
// check: a healthy server answers in milliseconds).
inline constexpr std::chrono::seconds kExchangeLimit{120};

struct HttpResponse {
  int status = 0;                               // 0: the server closed without answering
  std::string body;
  std::map<std::string, std::string> headers;  // names in lower case
  std::string transport_error;                  // what failed when status is 0

  std::string header(const std::string& name) const;  // "" when absent
  Json json() const;                                  // the body parsed (throws if not JSON)
  std::string error_field() const;                    // body's "field" ("<none>" if absent)
};

struct HttpRequest {
  std::string method = "GET";
  std::string target = "/";
  std::string body;
  std::string content_type = "application/json";  // sent when body is not empty
  // Extra header lines. A "Host" here replaces the default 127.0.0.1:port.
  std::vector<std::pair<std::string, std::string>> headers;
  // Send the body in the background while reading the answer, so a server that answers
  // (413) before reading all of it is seen answering rather than as a failed write.
  bool answer_may_precede_body = false;
};

// One HTTP request per connection (Connection: close), as simple as a test needs.
class HttpClient {
 public:
  HttpClient(std::uint16_t port, std::string token) : port_(port), token_(std::move(token)) {}

  std::uint16_t port() const { return port_; }
  const std::string& token() const { return token_; }
  std::string host() const { return "127.0.0.1:" + std::to_string(port_); }

  // Sends the request as given: no token is added.
  HttpResponse send(const HttpRequest& request) const;
  // GET / POST with the token in an Authorization: Bearer header.
  HttpResponse get(const std::string& target) const;
  HttpResponse post(const std::string& target, const std::string& body) const;
  HttpResponse post(const std::string& target, const Json& body) const {
    return post(target, body.dump());
  }

 private:
  std::uint16_t port_;
  std::string token_;
};

struct WsMessage {
  bool binary = false;
  std::string data;
  bool closed = false;  // the server closed the connection (close_code says how)
  int close_code = 0;   // the close frame's code; 0 when none came
  std::string error;    // a transport error, when closed without a close frame
  Json json() const;    // text messages: the JSON (throws otherwise)
  std::string type() const;  // a text message's "type", "" otherwise
};

// One WebSocket to /api/ws. The constructor connects and completes the handshake with
// the token in the query (throws std::runtime_error with the HTTP status when refused).
class WsClient {
 public:
  struct Options {
    bool token_in_query = true;
    std::optional<std::string> origin;  // an Origin header for the handshake
  };
  WsClient(std::uint16_t port, const std::string& token);
  WsClient(std::uint16_t port, const std::string& token, const Options& options);
  ~WsClient();
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;

  void send_text(const std::string& text);
  void send(const Json& message) { send_text(message.dump()); }
  // The next message; closed=true once the server has closed. Throws std::runtime_error
  // when nothing arrives within kExchangeLimit.
  WsMessage read();
  // Reads until a text message of `type` (and `id`, when given) arrives; the others are
  // passed to `skipped` when given. Throws when the socket closes first.
  Json read_until(const std::string& type, std::optional<std::int64_t> id = std::nullopt,
                  const std::function<void(const WsMessage&)>& skipped = {});
  // Writes every message in order while reading what comes back (so neither side's buffers
  // can stall the other), passing each received message to `on_message` until it returns
  // true, or the socket closes. Returns whether `on_message` said done.
  bool exchange(const std::vector<std::string>& messages,
                const std::function<bool(const WsMessage&)>& on_message);
  // Sends one message while reading: for a message the server may refuse before it has
  // read all of it (over the size limit). Returns the first message received.
  WsMessage send_and_read(const std::string& text);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The HTTP status a WebSocket handshake to /api/ws got (101 when it upgraded), with the
// request's extra headers; for the handshake refusals.
int ws_handshake_status(std::uint16_t port, const std::string& target,
                        const std::vector<std::pair<std::string, std::string>>& headers);

}  // namespace volsig::test

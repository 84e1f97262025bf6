// SPDX-License-Identifier: MIT
#include "server/client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <cctype>
#include <limits>
#include <stdexcept>

namespace volsig::test {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

tcp::endpoint loopback(std::uint16_t port) { return {net::ip::make_address("127.0.0.1"), port}; }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Runs the io_context until its queued operations are done, then makes it ready for more.
void run_all(net::io_context& ioc) {
  ioc.restart();
  ioc.run();
}

// Runs handlers until `done` holds. A WebSocket keeps a timer of its own armed (the idle
// timeout), so its io_context never runs out of work: run() would not return.
void run_until(net::io_context& ioc, const std::function<bool()>& done) {
  ioc.restart();
  while (!done())
    if (ioc.run_one() == 0) break;
}

}  // namespace

// --- HTTP -----------------------------------------------------------------------------

std::string HttpResponse::header(const std::string& name) const {
  auto it = headers.find(lower(name));
  return it == headers.end() ? std::string() : it->second;
}

Json HttpResponse::json() const { return Json::parse(body); }

std::string HttpResponse::error_field() const {
  const Json j = Json::parse(body, nullptr, false);
  if (j.is_object() && j.contains("field") && j["field"].is_string())
    return j["field"].get<std::string>();
  return "<none>";
}

HttpResponse HttpClient::send(const HttpRequest& r) const {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  HttpResponse out;
  beast::error_code ec;
  stream.expires_after(kExchangeLimit);
  stream.socket().connect(loopback(port_), ec);
  if (ec) {
    out.transport_error = "connect: " + ec.message();
    return out;
  }

  http::request<http::string_body> req;
  const http::verb verb = http::string_to_verb(r.method);
  if (verb == http::verb::unknown)
    req.method_string(r.method);
  else
    req.method(verb);
  req.target(r.target);
  req.version(11);
  req.set(http::field::host, host());
  req.set(http::field::user_agent, "volsig-test");
  req.set(http::field::connection, "close");
  for (const auto& [name, value] : r.headers) req.set(name, value);
  if (!r.body.empty()) {
    req.set(http::field::content_type, r.content_type);
    req.body() = r.body;
  }
  req.prepare_payload();

  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(std::numeric_limits<std::uint64_t>::max());
  beast::error_code read_ec, write_ec;

  if (r.answer_may_precede_body) {
    bool read_done = false;
    http::async_write(stream, req, [&](beast::error_code e, std::size_t) { write_ec = e; });
    http::async_read(stream, buffer, parser, [&](beast::error_code e, std::size_t) {
      read_ec = e;
      read_done = true;
      // The answer is in: stop sending the rest of the body.
      beast::error_code ignored;
      stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
      stream.socket().close(ignored);
    });
    run_all(ioc);
    if (!read_done) read_ec = net::error::operation_aborted;
  } else {
    http::async_write(stream, req, [&](beast::error_code e, std::size_t) { write_ec = e; });
    run_all(ioc);
    if (write_ec) {
      // The server may have answered and closed before taking everything: read what came.
      read_ec = write_ec;
    }
    http::async_read(stream, buffer, parser, [&](beast::error_code e, std::size_t) { read_ec = e; });
    run_all(ioc);
  }

  if (read_ec && !parser.is_header_done()) {
    out.transport_error = "read: " + read_ec.message() +
                          (write_ec ? " (write: " + write_ec.message() + ")" : std::string());
    return out;
  }
  const auto& res = parser.get();
  out.status = static_cast<int>(res.result_int());
  out.body = res.body();
  for (const auto& field : res) {
    std::string name = lower(std::string(field.name_string()));
    std::string value(field.value());
    auto [it, fresh] = out.headers.emplace(name, value);
    if (!fresh) it->second += "\n" + value;
  }
  if (read_ec) out.transport_error = "read: " + read_ec.message();
  beast::error_code ignored;
  stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  return out;
}

HttpResponse HttpClient::get(const std::string& target) const {
  HttpRequest r;
  r.target = target;
  r.headers.emplace_back("Authorization", "Bearer " + token_);
  return send(r);
}

HttpResponse HttpClient::post(const std::string& target, const std::string& body) const {
  HttpRequest r;
  r.method = "POST";
  r.target = target;
  r.body = body;
  r.headers.emplace_back("Authorization", "Bearer " + token_);
  return send(r);
}

// --- WebSocket ------------------------------------------------------------------------

Json WsMessage::json() const {
  if (binary || closed) throw std::runtime_error("not a text message");
  return Json::parse(data);
}

std::string WsMessage::type() const {
  if (binary || closed) return {};
  const Json j = Json::parse(data, nullptr, false);
  if (j.is_object() && j.contains("type") && j["type"].is_string()) return j["type"].get<std::string>();
  return {};
}

struct WsClient::Impl {
  net::io_context ioc;
  websocket::stream<beast::tcp_stream> ws{ioc};
  beast::flat_buffer buffer;

  // Turns the completion of one read into a message; throws on the hang guard.
  WsMessage message(beast::error_code ec) {
    WsMessage m;
    if (ec == beast::error::timeout)
      throw std::runtime_error("no WebSocket message within " +
                               std::to_string(kExchangeLimit.count()) + " s");
    if (ec == websocket::error::closed) {
      m.closed = true;
      m.close_code = static_cast<int>(ws.reason().code);
    } else if (ec) {
      m.closed = true;
      m.error = ec.message();
      // A close frame may have arrived before the transport failed.
      m.close_code = static_cast<int>(ws.reason().code);
    } else {
      m.binary = ws.got_binary();
      m.data = beast::buffers_to_string(buffer.data());
    }
    buffer.consume(buffer.size());
    return m;
  }
};

namespace {

void set_up(websocket::stream<beast::tcp_stream>& ws,
            const std::vector<std::pair<std::string, std::string>>& headers) {
  websocket::stream_base::timeout t;
  t.handshake_timeout = kExchangeLimit;
  t.idle_timeout = kExchangeLimit;
  t.keep_alive_pings = false;
  ws.set_option(t);
  ws.read_message_max(std::size_t{1} << 30);
  ws.set_option(websocket::stream_base::decorator([headers](websocket::request_type& req) {
    req.set(http::field::user_agent, "volsig-test");
    for (const auto& [name, value] : headers) req.set(name, value);
  }));
}

}  // namespace

WsClient::WsClient(std::uint16_t port, const std::string& token)
    : WsClient(port, token, Options{}) {}

WsClient::WsClient(std::uint16_t port, const std::string& token, const Options& options)
    : impl_(std::make_unique<Impl>()) {
  auto& ws = impl_->ws;
  beast::error_code ec;
  beast::get_lowest_layer(ws).socket().connect(loopback(port), ec);
  if (ec) throw std::runtime_error("WebSocket connect: " + ec.message());
  std::vector<std::pair<std::string, std::string>> headers;
  if (options.origin) headers.emplace_back("Origin", *options.origin);
  if (!options.token_in_query) headers.emplace_back("Authorization", "Bearer " + token);
  set_up(ws, headers);
  const std::string target = options.token_in_query ? "/api/ws?token=" + token : "/api/ws";
  websocket::response_type res;
  bool shaken = false;
  ws.async_handshake(res, "127.0.0.1:" + std::to_string(port), target, [&](beast::error_code e) {
    ec = e;
    shaken = true;
  });
  run_until(impl_->ioc, [&] { return shaken; });
  if (ec)
    throw std::runtime_error("WebSocket handshake: " + ec.message() + " (HTTP " +
                             std::to_string(res.result_int()) + ")");
}

WsClient::~WsClient() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; the connection is gone either way.
  }
}

void WsClient::send_text(const std::string& text) {
  auto& ws = impl_->ws;
  ws.text(true);
  beast::error_code ec;
  bool written = false;
  ws.async_write(net::buffer(text), [&](beast::error_code e, std::size_t) {
    ec = e;
    written = true;
  });
  run_until(impl_->ioc, [&] { return written; });
  if (ec) throw std::runtime_error("WebSocket write: " + ec.message());
}

WsMessage WsClient::read() {
  beast::error_code ec;
  bool got = false;
  impl_->ws.async_read(impl_->buffer, [&](beast::error_code e, std::size_t) {
    ec = e;
    got = true;
  });
  run_until(impl_->ioc, [&] { return got; });
  return impl_->message(ec);
}

Json WsClient::read_until(const std::string& type, std::optional<std::int64_t> id,
                          const std::function<void(const WsMessage&)>& skipped) {
  for (;;) {
    WsMessage m = read();
    if (m.closed)
      throw std::runtime_error("WebSocket closed (code " + std::to_string(m.close_code) + " " +
                               m.error + ") while waiting for '" + type + "'");
    if (m.type() == type) {
      Json j = m.json();
      if (!id || (j.contains("id") && j["id"].is_number_integer() && j["id"].get<std::int64_t>() == *id))
        return j;
    }
    if (skipped) skipped(m);
  }
}

bool WsClient::exchange(const std::vector<std::string>& messages,
                        const std::function<bool(const WsMessage&)>& on_message) {
  auto& ws = impl_->ws;
  ws.text(true);
  std::size_t next = 0;
  bool stopped = false, done = false, writing = false, reading = false;
  std::function<void()> write_next = [&] {
    if (next >= messages.size() || stopped) return;
    writing = true;
    ws.async_write(net::buffer(messages[next]), [&](beast::error_code e, std::size_t) {
      writing = false;
      if (e) {
        stopped = true;
        return;
      }
      ++next;
      write_next();
    });
  };
  std::function<void()> read_next = [&] {
    reading = true;
    ws.async_read(impl_->buffer, [&](beast::error_code e, std::size_t) {
      reading = false;
      WsMessage m = impl_->message(e);
      if (m.closed) stopped = true;
      if (on_message(m)) {
        done = true;
        return;
      }
      if (!m.closed) read_next();
    });
  };
  write_next();
  read_next();
  run_until(impl_->ioc, [&] { return !reading && !writing; });
  return done;
}

WsMessage WsClient::send_and_read(const std::string& text) {
  auto& ws = impl_->ws;
  ws.text(true);
  beast::error_code read_ec;
  bool written = false, got = false;
  ws.async_write(net::buffer(text), [&](beast::error_code, std::size_t) { written = true; });
  ws.async_read(impl_->buffer, [&](beast::error_code e, std::size_t) {
    read_ec = e;
    got = true;
  });
  run_until(impl_->ioc, [&] { return got && written; });
  return impl_->message(read_ec);
}

void WsClient::close() {
  auto& ws = impl_->ws;
  if (!ws.is_open()) return;
  bool closed = false;
  ws.async_close(websocket::close_code::normal, [&](beast::error_code) { closed = true; });
  run_until(impl_->ioc, [&] { return closed; });
}

int ws_handshake_status(std::uint16_t port, const std::string& target,
                        const std::vector<std::pair<std::string, std::string>>& headers) {
  net::io_context ioc;
  websocket::stream<beast::tcp_stream> ws(ioc);
  beast::error_code ec;
  beast::get_lowest_layer(ws).socket().connect(loopback(port), ec);
  if (ec) return 0;
  set_up(ws, headers);
  websocket::response_type res;
  bool shaken = false;
  ws.async_handshake(res, "127.0.0.1:" + std::to_string(port), target, [&](beast::error_code e) {
    ec = e;
    shaken = true;
  });
  run_until(ioc, [&] { return shaken; });
  const int status = static_cast<int>(res.result_int());
  if (!ec) {
    bool closed = false;
    ws.async_close(websocket::close_code::normal, [&](beast::error_code) { closed = true; });
    run_until(ioc, [&] { return closed; });
  }
  return status;
}

}  // namespace volsig::test

// SPDX-License-Identifier: MIT
// HTTP and WebSocket on one port, after Boost.Beast's advanced server example: one strand
// per connection, responses written in order, work posted to the worker pool and its
// answer posted back to the connection's strand.
#include "connection.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <exception>
#include <iostream>
#include <mutex>

#include "volsig/error.hpp"
#include "volsig/json_limits.hpp"

namespace volsig::server::detail {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

constexpr std::size_t kReadChunk = 64u << 10;

Request to_request(const http::request<http::string_body>& req) {
  Request r;
  r.method = std::string(req.method_string());
  const std::string_view target(req.target().data(), req.target().size());
  const std::size_t q = target.find('?');
  r.path = url_decode(target.substr(0, q));
  if (q != std::string_view::npos) r.query = parse_query(target.substr(q + 1));
  r.body = req.body();
  const auto field = [&](http::field f) {
    const auto it = req.find(f);
    return it == req.end() ? std::string() : std::string(it->value());
  };
  r.host = field(http::field::host);
  r.origin = field(http::field::origin);
  r.authorization = field(http::field::authorization);
  r.cookie = field(http::field::cookie);
  return r;
}

// Runs an API route; library errors become 400 with their field, anything else 500 (a
// bug, reported, never a crash).
Response run_api(Hub& hub, const Request& r) {
  try {
    return hub.api(r);
  } catch (const Error& e) {
    return error_response(400, e.detail().empty() ? e.what() : (e.file().empty() ? e.detail() : e.file() + ": " + e.detail()), e.field());
  } catch (const Cancelled&) {
    return error_response(409, "the work was cancelled", "");
  } catch (const std::bad_alloc&) {
    return error_response(507, "out of memory", "");
  } catch (const std::exception& e) {
    return error_response(500, std::string("internal error: ") + e.what(), "");
  }
}

http::response<http::string_body> to_http(const Response& r, unsigned version, bool keep_alive) {
  http::response<http::string_body> res{static_cast<http::status>(r.status), version};
  res.set(http::field::server, "volsig");
  res.set(http::field::content_type, r.content_type);
  res.set("X-Content-Type-Options", "nosniff");
  for (const auto& [k, v] : r.headers) res.set(k, v);
  res.keep_alive(keep_alive);
  res.body() = r.body;
  res.prepare_payload();
  return res;
}

// ------------------------------------------------------------------------------ WebSocket

class WsSession : public Socket, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, Hub& hub, net::thread_pool& workers, net::thread_pool& editor)
      : ws_(std::move(socket)), hub_(hub), workers_(workers), edits_(editor.get_executor()),
        lane_(hub.next_lane()) {}

  void run(http::request<http::string_body> req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    // The 1 MiB limit is checked in on_read, which closes gracefully; this is a backstop.
    ws_.read_message_max(4 * kMaxMessageBytes);
    ws_.async_accept(req, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
  }

  void send_text(std::string text) override { send(Out{std::move(text), false, 0}); }

 private:
  struct Out {
    std::string data;
    bool binary = false;
    std::uint64_t frame_seq = 0;  // a frame: the render request it answers; else 0
  };

  void on_accept(beast::error_code ec) {
    if (ec) return;
    hub_.join(weak_from_this());
    json hello{{"type", "hello"}, {"revision", hub_.workspace().session()->revision()},
               {"dataset", hub_.workspace().dataset()}};
    send_text(hello.dump());
    do_read();
  }

  void do_read() {
    ws_.async_read_some(buffer_, kReadChunk, beast::bind_front_handler(&WsSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) return;  // closed, or broken: this session ends
    if (buffer_.size() > kMaxMessageBytes) {
      // A graceful close with 1009 (too big): async_close reads and drops the rest of
      // the message until the client's close frame, so the client sees the code rather
      // than a reset connection (which Beast's own read_message_max limit would give).
      buffer_.consume(buffer_.size());
      ws_.async_close(websocket::close_reason(websocket::close_code::too_big, "message over 1 MiB"),
                      [self = shared_from_this()](beast::error_code) {});
      return;
    }
    if (!ws_.is_message_done()) return do_read();
    std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (!ws_.got_text()) {
      error(nullptr, "binary messages are not accepted: send JSON text", "");
    } else {
      handle(text);
    }
    do_read();
  }

  void error(const json& id, const std::string& message, const std::string& field) {
    send_text(json{{"type", "error"}, {"id", id}, {"error", message}, {"field", field}}.dump());
  }

  // Sends the page what went wrong with message `id` (called in a catch block, on any
  // thread): a library error with its field (under `field_prefix`), anything else as an
  // internal error; a cancellation is no error.
  void report(const json& id, const std::exception_ptr& failure, const std::string& field_prefix = {}) {
    try {
      std::rethrow_exception(failure);
    } catch (const Cancelled&) {
    } catch (const Error& e) {
      error(id, e.detail().empty() ? e.what() : e.detail(), field_prefix + e.field());
    } catch (const std::exception& e) {
      error(id, std::string("internal error: ") + e.what(), "");
    } catch (...) {
      error(id, "internal error", "");
    }
  }

  void handle(const std::string& text) {
    WsMessage m = read_ws_message(text, kMaxMessageBytes);
    if (!m.error.empty()) return error(m.id, m.error, m.field);
    try {
      if (m.type == "render") return render(m.id, m.body);
      if (m.type == "histogram") return histogram(m.id, m.body);
      if (m.type == "cancel") return cancel(m.id);
      return edit(m.id, std::move(m.body));
    } catch (...) {
      report(m.id, std::current_exception());
    }
  }

  // Edits run one after another (a strand) on the editing thread, apart from the render
  // and histogram workers: their order is the order they were sent in, a busy renderer
  // does not delay them, and they do not stall this socket's reads.
  void edit(const json& id, json m) {
    auto self = shared_from_this();
    net::post(edits_, [self, id, m = std::move(m)] {
      try {
        const std::uint64_t revision = self->hub_.workspace().operate(m);
        // An edit may carry the render it wants to see (a drag): started here, it saves
        // the page the round trip of the change push and its own render request. It
        // takes its place in the lane before the ack goes out: a render the page asks for
        // once it has the ack (on release) is then the newer one, never superseded by it.
        if (const auto r = m.find("render"); r != m.end() && r->is_object()) {
          const json render_id = r->contains("id") ? (*r)["id"] : id;
          try {
            self->render(render_id, *r);
          } catch (...) {
            self->report(render_id, std::current_exception(), "render.");
          }
        }
        self->send_text(json{{"type", "ack"}, {"id", id}, {"revision", revision}}.dump());
      } catch (...) {
        self->report(id, std::current_exception());
      }
    });
  }

  void render(const json& id, const json& m) {
    const auto session = hub_.workspace().session();
    RenderSpec spec = render_from_json(m, session->dataset());
    // The lane is claimed here, on the thread that received the request, not by the
    // worker: two workers may start in either order, and the one that started last would
    // otherwise cancel the newer request and have its own frame dropped as the older.
    // Renders come from two strands (edits and reads): the number and the claim are taken
    // together so that the newest number always holds the lane.
    std::uint64_t seq = 0;
    RenderClaim claim;
    {
      std::lock_guard lock(claim_mutex_);
      seq = ++render_seq_;
      claim = session->claim_lane(lane_);
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto self = shared_from_this();
    const auto deliver = [self, id, seq, t0, format = spec.format](const Frame& f) {
      if (seq != self->render_seq_.load()) return;  // a newer request wins
      const std::string fmt = format.empty() ? (f.quality == Quality::preview ? "jpeg" : "png") : format;
      const std::vector<std::uint8_t> bytes = encode_frame(f, fmt);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      self->send(Out{frame_message(id, f, fmt, ms, bytes), true, seq});
    };
    // Progressive: the preview, then the full frame, one after the other on the pool; a
    // newer request of this socket's lane cancels whichever of them is running.
    const bool progressive = spec.quality == "progressive";
    const Quality q = spec.quality == "preview" ? Quality::preview : Quality::full;
    net::post(workers_, [self, id, session, request = spec.request, q, progressive, deliver, seq, claim] {
      try {
        if (progressive) {
          if (seq != self->render_seq_.load()) return;  // superseded before it started
          deliver(session->render(request, Quality::preview, claim));
        }
        if (seq != self->render_seq_.load()) return;
        deliver(session->render(request, q, claim));
      } catch (...) {
        self->report(id, std::current_exception());
      }
    });
  }

  void histogram(const json& id, const json& m) {
    const auto session = hub_.workspace().session();
    const stats::HistogramRequest request = histogram_from_json(m, session->estimator(), session->dataset());
    auto job = session->histogram_job(request);
    const std::string key = id.dump();
    {
      std::lock_guard lock(jobs_mutex_);
      histograms_[key] = job;
    }
    poll(id, key, job, std::chrono::steady_clock::now(), std::make_shared<net::steady_timer>(ws_.get_executor()));
  }

  // Reports the job's progress every 100 ms from a timer on this socket's strand (no
  // thread waits), then sends the result.
  void poll(const json& id, const std::string& key, std::shared_ptr<Job<stats::HistogramResult>> job,
            std::chrono::steady_clock::time_point t0, std::shared_ptr<net::steady_timer> timer) {
    if (!job->ready()) {
      const Progress p = job->progress();
      send_text(json{{"type", "progress"}, {"id", id}, {"stage", p.stage}, {"fraction", p.fraction}}.dump());
      timer->expires_after(std::chrono::milliseconds(100));
      timer->async_wait([self = shared_from_this(), id, key, job, t0, timer](beast::error_code ec) {
        if (!ec) self->poll(id, key, job, t0, timer);
      });
      return;
    }
    {
      std::lock_guard lock(jobs_mutex_);
      histograms_.erase(key);
    }
    try {
      const stats::HistogramResult& h = job->get();
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      send(Out{histogram_message(id, h, ms), true, 0});
    } catch (const Cancelled&) {
      send_text(json{{"type", "cancelled"}, {"id", id}}.dump());
    } catch (...) {
      report(id, std::current_exception());
    }
  }

  void cancel(const json& id) {
    std::lock_guard lock(jobs_mutex_);
    const auto it = histograms_.find(id.dump());
    // A cancel that crossed its histogram's answer is not an error: the answer says so.
    if (it == histograms_.end())
      return send_text(json{{"type", "cancelled"}, {"id", id}, {"running", false}}.dump());
    it->second->cancel();  // the poll sends "cancelled"
  }

  // Thread-safe: queues on this socket's strand. A frame is queued only while its request
  // is the lane's newest, checked here on the strand: a check on the rendering thread
  // could pass just before a newer request's frames are queued and let the stale frame
  // follow (and drop) them. A frame drops the queued frames not yet being written (all of
  // them as old as it or older), never text messages.
  void send(Out out) {
    net::post(ws_.get_executor(), [self = shared_from_this(), out = std::move(out)]() mutable {
      if (out.frame_seq != 0 && out.frame_seq != self->render_seq_.load()) return;
      if (out.frame_seq != 0 && self->queue_.size() > 1)
        self->queue_.erase(std::remove_if(self->queue_.begin() + 1, self->queue_.end(),
                                          [](const Out& o) { return o.frame_seq != 0; }),
                           self->queue_.end());
      self->queue_.push_back(std::move(out));
      if (self->queue_.size() == 1) self->write_next();
    });
  }

  void write_next() {
    ws_.binary(queue_.front().binary);
    ws_.async_write(net::buffer(queue_.front().data),
                    beast::bind_front_handler(&WsSession::on_write, shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t) {
    if (ec) {
      queue_.clear();
      return;
    }
    queue_.pop_front();
    if (!queue_.empty()) write_next();
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  Hub& hub_;
  net::thread_pool& workers_;
  net::strand<net::thread_pool::executor_type> edits_;
  std::uint64_t lane_;
  std::mutex claim_mutex_;
  std::atomic<std::uint64_t> render_seq_{0};
  std::deque<Out> queue_;  // on the strand; front() is being written
  std::mutex jobs_mutex_;
  std::map<std::string, std::shared_ptr<Job<stats::HistogramResult>>> histograms_;
};

// ----------------------------------------------------------------------------------- HTTP

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, Hub& hub, net::thread_pool& workers, net::thread_pool& editor)
      : stream_(std::move(socket)), hub_(hub), workers_(workers), editor_(editor) {}

  void run() {
    net::dispatch(stream_.get_executor(), beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
  }

 private:
  void do_read() {
    parser_.emplace();
    parser_->body_limit(kMaxBodyBytes);
    parser_->header_limit(static_cast<std::uint32_t>(kMaxHeaderBytes));
    stream_.expires_after(std::chrono::seconds(60));
    http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream) return close();
    if (ec == http::error::body_limit)
      return reply(error_response(413, "the request body is larger than 8 MiB", "body"), 11, false);
    if (ec == http::error::header_limit)
      return reply(error_response(431, "the request headers are larger than 16 KiB", "headers"), 11, false);
    if (ec) return close();
    http::request<http::string_body> req = parser_->release();
    const Request r = to_request(req);
    if (auto denied = hub_.check_access(r)) return reply(*denied, req.version(), false);
    if (websocket::is_upgrade(req)) {
      if (r.path != "/api/ws") return reply(error_response(404, "WebSockets are at /api/ws", "path"), req.version(), false);
      std::make_shared<WsSession>(stream_.release_socket(), hub_, workers_, editor_)->run(std::move(req));
      return;
    }
    const unsigned version = req.version();
    const bool keep = req.keep_alive();
    if (hub_.page_request(r)) {
      Response page = hub_.page(r);
      // The token came in the URL: keep it in a cookie, so the page's own requests (and
      // a reload without the query) carry it.
      if (r.query.count("token") != 0)
        page.headers.push_back({"Set-Cookie", "volsig_token=" + hub_.token() + "; HttpOnly; SameSite=Strict; Path=/"});
      return reply(page, version, keep);
    }
    if (r.path == "/api/ws") return reply(error_response(426, "/api/ws takes WebSocket upgrades only", "path"), version, keep);
    net::post(workers_, [self = shared_from_this(), r, version, keep] {
      Response res = run_api(self->hub_, r);
      net::post(self->stream_.get_executor(), [self, res = std::move(res), version, keep] { self->reply(res, version, keep); });
    });
  }

  void reply(const Response& r, unsigned version, bool keep_alive) {
    auto res = std::make_shared<http::response<http::string_body>>(to_http(r, version, keep_alive));
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec || !res->keep_alive()) return self->close();
      self->do_read();
    });
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  Hub& hub_;
  net::thread_pool& workers_;
  net::thread_pool& editor_;
};

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(net::io_context& ioc, tcp::acceptor& acceptor, Hub& hub, net::thread_pool& workers,
           net::thread_pool& editor)
      : ioc_(ioc), acceptor_(acceptor), hub_(hub), workers_(workers), editor_(editor) {}

  void accept() {
    acceptor_.async_accept(net::make_strand(ioc_), beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
  }

 private:
  void on_accept(beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted) return;  // stopped
    if (!ec) {
      // Frames and acks are small writes back to back: without TCP_NODELAY, Nagle's
      // algorithm holds each behind the client's delayed ACK (40 ms on Linux).
      beast::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);
      std::make_shared<HttpSession>(std::move(socket), hub_, workers_, editor_)->run();
    }
    accept();
  }

  net::io_context& ioc_;
  tcp::acceptor& acceptor_;
  Hub& hub_;
  net::thread_pool& workers_;
  net::thread_pool& editor_;
};

}  // namespace

void start_listener(net::io_context& ioc, tcp::acceptor& acceptor, Hub& hub, net::thread_pool& workers,
                    net::thread_pool& editor) {
  std::make_shared<Listener>(ioc, acceptor, hub, workers, editor)->accept();
}

}  // namespace volsig::server::detail

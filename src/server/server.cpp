// SPDX-License-Identifier: MIT
// volsig::server::Server: binds the port, runs the network threads and the worker pool,
// and owns the workspace (docs/SERVER.md).
#include "volsig/server.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/thread_pool.hpp>
#include <cstdlib>
#include <iomanip>
#include <random>
#include <sstream>
#include <thread>

#include "connection.hpp"
#include "hub.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"
#include "volsig/synth.hpp"

namespace volsig::server {

namespace net = boost::asio;
using tcp = net::ip::tcp;
namespace fs = std::filesystem;

namespace {

// 128 bits from the system's random device (getrandom), as hex.
std::string random_token() {
  std::random_device rd;
  std::ostringstream s;
  for (int i = 0; i < 4; ++i) s << std::hex << std::setw(8) << std::setfill('0') << rd();
  return s.str();
}

std::vector<std::string> allowed_hosts(const std::string& host, std::uint16_t port) {
  const std::string p = ":" + std::to_string(port);
  std::vector<std::string> hosts{"127.0.0.1" + p, "localhost" + p, "[::1]" + p};
  if (host != "127.0.0.1" && host != "localhost" && host != "::1")
    hosts.push_back((host.find(':') != std::string::npos ? "[" + host + "]" : host) + p);
  return hosts;
}

}  // namespace

fs::path demo_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    return fs::path(xdg) / "volsig" / "demo";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return fs::path(home) / ".cache" / "volsig" / "demo";
  return fs::temp_directory_path() / "volsig-demo";
}

std::vector<std::string> ensure_demo_data(const fs::path& dir) {
  fs::create_directories(dir);
  const synth::BlurredSphere sphere;
  const std::string grid = "sphere.nrrd", mesh = "sphere_mesh.vtu";
  // Each file is written under a temporary name and renamed (io::write), so a server
  // killed while generating leaves no half file to be taken for demo data next time.
  if (!fs::exists(dir / grid)) io::write(synth::sphere_grid(sphere, 128), dir / grid);
  if (!fs::exists(dir / mesh))
    io::write(synth::sphere_mesh(sphere, synth::PointDistribution::boundary, 20000, 1), dir / mesh);
  // A time series (the pulse, METHODS.md §9), for the CoV and time histograms: its steps
  // first, the .pvd that lists them last, so a .pvd present means a complete series.
  const std::string series = "pulse/pulse.pvd";
  if (!fs::exists(dir / series)) {
    fs::create_directories(dir / "pulse");
    io::write_series(synth::pulse_series({.grid = 64, .steps = 16}), (dir / series).string());
  }
  return {grid, mesh, series};
}

struct Server::Impl {
  Options options;
  std::string token;
  std::unique_ptr<detail::Hub> hub;
  std::unique_ptr<detail::Workspace> workspace;
  // The pools are declared before the io_context so that they outlive it: its handlers
  // still hold connections, whose strands live in the editing pool.
  std::unique_ptr<net::thread_pool> workers;
  std::unique_ptr<net::thread_pool> editor;  // one thread: document edits
  net::io_context ioc;
  tcp::acceptor acceptor{ioc};
  std::vector<std::thread> threads;
  std::uint16_t port = 0;
  bool stopped = false;
  std::mutex stop_mutex;

  void serve_on_threads(int n) {
    for (int i = 0; i < n; ++i) threads.emplace_back([this] { ioc.run(); });
  }
};

Server::Server(Options options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = std::move(options);
  s.token = s.options.token.empty() ? random_token() : s.options.token;
  boost::system::error_code ec;
  const auto address = net::ip::make_address(s.options.host == "localhost" ? "127.0.0.1" : s.options.host, ec);
  if (ec) throw Error("", "--host", "'" + s.options.host + "' is not an IP address");
  const tcp::endpoint endpoint(address, s.options.port);
  s.acceptor.open(endpoint.protocol(), ec);
  if (!ec) s.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(endpoint, ec);
  if (!ec) s.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw Error("", "--port", "cannot listen on " + s.options.host + ":" + std::to_string(s.options.port) + ": " +
                                  ec.message());
  s.port = s.acceptor.local_endpoint().port();
  s.hub = std::make_unique<detail::Hub>(s.token, allowed_hosts(s.options.host, s.port), s.options.web_dir,
                                        s.options.quiet);
  detail::Hub* hub = s.hub.get();
  s.workspace = std::make_unique<detail::Workspace>(s.options, [hub](const detail::json& m) { hub->broadcast(m); });
  s.hub->set_workspace(s.workspace.get());
  s.workers = std::make_unique<net::thread_pool>(static_cast<std::size_t>(std::max(1, s.options.worker_threads)));
  s.editor = std::make_unique<net::thread_pool>(1);
  detail::start_listener(s.ioc, s.acceptor, *s.hub, *s.workers, *s.editor);
}

Server::~Server() { stop(); }

std::uint16_t Server::port() const { return impl_->port; }
const std::string& Server::token() const { return impl_->token; }
const fs::path& Server::data_root() const { return impl_->workspace->data_root(); }

std::string Server::url() const {
  const std::string& h = impl_->options.host;
  const std::string host = h.find(':') != std::string::npos ? "[" + h + "]" : h;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/?token=" + impl_->token;
}

void Server::start() { impl_->serve_on_threads(std::max(1, impl_->options.io_threads)); }

void Server::run() {
  impl_->serve_on_threads(std::max(1, impl_->options.io_threads) - 1);
  impl_->ioc.run();
  stop();
}

void Server::stop() {
  Impl& s = *impl_;
  std::lock_guard lock(s.stop_mutex);
  if (s.stopped) return;
  s.stopped = true;
  boost::system::error_code ec;
  s.acceptor.close(ec);
  s.ioc.stop();
  for (std::thread& t : s.threads)
    if (t.joinable() && t.get_id() != std::this_thread::get_id()) t.join();
  // Work already posted finishes (its autosaves included) before the workspace goes.
  s.workers->join();
  s.editor->join();
}

}  // namespace volsig::server

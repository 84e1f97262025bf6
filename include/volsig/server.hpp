// SPDX-License-Identifier: MIT
#pragma once
// The designer's server (`volsig serve`): the page and a JSON/WebSocket API over one live
// Session, on one loopback port. docs/SERVER.md is the API; Boost.Beast stays inside
// src/server/.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace volsig::server {

struct Options {
  std::vector<std::string> inputs;     // datasets given on the command line (may be empty)
  std::filesystem::path data_root;     // empty: the first input's folder, or the demo cache
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;           // 0: any free port
  std::string token;                   // empty: 128 random bits
  int io_threads = 2;                  // network threads
  int worker_threads = 2;              // histograms, renders, opening datasets
  // Serve the page from this folder instead of the copy built into the binary (for
  // working on the page without rebuilding); empty: the built-in copy.
  std::filesystem::path web_dir;
  std::uint64_t memory_budget = 0;     // the session's cache (0: half of RAM)
  std::uint64_t max_memory = 0;        // a dataset read's limit (io::ReadOptions; 0: available)
  bool quiet = false;                  // no log lines on stderr
};

// Where the built-in demo data lives: $XDG_CACHE_HOME/volsig/demo or ~/.cache/volsig/demo.
std::filesystem::path demo_cache_dir();
// Writes the demo datasets into `dir` when they are absent (the blurred sphere as a 128³
// NRRD grid and as a Delaunay .vtu mesh); returns their paths relative to dir.
std::vector<std::string> ensure_demo_data(const std::filesystem::path& dir);

class Server {
 public:
  // Opens the first dataset and binds the port; volsig::Error when either fails.
  explicit Server(Options options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::uint16_t port() const;      // the bound port
  const std::string& token() const;
  std::string url() const;         // http://host:port/?token=…
  const std::filesystem::path& data_root() const;

  void run();   // serves until stop(); returns after the threads have joined
  void start(); // serves on background threads and returns at once
  void stop();  // thread-safe; closes connections, finishes the autosave

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volsig::server

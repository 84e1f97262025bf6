// SPDX-License-Identifier: MIT
// volsig serve [FILE...]: the transfer-function designer in the browser (docs/SERVER.md).
// Prints one line, the URL with its access token; Ctrl-C stops it (every change is
// already saved, atomically, in the data root's state folder).
#include <cstdlib>
#include <iostream>

#include "cli_common.hpp"
#include "volsig/error.hpp"
#include "volsig/request_options.hpp"
#include "volsig/server.hpp"

namespace volsig::cli {

void register_serve(CLI::App& app, const GlobalOptions& global) {
  struct State {
    std::vector<std::string> inputs;
    std::string host = "127.0.0.1";
    int port = 8080;
    std::string data_root;
    std::string web_dir;
    std::string max_memory;
    bool open = false;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand("serve", "Serve the transfer-function designer (a web page) on a live session");
  cmd->add_option("files", st->inputs, "Datasets to offer (default: the built-in demo data)");
  cmd->add_option("--port", st->port, "TCP port; 0 picks a free one")->capture_default_str()->check(CLI::Range(0, 65535));
  cmd->add_option("--host", st->host, "Address to listen on (loopback unless you mean otherwise)")->capture_default_str();
  cmd->add_option("--data-root", st->data_root,
                  "Folder the designer may open files from and keeps its state in (default: the first file's folder)");
  cmd->add_option("--web-dir", st->web_dir,
                  "Serve the page from this folder instead of the built-in copy (for working on the page; "
                  "also $VOLSIG_WEB_DIR)");
  cmd->add_option("--max-memory", st->max_memory, registry::summary("max_memory"));
  cmd->add_flag("--open", st->open, "Open the URL in the desktop's browser (xdg-open)");
  cmd->callback([st, &global] {
    server::Options o;
    o.inputs = st->inputs;
    o.host = st->host;
    o.port = static_cast<std::uint16_t>(st->port);
    o.data_root = st->data_root;
    o.web_dir = st->web_dir;
    if (!st->max_memory.empty()) o.max_memory = io::parse_memory_size(st->max_memory, "--max-memory");
    if (o.web_dir.empty())
      if (const char* env = std::getenv("VOLSIG_WEB_DIR"); env != nullptr) o.web_dir = env;
    o.quiet = global.quiet;
    server::Server server(o);
    std::cout << server.url() << std::endl;
    if (st->open) {
      // The URL is ours (host, port, hex token): nothing in it needs shell quoting.
      const std::string command = "xdg-open '" + server.url() + "' >/dev/null 2>&1 &";
      if (std::system(command.c_str()) != 0 && !global.quiet)
        std::cerr << "volsig: could not start a browser; open the URL above\n";
    }
    server.run();
  });
}

}  // namespace volsig::cli

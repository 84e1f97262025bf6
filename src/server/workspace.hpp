// SPDX-License-Identifier: MIT
#pragma once
// What the server serves: the data root with its datasets, the one open Session, its TF
// document (default, autosaved and restored), the presets (docs/SERVER.md). Thread-safe;
// the network layer calls it from worker threads.
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "request_json.hpp"
#include "volsig/server.hpp"
#include "volsig/session.hpp"

namespace volsig::server::detail {

class Workspace {
 public:
  // Called after every change of the document, the estimator or the dataset, with the
  // WebSocket `change` message to push to every tab (docs/SERVER.md).
  using Broadcast = std::function<void(const json& message)>;

  Workspace(const Options& options, Broadcast broadcast);
  ~Workspace();

  const std::filesystem::path& data_root() const { return root_; }
  std::shared_ptr<Session> session() const;
  std::string dataset() const;  // the open dataset's path, relative to the data root

  json state() const;           // GET /api/state
  json datasets() const;        // GET /api/datasets
  json info() const;            // GET /api/info
  json document_state() const;  // GET /api/document
  std::string document_file() const;  // the document with its history

  // POST /api/open: volsig::Error(field "path") for a path outside the data root, one
  // that is not a dataset, or one that does not read.
  json open(const json& body);
  // One document operation (docs/SERVER.md); merge joins a drag's edits into one undo
  // step. Returns the revision after it.
  std::uint64_t operate(const json& op);
  json set_estimator(const json& body);

  std::string export_paraview(const std::string& node) const;
  json presets() const;
  std::vector<std::uint8_t> preset_thumbnail(const std::string& name) const;
  json save_preset(const json& body);

  // POST /api/simplify (docs/SERVER.md "Simplify"): the open mesh simplified towards
  // `target` of its tets with the detected arcs held (docs/SIMPLIFY.md), written to `path`
  // (.vtu) under the data root; returns what it changed. volsig::Error for a grid, a bad
  // target or path.
  json simplify(const json& body);

  // A path under the data root: relative, no "..", and (symlinks resolved) still inside.
  std::filesystem::path resolve(const std::string& relative, const std::string& field) const;

 private:
  void open_dataset(const std::string& relative);  // under mutex_
  // Writes the session's document with its history.
  void autosave(Session& session, const std::string& relative);
  json change_message(const Session& session, const Change& change) const;
  json state_of(const Session& session) const;  // document_state() of a session
  std::filesystem::path document_path(const std::string& relative) const;
  std::filesystem::path presets_dir() const;
  tf::Document saved_preset(const std::string& name) const;  // volsig::Error (field "name")
  void replace_document(Session& session, const tf::Document& next, const std::string& label);
  // The TF of the boundaries `volsig arcs` finds (op "auto-arcs"); volsig::Error (field
  // "arcs") when there are none.
  tf::Document arcs_document(Session& session) const;

  Options options_;
  std::filesystem::path root_;
  std::vector<std::string> listed_;  // the inputs, relative to the root
  Broadcast broadcast_;
  mutable std::mutex mutex_;        // guards session_ and relative_
  std::mutex save_mutex_;           // one autosave at a time
  std::shared_ptr<Session> session_;
  std::string relative_;
};

// The document a dataset starts with (docs/SERVER.md "The default document").
tf::Document default_document(Session& session);

}  // namespace volsig::server::detail

// SPDX-License-Identifier: MIT
#pragma once
// Each server test runs its own volsig::server::Server in-process on a free port over a
// fresh data root: a 24³ blurred-sphere grid (sphere.nrrd) and a 2000-point Delaunay mesh
// of it (sphere-mesh.vtu), and a page folder of its own (so the tests do not depend on
// the designer page's files).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "server/client.hpp"
#include "support/test_support.hpp"
#include "volsig/io.hpp"
#include "volsig/server.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {

inline constexpr const char* kGridFile = "sphere.nrrd";
inline constexpr const char* kMeshFile = "sphere-mesh.vtu";
inline constexpr const char* kIndexHtml =
    "<!doctype html><html><head><title>volsig test page</title></head><body>test</body></html>\n";

inline void write_test_data(const fs::path& root) {
  io::write(synth::sphere_grid({}, 24), root / kGridFile);
  io::write(synth::sphere_mesh({}, synth::PointDistribution::random, 2000, 1), root / kMeshFile);
}

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    write_test_data(root_.path());
    write_text(web_.path() / "index.html", kIndexHtml);
    start();
  }
  void TearDown() override { stop(); }

  server::Options options() const {
    server::Options o;
    o.inputs = {(root_.path() / kGridFile).string()};
    o.data_root = root_.path();
    o.host = "127.0.0.1";
    o.port = 0;
    o.web_dir = web_.path();
    o.quiet = true;
    return o;
  }
  void start() {
    server_ = std::make_unique<server::Server>(options());
    server_->start();
    http_ = std::make_unique<HttpClient>(server_->port(), server_->token());
  }
  void stop() {
    if (server_) server_->stop();
    server_.reset();
  }
  void restart() {
    stop();
    start();
  }

  const HttpClient& http() const { return *http_; }
  std::uint16_t port() const { return server_->port(); }
  const std::string& token() const { return server_->token(); }
  const fs::path& root() const { return root_.path(); }

  // GET path; the answer must be 200 with a JSON body.
  Json get_json(const std::string& target) const {
    HttpResponse r = http().get(target);
    EXPECT_EQ(r.status, 200) << target << ": " << r.body << r.transport_error;
    return r.status == 200 ? r.json() : Json();
  }
  Json post_json(const std::string& target, const Json& body) const {
    HttpResponse r = http().post(target, body);
    EXPECT_EQ(r.status, 200) << target << " " << body.dump() << ": " << r.body
                             << r.transport_error;
    return r.status == 200 ? r.json() : Json();
  }
  Json document_op(const Json& op) const { return post_json("/api/document", op); }

  // The server still answers after whatever came before: nothing crashed or hung.
  void expect_alive() const {
    HttpResponse r = http().get("/api/methods");
    EXPECT_EQ(r.status, 200) << "the server stopped answering: " << r.transport_error;
  }

  // The index of the TF with this id in a document's "tfs".
  static std::size_t tf_index(const Json& document, const std::string& id) {
    const Json& tfs = document.at("tfs");
    for (std::size_t i = 0; i < tfs.size(); ++i)
      if (tfs[i].at("id") == id) return i;
    ADD_FAILURE() << "the document has no TF '" << id << "'";
    return 0;
  }

 private:
  TempDir root_, web_;
  std::unique_ptr<server::Server> server_;
  std::unique_ptr<HttpClient> http_;
};

// A rectangle over value × |∇f| of the default document's `widgets` space, covering the
// middle 70 % of the value range and the whole |∇f| axis: most of the sphere's boundary arc.
inline Json middle_widget(const Json& document, double opacity = 0.9) {
  const Json* space = nullptr;
  for (const Json& s : document.at("spaces"))
    if (s.at("id") == "value-gradmag") space = &s;
  if (!space) throw std::runtime_error("the document has no space value-gradmag");
  const Json& ax = space->at("axes")[0];
  const Json& ay = space->at("axes")[1];
  const double x0 = ax.at("min").get<double>(), x1 = ax.at("max").get<double>();
  const double y0 = ay.at("min").get<double>(), y1 = ay.at("max").get<double>();
  return {{"shape", "rectangle"},
          {"centre", {0.5 * (x0 + x1), y0 + 0.5 * (y1 - y0)}},
          {"half", {0.35 * (x1 - x0), 0.5 * (y1 - y0)}},
          {"colour", {1.0, 0.1, 0.1}},
          {"opacity", opacity},
          {"softness", 0.2}};
}

}  // namespace volsig::test

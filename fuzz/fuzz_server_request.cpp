// SPDX-License-Identifier: MIT
// The designer's requests, as the server handles them (docs/SERVER.md): the input's
// first byte picks the handler, the rest is the JSON body (or WebSocket message) it gets.
//   0 POST /api/document and WebSocket "edit": Workspace::operate
//   1 POST /api/estimator: Workspace::set_estimator
//   2 POST /api/histogram and WebSocket "histogram": histogram_from_json
//   3 POST /api/render and WebSocket "render": render_from_json
//   4 POST /api/presets: Workspace::save_preset
//   5 POST /api/open: Workspace::open
//   6 a WebSocket message, whole: read_ws_message (limits, JSON, "type" and "id"), then
//     its handler as above (a cancel has nothing more to parse)
// Each must answer or throw volsig::Error (a 400 with its field); anything else is a
// finding. The workspace is a real one, over a small grid written at start-up.
// "auto-boundary" only has its emphasis parsed: the rest of it is computation.
#include <cstdint>
#include <memory>
#include <string>

#include "fuzz_support.hpp"
#include "server/hub.hpp"
#include "server/request_json.hpp"
#include "server/workspace.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"
#include "volsig/json_limits.hpp"
#include "volsig/tf.hpp"

namespace {

using volsig::server::detail::json;

volsig::server::detail::Workspace& workspace() {
  static const std::unique_ptr<volsig::server::detail::Workspace> w = [] {
    // A 6³ grid with a blurred boundary: every estimator and histogram has data to see.
    volsig::Dataset d;
    volsig::GridGeometry g;
    g.dims = {6, 6, 6};
    d.geometry = g;
    volsig::ScalarField f;
    f.name = "f";
    for (int z = 0; z < 6; ++z)
      for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 6; ++x) f.values.push_back(static_cast<float>(x * x + y * y + z * z) / 75.0f);
    volsig::update_stats(f);
    d.steps.push_back(std::move(f));
    const auto dir = volsig::fuzz::scratch() / "root";
    std::filesystem::create_directories(dir);
    volsig::io::write(d, dir / "grid.nrrd");
    volsig::server::Options o;
    o.inputs = {(dir / "grid.nrrd").string()};
    o.data_root = dir;
    o.quiet = true;
    return std::make_unique<volsig::server::detail::Workspace>(o, [](const json&) {});
  }();
  return *w;
}

}  // namespace

// The workspace opens its dataset and computes the default document once, before the
// first input (so that its time is not the first input's).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  workspace();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  auto& w = workspace();
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const auto session = w.session();
    if (data[0] % 7 == 6) {
      const auto m = volsig::server::detail::read_ws_message(text, volsig::server::detail::kMaxMessageBytes);
      if (m.type == "render") volsig::server::detail::render_from_json(m.body, session->dataset());
      if (m.type == "histogram")
        volsig::server::detail::histogram_from_json(m.body, session->estimator(), session->dataset());
      if (m.type == "edit" && volsig::server::detail::string_member(m.body, "", "op", "") != "auto-boundary")
        w.operate(m.body);
      return 0;
    }
    const json body = volsig::server::detail::parse_object(text);  // the size and depth limits too
    switch (data[0] % 7) {
      case 0:
        // An automatic boundary TF computes a 256×256×64 histogram volume (0.85 s in
        // release): its parameters are parsed here, the computation is left out.
        if (volsig::server::detail::string_member(body, "", "op", "") == "auto-boundary")
          volsig::tf::parse_emphasis(volsig::server::detail::string_member(body, "", "emphasis", "tent:1"), "emphasis");
        else
          w.operate(body);
        break;
      case 1: w.set_estimator(body); break;
      case 2: volsig::server::detail::histogram_from_json(body, session->estimator(), session->dataset()); break;
      case 3: volsig::server::detail::render_from_json(body, session->dataset()); break;
      case 4: w.save_preset(body); break;
      default: w.open(body); break;
    }
  } catch (const volsig::Error&) {
  }
  return 0;
}

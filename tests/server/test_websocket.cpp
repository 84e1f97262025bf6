// SPDX-License-Identifier: MIT
// docs/SERVER.md "WebSocket /api/ws": hello, edits acknowledged and pushed to every tab,
// histograms and frames in the binary layout, renders replacing older ones, and a burst
// of 1,000 edits on one socket (all answered, nothing lost, memory flat).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <string>

#include "server/histogram_wire.hpp"
#include "server/png_decode.hpp"
#include "server/server_fixture.hpp"
#include "volsig/statistics.hpp"

namespace volsig::test {
namespace {

Json render_message(std::int64_t id, int width, int height, const std::string& quality) {
  return {{"type", "render"}, {"id", id},
          {"camera", {{"azimuth", 30}, {"elevation", 20}, {"zoom", 1}, {"pan", {0, 0}},
                      {"width", width}, {"height", height}, {"orthographic", false}}},
          {"quality", quality}, {"format", "png"}, {"shading", true}, {"step_length", 0.5},
          {"node", ""}, {"step", 0}};
}

// A binary frame message: the header as a histogram's, the image bytes from byte 4 + n.
struct WireFrame {
  Json header;
  std::string image;
};
WireFrame decode_frame(const std::string& bytes) {
  WireFrame f;
  if (bytes.size() < 8) return f;
  auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])); };
  const std::uint32_t n = byte(0) | byte(1) << 8 | byte(2) << 16 | byte(3) << 24;
  EXPECT_EQ((4 + n) % 8, 0u);
  f.header = Json::parse(bytes.substr(4, n));
  f.image = bytes.substr(4 + static_cast<std::size_t>(n));
  return f;
}

// VmRSS of this process (the server runs in it), in bytes.
std::uint64_t resident_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  ADD_FAILURE() << "no VmRSS in /proc/self/status";
  return 0;
}

class ServerWebSocket : public ServerTest {
 protected:
  // After an edit on `ws`: its ack and the change pushed to it, in whichever order.
  static std::pair<Json, Json> ack_and_change(WsClient& ws, std::int64_t id) {
    Json ack, change;
    while (ack.is_null() || change.is_null()) {
      const WsMessage m = ws.read();
      if (m.closed) {
        ADD_FAILURE() << "closed while waiting for the ack of " << id;
        break;
      }
      const Json j = m.binary ? Json() : m.json();
      if (m.type() == "ack" && j.value("id", std::int64_t{-1}) == id) ack = j;
      if (m.type() == "change") change = j;
      if (m.type() == "error") {
        ADD_FAILURE() << m.data;
        break;
      }
    }
    return {ack, change};
  }

  // Adds one widget over HTTP; returns the document answer.
  Json add_widget() const {
    const Json doc = get_json("/api/document")["document"];
    return document_op({{"op", "patch"},
                        {"patch", {{{"op", "add"},
                                    {"path", "/tfs/" + std::to_string(tf_index(doc, "widgets")) + "/widgets/-"},
                                    {"value", middle_widget(doc)}}}},
                        {"label", "add widget"}});
  }
};

TEST_F(ServerWebSocket, HelloNamesRevisionAndDataset) {
  WsClient ws(port(), token());
  const WsMessage m = ws.read();
  ASSERT_EQ(m.type(), "hello") << m.data;
  const Json hello = m.json();
  EXPECT_EQ(hello.value("revision", -1), get_json("/api/document").value("revision", -2));
  EXPECT_NE(hello.value("dataset", "").find(kGridFile), std::string::npos) << hello.dump();
  // The token may come in the Authorization header instead of the query.
  WsClient header(port(), token(), {.token_in_query = false, .origin = std::nullopt});
  EXPECT_EQ(header.read().type(), "hello");
}

// Messages the socket cannot dispatch are answered with an error naming the field, and
// the message's id wherever it has one; the socket stays open for the next.
TEST_F(ServerWebSocket, BadMessagesAreErrorsWithTheirIds) {
  WsClient ws(port(), token());
  ASSERT_EQ(ws.read().type(), "hello");
  struct Case {
    std::string text;
    Json id;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"not json", nullptr, ""},
      {"[1, 2]", nullptr, ""},
      {R"({"id": 7})", 7, "type"},
      {R"({"id": "x", "type": 3})", "x", "type"},
      {R"({"id": 8, "type": "fly"})", 8, "type"},
      {std::string(300, '[') + std::string(300, ']'), nullptr, ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text.substr(0, 40));
    const WsMessage m = ws.send_and_read(c.text);
    ASSERT_EQ(m.type(), "error") << m.data;
    const Json j = m.json();
    EXPECT_EQ(j.value("id", Json()), c.id) << m.data;
    EXPECT_EQ(j.value("field", std::string("?")), c.field) << m.data;
  }
  // Still open: a good message is answered.
  const WsMessage ok = ws.send_and_read(R"({"id": 9, "type": "cancel"})");
  EXPECT_EQ(ok.type(), "cancelled") << ok.data;
}

TEST_F(ServerWebSocket, EditIsPushedToTheOtherTab) {
  WsClient a(port(), token()), b(port(), token());
  ASSERT_EQ(a.read().type(), "hello");
  ASSERT_EQ(b.read().type(), "hello");
  const Json d0 = get_json("/api/document");
  const std::size_t w = tf_index(d0["document"], "widgets");
  a.send({{"type", "edit"}, {"id", 1}, {"op", "patch"}, {"label", "add widget"},
          {"patch", {{{"op", "add"}, {"path", "/tfs/" + std::to_string(w) + "/widgets/-"},
                      {"value", middle_widget(d0["document"])}}}}});
  const auto [ack, own_change] = ack_and_change(a, 1);
  EXPECT_EQ(ack.value("revision", -1), d0.value("revision", -2) + 1);
  const Json now = get_json("/api/document");
  const Json change = b.read_until("change");
  EXPECT_EQ(change.value("revision", -1), ack.value("revision", -2));
  EXPECT_EQ(change.value("kind", ""), "edit");
  EXPECT_EQ(change.value("label", ""), "add widget");
  EXPECT_TRUE(change.value("can_undo", false));
  EXPECT_EQ(change["document"], now["document"]);
  // The tab that made it hears it too.
  EXPECT_EQ(own_change["document"], now["document"]);

  // An undo from the other tab, and an HTTP edit: both pushed.
  b.send({{"type", "edit"}, {"id", 2}, {"op", "undo"}});
  const auto [undo_ack, b_undo] = ack_and_change(b, 2);
  EXPECT_EQ(b_undo.value("kind", ""), "undo");
  const Json undo = a.read_until("change");
  EXPECT_EQ(undo.value("kind", ""), "undo");
  EXPECT_EQ(undo.value("revision", -1), undo_ack.value("revision", -2));
  EXPECT_EQ(undo["document"], d0["document"]);
  document_op({{"op", "redo"}});
  const Json redo = a.read_until("change");
  EXPECT_EQ(redo.value("kind", ""), "redo");
  EXPECT_EQ(redo["document"], now["document"]);
  EXPECT_EQ(b.read_until("change")["kind"], "redo");
}

TEST_F(ServerWebSocket, HistogramIsTheSameAsOverHttp) {
  WsClient ws(port(), token());
  ASSERT_EQ(ws.read().type(), "hello");
  const Json request = {{"quantities", {"value", "gradmag"}}, {"bins", {64, 32}}};
  Json message = request;
  message["type"] = "histogram";
  message["id"] = 5;
  ws.send(message);
  WsMessage m = ws.read();
  while (!m.closed && !m.binary) {
    if (m.type() == "progress") {
      EXPECT_EQ(m.json().value("id", -1), 5) << m.data;
    }
    ASSERT_NE(m.type(), "error") << m.data;
    m = ws.read();
  }
  ASSERT_TRUE(m.binary) << "closed " << m.close_code;
  const WireHistogram w = decode_histogram(m.data);
  EXPECT_EQ(w.header.value("id", -1), 5);
  stats::HistogramRequest lib;
  lib.bins_x = 64;
  lib.bins_y = 32;
  expect_same_histogram(w, stats::compute_histogram(io::read(root() / kGridFile), lib).histogram);
  const WireHistogram h = decode_histogram(http().post("/api/histogram", request).body);
  EXPECT_EQ(w.counts, h.counts);

  // Cancelling a histogram that is done (or unknown) still answers.
  ws.send({{"type", "cancel"}, {"id", 5}});
  const WsMessage c = ws.read();
  EXPECT_TRUE(c.type() == "cancelled" || c.type() == "error") << c.data;
}

TEST_F(ServerWebSocket, RenderFramesAndProgressive) {
  WsClient ws(port(), token());
  ASSERT_EQ(ws.read().type(), "hello");
  ws.send(render_message(3, 96, 64, "full"));
  WsMessage m = ws.read();
  while (!m.closed && !m.binary) m = ws.read();
  ASSERT_TRUE(m.binary);
  const WireFrame f = decode_frame(m.data);
  EXPECT_EQ(f.header.value("type", ""), "frame");
  EXPECT_EQ(f.header.value("id", -1), 3);
  EXPECT_EQ(f.header.value("quality", ""), "full");
  EXPECT_EQ(f.header.value("revision", -1), get_json("/api/document").value("revision", -2));
  Json http_request = render_message(3, 96, 64, "full");
  http_request.erase("type");
  http_request.erase("id");
  EXPECT_EQ(f.image, http().post("/api/render", http_request).body) << "the same frame as over HTTP";
  const DecodedImage image = decode_png(f.image);
  EXPECT_EQ(image.width, 96);
  EXPECT_EQ(image.height, 64);

  // progressive: the preview, then the full frame, for one id.
  ws.send(render_message(4, 96, 64, "progressive"));
  std::vector<std::string> qualities;
  while (qualities.empty() || qualities.back() != "full") {
    WsMessage p = ws.read();
    ASSERT_FALSE(p.closed);
    if (!p.binary) continue;
    const WireFrame pf = decode_frame(p.data);
    EXPECT_EQ(pf.header.value("id", -1), 4);
    qualities.push_back(pf.header.value("quality", ""));
  }
  ASSERT_EQ(qualities.size(), 2u);
  EXPECT_EQ(qualities[0], "preview");
}

TEST_F(ServerWebSocket, NewerRenderReplacesTheOlder) {
  WsClient ws(port(), token());
  ASSERT_EQ(ws.read().type(), "hello");
  ws.send(render_message(10, 768, 768, "full"));
  ws.send(render_message(11, 64, 48, "full"));
  bool newer_seen = false;
  while (!newer_seen) {
    WsMessage m = ws.read();
    ASSERT_FALSE(m.closed);
    if (!m.binary) continue;
    const std::int64_t id = decode_frame(m.data).header.value("id", -1);
    if (id == 11) {
      newer_seen = true;
    } else {
      EXPECT_EQ(id, 10);
    }
  }
  // An edit now: the answer comes after any frame still queued, and none of render 10 may
  // follow render 11 (it was finished or cancelled before 11 ran).
  ws.send({{"type", "edit"}, {"id", 12}, {"op", "patch"},
           {"patch", {{{"op", "replace"}, {"path", "/name"}, {"value", "x"}}}}});
  ws.read_until("ack", 12, [](const WsMessage& m) {
    if (m.binary) ADD_FAILURE() << "a frame after the newer render's: " << decode_frame(m.data).header.dump();
  });
}

// A drag's edit carries its render; on release the page waits for the edit's ack and then
// asks for a progressive frame. That request is the newer one, so its full frame must come:
// the edit's render has to claim its place in the lane before the ack goes out, or a
// request that overtakes it is superseded by it and the page waits for a frame never sent.
TEST_F(ServerWebSocket, RenderAskedAfterAnEditsAckReplacesTheEditsRender) {
  add_widget();
  const Json start = get_json("/api/document");
  const std::string path =
      "/tfs/" + std::to_string(tf_index(start["document"], "widgets")) + "/widgets/0/opacity";
  WsClient ws(port(), token());
  ASSERT_EQ(ws.read().type(), "hello");
  const int rounds = kSanitized ? 8 : 40;
  for (int round = 0; round < rounds; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const std::int64_t edit_id = 100 + 3 * round;
    const std::int64_t drag_frame = edit_id + 1;
    const std::int64_t release_frame = edit_id + 2;
    Json drag_render = render_message(drag_frame, 64, 48, "preview");
    drag_render.erase("type");
    ws.send({{"type", "edit"}, {"id", edit_id}, {"op", "patch"}, {"label", "opacity"}, {"merge", round > 0},
             {"patch", {{{"op", "replace"}, {"path", path}, {"value", 0.3 + 0.01 * round}}}},
             {"render", drag_render}});
    bool release_seen = false;
    ws.read_until("ack", edit_id, [&](const WsMessage& m) {
      if (m.type() == "error") ADD_FAILURE() << m.data;
    });
    ws.send(render_message(release_frame, 64, 48, "progressive"));
    for (;;) {
      const WsMessage m = ws.read();
      ASSERT_FALSE(m.closed) << "closed before the release's full frame";
      if (!m.binary) {
        ASSERT_NE(m.type(), "error") << m.data;
        continue;
      }
      const Json header = decode_frame(m.data).header;
      const std::int64_t id = header.value("id", std::int64_t{-1});
      if (id == drag_frame) {
        EXPECT_FALSE(release_seen) << "the drag's frame came after the release's";
        continue;
      }
      ASSERT_EQ(id, release_frame) << header.dump();
      release_seen = true;
      if (header.value("quality", "") == "full") break;
    }
  }
}

TEST_F(ServerWebSocket, ThousandEditsAtOnce) {
  add_widget();
  const Json start = get_json("/api/document");
  const std::string path =
      "/tfs/" + std::to_string(tf_index(start["document"], "widgets")) + "/widgets/0/opacity";
  auto value_of = [](int i) { return static_cast<double>((i * 37) % 101) / 100.0; };

  WsClient ws(port(), token());
  ASSERT_EQ(ws.read().type(), "hello");
  std::int64_t revision = start.at("revision").get<std::int64_t>();
  std::uint64_t rss_after_first = 0;

  // Under the sanitizers (every allocation and copy checked, about 50× slower here) one
  // batch of 100 edits is enough to find memory errors; the release build sends 2 × 1,000.
  const int batches = kSanitized ? 1 : 2;
  const int count = kSanitized ? 100 : 1000;
  for (int batch = 0; batch < batches; ++batch) {
    SCOPED_TRACE("batch " + std::to_string(batch));
    const int first_id = 1000 * (batch + 1);
    std::vector<std::string> messages;
    for (int i = 0; i < count; ++i)
      messages.push_back(Json{{"type", "edit"}, {"id", first_id + i}, {"op", "patch"}, {"label", "opacity"},
                              {"patch", {{{"op", "replace"}, {"path", path}, {"value", value_of(first_id + i)}}}}}
                             .dump());
    std::map<std::int64_t, std::int64_t> acked;  // id → revision
    std::map<std::int64_t, std::string> errors;
    std::set<std::int64_t> twice;
    bool closed = false;
    const bool done = ws.exchange(messages, [&](const WsMessage& m) {
      if (m.closed) {
        closed = true;
        return true;
      }
      const std::string type = m.type();
      if (type == "ack" || type == "error") {
        const Json j = m.json();
        const std::int64_t id = j.value("id", std::int64_t{-1});
        if (acked.count(id) || errors.count(id)) twice.insert(id);
        if (type == "ack") acked[id] = j.value("revision", std::int64_t{-1});
        else errors[id] = j.value("error", "");
      }
      return acked.size() + errors.size() >= static_cast<std::size_t>(count);
    });
    ASSERT_FALSE(closed) << "the server closed the socket";
    ASSERT_TRUE(done);
    EXPECT_TRUE(twice.empty()) << twice.size() << " ids answered twice";
    for (int i = 0; i < count; ++i)
      EXPECT_TRUE(acked.count(first_id + i) || errors.count(first_id + i)) << "no answer for " << first_id + i;
    if (!errors.empty()) std::cerr << errors.size() << " edits refused, e.g.: " << errors.begin()->second << "\n";
    ASSERT_FALSE(acked.empty());
    // One socket's edits are applied in order: revisions rise with the ids.
    std::int64_t last_revision = revision;
    for (const auto& [id, r] : acked) {
      EXPECT_GT(r, last_revision) << "id " << id;
      last_revision = r;
    }
    const Json now = get_json("/api/document");
    EXPECT_EQ(now.value("revision", std::int64_t{-1}), revision + static_cast<std::int64_t>(acked.size()));
    EXPECT_EQ(now["document"].at(Json::json_pointer(path)).get<double>(), value_of(static_cast<int>(acked.rbegin()->first)));
    revision = now.value("revision", std::int64_t{-1});
    expect_alive();

    if (batch == 0) rss_after_first = resident_bytes();
  }
  // Memory figures under the sanitizers (shadow memory, quarantine) are not the program's.
  if (kSanitized) return;
  const std::uint64_t rss_after_second = resident_bytes();
  const std::int64_t growth = static_cast<std::int64_t>(rss_after_second) - static_cast<std::int64_t>(rss_after_first);
  EXPECT_LT(growth, std::int64_t{64} << 20) << "resident memory grew by " << growth / (1 << 20)
                                            << " MiB over the second 1,000 edits";
}

}  // namespace
}  // namespace volsig::test

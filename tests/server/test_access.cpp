// SPDX-License-Identifier: MIT
// docs/SERVER.md "Access and bad input": the token, DNS rebinding, sizes, JSON errors,
// paths out of the data root, unknown paths and methods. After each refusal the server
// must still answer (nothing crashed, nothing changed).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "server/server_fixture.hpp"

namespace volsig::test {
namespace {

using Headers = std::vector<std::pair<std::string, std::string>>;

HttpRequest request(const std::string& method, const std::string& target, Headers headers = {},
                    std::string body = {}) {
  HttpRequest r;
  r.method = method;
  r.target = target;
  r.headers = std::move(headers);
  r.body = std::move(body);
  return r;
}

// Every error body is {"error": "one line", "field": "…"} (docs/SERVER.md).
void expect_error_body(const HttpResponse& r) {
  const Json j = Json::parse(r.body, nullptr, false);
  ASSERT_TRUE(j.is_object()) << "error body is not a JSON object: " << r.body;
  ASSERT_TRUE(j.contains("error") && j["error"].is_string()) << r.body;
  EXPECT_FALSE(j["error"].get<std::string>().empty()) << r.body;
  EXPECT_EQ(j["error"].get<std::string>().find('\n'), std::string::npos) << r.body;
  ASSERT_TRUE(j.contains("field") && j["field"].is_string()) << r.body;
}

void expect_status(const HttpResponse& r, int status, const std::string& what) {
  EXPECT_EQ(r.status, status) << what << ": " << r.body << r.transport_error;
  if (r.status == status) expect_error_body(r);
}

class ServerAccess : public ServerTest {
 protected:
  std::string bearer() const { return "Bearer " + token(); }
  std::string here() const { return "127.0.0.1:" + std::to_string(port()); }
  HttpResponse with_token(const std::string& method, const std::string& target,
                          Headers extra = {}, std::string body = {}) const {
    extra.emplace_back("Authorization", bearer());
    return http().send(request(method, target, std::move(extra), std::move(body)));
  }
};

TEST_F(ServerAccess, NoTokenIs401) {
  for (const char* target : {"/api/methods", "/api/state", "/api/document", "/"}) {
    expect_status(http().send(request("GET", target)), 401, target);
    expect_alive();
  }
  expect_status(http().send(request("POST", "/api/document", {}, R"({"op": "undo"})")), 401,
                "POST /api/document");
  EXPECT_EQ(ws_handshake_status(port(), "/api/ws", {}), 401);
  expect_alive();
}

TEST_F(ServerAccess, WrongTokenIs403) {
  const std::string wrong(token().size(), token()[0] == 'a' ? 'b' : 'a');
  expect_status(http().send(request("GET", "/api/methods", {{"Authorization", "Bearer " + wrong}})),
                403, "wrong bearer token");
  expect_status(http().send(request("GET", "/api/methods?token=" + wrong)), 403,
                "wrong query token");
  expect_status(http().send(request("GET", "/api/methods", {{"Cookie", "volsig_token=" + wrong}})),
                403, "wrong cookie");
  // A prefix of the token is not the token (a comparison that stops early would pass it).
  expect_status(http().send(request("GET", "/api/methods?token=" + token().substr(0, 8))), 403,
                "token prefix");
  EXPECT_EQ(ws_handshake_status(port(), "/api/ws?token=" + wrong, {}), 403);
  expect_alive();
}

TEST_F(ServerAccess, TokenIsAcceptedByQueryHeaderAndCookie) {
  EXPECT_EQ(token().size(), 32u) << "128 random bits in hex";
  EXPECT_EQ(token().find_first_not_of("0123456789abcdefABCDEF"), std::string::npos) << token();
  HttpResponse q = http().send(request("GET", "/api/methods?token=" + token()));
  EXPECT_EQ(q.status, 200) << q.body;
  HttpResponse h = http().send(request("GET", "/api/methods", {{"Authorization", bearer()}}));
  EXPECT_EQ(h.status, 200) << h.body;
  HttpResponse c = http().send(request("GET", "/api/methods", {{"Cookie", "volsig_token=" + token()}}));
  EXPECT_EQ(c.status, 200) << c.body;
  EXPECT_EQ(q.body, h.body);
  EXPECT_EQ(q.body, c.body);
  // Another cookie beside it does not hide it.
  HttpResponse c2 = http().send(
      request("GET", "/api/methods", {{"Cookie", "theme=dark; volsig_token=" + token()}}));
  EXPECT_EQ(c2.status, 200) << c2.body;
}

TEST_F(ServerAccess, PageLoadWithTokenSetsTheCookie) {
  HttpResponse page = http().send(request("GET", "/?token=" + token()));
  ASSERT_EQ(page.status, 200) << page.body;
  EXPECT_EQ(page.body, kIndexHtml) << "the page comes from Options::web_dir";
  const std::string cookie = page.header("set-cookie");
  EXPECT_NE(cookie.find("volsig_token=" + token()), std::string::npos) << cookie;
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos) << cookie;
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos) << cookie;
  // The page then loads with the cookie alone (a reload without ?token=).
  HttpResponse again = http().send(request("GET", "/", {{"Cookie", "volsig_token=" + token()}}));
  EXPECT_EQ(again.status, 200) << again.body;
}

TEST_F(ServerAccess, ForeignHostIs403) {
  const std::string p = std::to_string(port());
  const std::vector<std::string> foreign = {
      "evil.example:" + p, "evil.example",
      "127.0.0.1:" + std::to_string(port() == 65535 ? 1 : port() + 1),
      "127.0.0.1.evil.example:" + p};
  for (const std::string& host : foreign) {
    expect_status(with_token("GET", "/api/methods", {{"Host", host}}), 403, "Host " + host);
    expect_alive();
  }
  EXPECT_EQ(ws_handshake_status(port(), "/api/ws?token=" + token(), {{"Host", "evil.example:" + p}}),
            403);
  for (const std::string& host : std::vector<std::string>{"localhost:" + p, "127.0.0.1:" + p}) {
    HttpResponse r = with_token("GET", "/api/methods", {{"Host", host}});
    EXPECT_EQ(r.status, 200) << "Host " << host << ": " << r.body;
  }
}

TEST_F(ServerAccess, ForeignOriginIs403) {
  const std::string p = std::to_string(port());
  const std::vector<std::string> foreign = {"http://evil.example", "http://evil.example:" + p,
                                            "https://127.0.0.1:" + p, "null"};
  for (const std::string& origin : foreign) {
    expect_status(with_token("GET", "/api/methods", {{"Origin", origin}}), 403, "Origin " + origin);
    expect_status(with_token("POST", "/api/document", {{"Origin", origin}}, R"({"op": "undo"})"),
                  403, "POST with Origin " + origin);
    EXPECT_EQ(ws_handshake_status(port(), "/api/ws?token=" + token(), {{"Origin", origin}}), 403)
        << origin;
    expect_alive();
  }
  for (const std::string& origin :
       std::vector<std::string>{"http://127.0.0.1:" + p, "http://localhost:" + p}) {
    HttpResponse r = with_token("GET", "/api/methods", {{"Origin", origin}});
    EXPECT_EQ(r.status, 200) << "Origin " << origin << ": " << r.body;
    EXPECT_EQ(ws_handshake_status(port(), "/api/ws?token=" + token(), {{"Origin", origin}}), 101)
        << origin;
  }
}

TEST_F(ServerAccess, BodyOver8MiBIs413) {
  const Json before = get_json("/api/document");
  HttpRequest big = request("POST", "/api/document", {{"Authorization", bearer()}},
                            std::string((std::size_t{8} << 20) + 1, ' '));
  big.answer_may_precede_body = true;
  expect_status(http().send(big), 413, "8 MiB + 1 byte");
  expect_alive();
  // Just under the limit is read: valid JSON padded with whitespace.
  std::string padded = R"({"op": "patch", "patch": [], "label": "nothing"})";
  padded.resize((std::size_t{8} << 20) - 1024, ' ');
  HttpResponse under = with_token("POST", "/api/document", {}, padded);
  EXPECT_NE(under.status, 413) << under.body;
  EXPECT_NE(under.status, 0) << under.transport_error;
  expect_alive();
  EXPECT_EQ(get_json("/api/document")["document"], before["document"]);
}

TEST_F(ServerAccess, HeadersOver16KiBAreRefused) {
  HttpResponse r = with_token("GET", "/api/methods", {{"X-Filler", std::string(20 << 10, 'x')}});
  EXPECT_TRUE(r.status == 0 || r.status >= 400) << r.status << " " << r.body;
  expect_alive();
}

TEST_F(ServerAccess, WebSocketMessageOver1MiBClosesWith1009) {
  {
    WsClient ws(port(), token());
    EXPECT_EQ(ws.read().type(), "hello");
    Json edit = {{"type", "edit"}, {"id", 1}, {"op", "patch"}, {"patch", Json::array()},
                 {"label", std::string((std::size_t{1} << 20) + 16, 'x')}};
    WsMessage m = ws.send_and_read(edit.dump());
    while (!m.closed) m = ws.read();  // anything sent before the close
    EXPECT_EQ(m.close_code, 1009) << m.error;
  }
  expect_alive();
  // A new connection works.
  WsClient again(port(), token());
  EXPECT_EQ(again.read().type(), "hello");
}

TEST_F(ServerAccess, MalformedJsonIs400WithEmptyField) {
  for (const char* target :
       {"/api/document", "/api/render", "/api/histogram", "/api/open", "/api/estimator", "/api/presets"}) {
    for (const char* body : {"{not json", "[1, 2", "\"unterminated", "{\"op\": }"}) {
      HttpResponse r = with_token("POST", target, {}, body);
      expect_status(r, 400, std::string(target) + " " + body);
      EXPECT_EQ(r.error_field(), "") << target << " " << body << ": " << r.body;
    }
    expect_alive();
  }
}

TEST_F(ServerAccess, DeeplyNestedJsonIs400AndTheSocketSaysSo) {
  // 100,000 nested arrays in 200 KB: within the size limits, refused for its depth.
  const std::string deep = "{\"op\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  for (const char* target : {"/api/document", "/api/render", "/api/histogram"}) {
    HttpResponse r = with_token("POST", target, {}, deep);
    expect_status(r, 400, target);
    EXPECT_NE(r.body.find("nests deeper than 64"), std::string::npos) << target << ": " << r.body;
  }
  WsClient ws(port(), token());
  EXPECT_EQ(ws.read().type(), "hello");
  ws.send_text("{\"type\": \"edit\", \"id\": 3, \"patch\": " + std::string(50000, '[') +
               std::string(50000, ']') + "}");
  const Json e = ws.read_until("error");
  EXPECT_NE(e.value("error", "").find("nests deeper than 64"), std::string::npos) << e.dump();
  // Depth at the limit is only JSON: the socket goes on answering.
  ws.send({{"type", "frobnicate"}, {"id", 4}});
  ws.read_until("error", 4);
  expect_alive();
}

TEST_F(ServerAccess, WrongMemberTypeNamesItsPath) {
  struct Case {
    const char* target;
    Json body;
    const char* field;
  };
  const std::vector<Case> cases = {
      {"/api/render", {{"camera", {{"width", "512"}, {"height", 64}}}, {"quality", "full"}},
       "camera.width"},
      {"/api/render", {{"camera", {{"width", 64}, {"height", 64}, {"azimuth", "left"}}}},
       "camera.azimuth"},
      {"/api/render", {{"camera", {{"width", 64}, {"height", 64}}}, {"quality", "best"}}, "quality"},
      {"/api/render", {{"camera", {{"width", 64}, {"height", 64}}}, {"step_length", "long"}},
       "step_length"},
      {"/api/document",
       {{"op", "patch"}, {"patch", {{{"op", 7}, {"path", "/name"}, {"value", "x"}}}}},
       "patch[0].op"},
      {"/api/document", {{"op", "patch"}, {"patch", "not a patch"}}, "patch"},
      {"/api/histogram", {{"quantities", "value"}, {"bins", {64}}}, "quantities"},
      {"/api/histogram", {{"quantities", {"value"}}, {"bins", "many"}}, "bins"},
      {"/api/open", {{"path", 7}}, "path"},
      {"/api/estimator", {{"k", "many"}}, "k"},
  };
  for (const Case& c : cases) {
    HttpResponse r = with_token("POST", c.target, {}, c.body.dump());
    expect_status(r, 400, std::string(c.target) + " " + c.body.dump());
    EXPECT_EQ(r.error_field(), c.field) << c.target << " " << c.body.dump() << ": " << r.body;
    expect_alive();
  }
}

TEST_F(ServerAccess, InvalidPatchIs400AndChangesNothing) {
  const Json before = get_json("/api/document");
  // Opacity out of [0, 1]: the result does not validate.
  const std::size_t curve = tf_index(before["document"], "curve");
  HttpResponse r = with_token(
      "POST", "/api/document", {},
      Json{{"op", "patch"},
           {"patch", {{{"op", "replace"}, {"path", "/tfs/" + std::to_string(curve) + "/opacity/0"},
                       {"value", {0.5, 7.0}}}}}}
          .dump());
  expect_status(r, 400, "opacity 7");
  // The member that does not validate, by its path in the document.
  EXPECT_EQ(r.error_field(), "document.tfs[" + std::to_string(curve) + "].opacity[0][1]") << r.body;
  // A path that is not in the document.
  HttpResponse missing = with_token(
      "POST", "/api/document", {},
      Json{{"op", "patch"}, {"patch", {{{"op", "replace"}, {"path", "/tfs/99/name"}, {"value", "x"}}}}}
          .dump());
  expect_status(missing, 400, "missing path");
  EXPECT_EQ(missing.error_field(), "patch[0]") << missing.body;  // the operation that failed
  const Json after = get_json("/api/document");
  EXPECT_EQ(after["document"], before["document"]);
  EXPECT_EQ(after["revision"], before["revision"]);
}

TEST_F(ServerAccess, UnknownDocumentOpIs400) {
  const Json before = get_json("/api/document");
  HttpResponse r = with_token("POST", "/api/document", {}, R"({"op": "frobnicate"})");
  expect_status(r, 400, "op frobnicate");
  EXPECT_EQ(r.error_field(), "op") << r.body;
  HttpResponse none = with_token("POST", "/api/document", {}, R"({"label": "no op"})");
  expect_status(none, 400, "no op");
  expect_alive();
  EXPECT_EQ(get_json("/api/document")["revision"], before["revision"]);
}

TEST_F(ServerAccess, UnknownWebSocketTypeIsAnError) {
  WsClient ws(port(), token());
  EXPECT_EQ(ws.read().type(), "hello");
  ws.send({{"type", "frobnicate"}, {"id", 7}});
  const Json e = ws.read_until("error", 7);
  EXPECT_TRUE(e["error"].is_string() && !e["error"].get<std::string>().empty()) << e.dump();
  ws.send_text("{not json");
  const Json e2 = ws.read_until("error");
  EXPECT_TRUE(e2["error"].is_string()) << e2.dump();
  // An edit with an unknown op is an error too, for its id.
  ws.send({{"type", "edit"}, {"id", 8}, {"op", "frobnicate"}});
  ws.read_until("error", 8);
  // The socket still works.
  ws.send({{"type", "edit"}, {"id", 9}, {"op", "patch"},
           {"patch", {{{"op", "replace"}, {"path", "/name"}, {"value", "still here"}}}}});
  const Json ack = ws.read_until("ack", 9);
  EXPECT_TRUE(ack["revision"].is_number_integer()) << ack.dump();
  expect_alive();
}

TEST_F(ServerAccess, OpenRefusesPathsOutOfTheDataRoot) {
  TempDir outside;
  write_test_data(outside.path());
  std::error_code ec;
  fs::create_symlink(outside.path() / kGridFile, root() / "outside.nrrd", ec);
  ASSERT_FALSE(ec) << ec.message();
  fs::create_directory_symlink(outside.path(), root() / "linked", ec);
  ASSERT_FALSE(ec) << ec.message();

  const Json before = get_json("/api/state");
  ASSERT_TRUE(before.contains("dataset")) << before.dump();
  const std::vector<std::string> refused = {
      "../x",
      "../" + outside.path().filename().string() + "/" + kGridFile,
      "./../" + std::string(kGridFile),
      outside.path().string() + "/" + kGridFile,
      (root() / kGridFile).string(),  // absolute, even inside the root
      "/etc/passwd",
      "outside.nrrd",
      std::string("linked/") + kGridFile,
      "nope.nrrd",
      "",
  };
  for (const std::string& path : refused) {
    HttpResponse r = http().post("/api/open", Json{{"path", path}});
    EXPECT_TRUE(r.status == 400 || r.status == 403 || r.status == 404)
        << "open '" << path << "': " << r.status << " " << r.body << r.transport_error;
    if (r.status >= 400) expect_error_body(r);
    expect_alive();
  }
  const Json after = get_json("/api/state");
  EXPECT_EQ(after["dataset"], before["dataset"]) << "something was opened";
  EXPECT_EQ(after["revision"], before["revision"]);

  // The listing does not offer what leads out either.
  const Json datasets = get_json("/api/datasets");
  ASSERT_TRUE(datasets.is_array()) << datasets.dump();
  for (const Json& d : datasets) {
    const std::string p = d.at("path").get<std::string>();
    EXPECT_NE(p, "outside.nrrd");
    EXPECT_NE(p.rfind("linked/", 0), 0u) << p;
    EXPECT_EQ(p.find(".."), std::string::npos) << p;
  }
}

TEST_F(ServerAccess, StaticFilesStayInTheWebFolder) {
  for (const char* target : {"/../../../../etc/passwd", "/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
                             "/..%2f..%2f..%2fetc%2fpasswd", "/static/../../../etc/passwd"}) {
    HttpResponse r = with_token("GET", target);
    EXPECT_NE(r.status, 200) << target;
    EXPECT_EQ(r.body.find("root:"), std::string::npos) << target;
    expect_alive();
  }
}

TEST_F(ServerAccess, UnknownPathIs404) {
  for (const char* target : {"/api/nothing", "/api/", "/api/document/nothing", "/no-such-file.js"}) {
    expect_status(with_token("GET", target), 404, target);
    expect_alive();
  }
  expect_status(with_token("POST", "/api/nothing", {}, "{}"), 404, "POST /api/nothing");
  expect_alive();
}

TEST_F(ServerAccess, WrongMethodIs405) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"POST", "/api/methods"}, {"DELETE", "/api/state"},   {"GET", "/api/render"},
      {"GET", "/api/histogram"}, {"PUT", "/api/document"},  {"GET", "/api/open"},
      {"POST", "/api/info"},     {"DELETE", "/api/presets"}, {"POST", "/api/export/paraview"},
  };
  for (const auto& [method, target] : cases) {
    expect_status(with_token(method, target, {}, method == "GET" || method == "DELETE" ? "" : "{}"),
                  405, method + " " + target);
    expect_alive();
  }
}

}  // namespace
}  // namespace volsig::test

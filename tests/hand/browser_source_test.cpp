// The browser source (`browser[:PORT]`) on loopback, driven by civetweb's own
// HTTP and WebSocket client: the URL line, the token on every request (403
// and counted without it), files served and refused, and landmark messages
// becoming hand samples through the stream's gate (calibration first).

#include <civetweb.h>
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <regex>

#include "support/browser_page.hpp"
#include "support/landmark_builder.hpp"
#include "support/temp_dir.hpp"
#include "support/web_client.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/hand/sample_source.hpp"

namespace vdt::hand {
namespace {

struct Opened {
  std::unique_ptr<SampleSource> source;
  int port = 0;
  std::string token;
  std::string line;
};

Opened open_browser(const std::string& uri, SourceOptions options = {}) {
  Opened o;
  options.announce = [&](const std::string& line) { o.line = line; };
  o.source = open_sample_source(uri, options);
  std::smatch m;
  const std::regex re(R"re(^\{"url": "http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]{32})"\}$)re");
  EXPECT_TRUE(std::regex_match(o.line, m, re)) << o.line;
  if (m.size() == 3) {
    o.port = std::stoi(m[1].str());
    o.token = m[2].str();
  }
  return o;
}

// The HTTP status of GET `path` (-1 when no connection).
int http_status(int port, const std::string& path) {
  char error[256] = "";
  mg_connection* c = mg_download("127.0.0.1", port, 0, error, sizeof error,
                                 "GET %s HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", path.c_str());
  if (c == nullptr)
    return -1;
  const int status = mg_get_response_info(c)->status_code;
  mg_close_connection(c);
  return status;
}

// The answers by type: "ack" to each message, "status" once on opening.
std::atomic<int> acks{0}, statuses{0};
int on_ack(mg_connection*, int, char* data, size_t length, void*) {
  const std::string_view text(data, length);
  acks += text.find(R"("type":"ack")") != std::string_view::npos ? 1 : 0;
  statuses += text.find(R"("type":"status")") != std::string_view::npos ? 1 : 0;
  return 1;
}

TEST(BrowserSource, EveryRequestNeedsTheTokenAndRefusalsAreCounted) {
  Opened b = open_browser("browser:0");
  ASSERT_GT(b.port, 0);
  EXPECT_EQ(b.source->describe(), "browser:127.0.0.1:" + std::to_string(b.port));
  EXPECT_EQ(http_status(b.port, "/?token=" + b.token), 200);
  EXPECT_EQ(http_status(b.port, "/app.js?token=" + b.token), 200);
  EXPECT_EQ(http_status(b.port, "/"), 403);
  EXPECT_EQ(http_status(b.port, "/app.js?token=0123"), 403);
  EXPECT_EQ(http_status(b.port, "/replay/x.jsonl?token=" + b.token), 404);  // no replay folder
  EXPECT_EQ(http_status(b.port, "/mp/..%2Fpackage.json?token=" + b.token), 404);
  EXPECT_EQ(http_status(b.port, "/CMakeLists.txt?token=" + b.token), 404);
  char error[256] = "";
  mg_connection* ws =
      mg_connect_websocket_client("127.0.0.1", b.port, 0, error, sizeof error, "/ws?token=bad",
                                  nullptr, on_ack, nullptr, nullptr);
  EXPECT_EQ(ws, nullptr);
  if (ws != nullptr)
    mg_close_connection(ws);
  EXPECT_EQ(b.source->counts().drops[DropReason::Token], 3u);
}

TEST(BrowserSource, LandmarkMessagesBecomeSamplesAfterTheCalibration) {
  SourceOptions options;
  options.X_WP_start = make_pose(Vector3d(0.25, 0, 0.3));
  Opened b = open_browser("browser:127.0.0.1:0?scale=2&offset=0,0,10", options);
  ASSERT_GT(b.port, 0);
  char error[256] = "";
  const std::string path = "/ws?token=" + b.token;
  acks = 0;
  statuses = 0;
  mg_connection* ws = mg_connect_websocket_client("127.0.0.1", b.port, 0, error, sizeof error,
                                                  path.c_str(), nullptr, on_ack, nullptr, nullptr);
  ASSERT_NE(ws, nullptr) << error;
  auto send = [&](const std::string& text) {
    mg_websocket_client_write(ws, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
  };
  // 2.5 s of a still open hand at 30 Hz, then a fist, a bad message, an old one.
  const int frames = 76;
  for (int i = 0; i < frames; ++i)
    send(test::mediapipe_message(i / 30.0, test::palm_facing_camera(0.5), test::uniform_flex(0)));
  send(test::mediapipe_message(2.6, test::palm_facing_camera(0.5), test::uniform_flex(0.95), {},
                               "grip_close"));
  send("{\"type\": \"landmarks\"}");
  send(test::mediapipe_message(2.55, test::palm_facing_camera(0.5), test::uniform_flex(0)));
  // The page sets the mapping (scale 1, 50 mm up); a bad mapping is refused.
  send(R"({"type": "mapping", "scale": 1, "offset_mm": [0, 0, 50]})");
  send(R"({"type": "mapping", "scale": 0, "offset_mm": [0, 0, 50]})");
  send(test::mediapipe_message(2.7, test::palm_facing_camera(0.5), test::uniform_flex(0)));
  std::vector<LiveSample> got;
  while (auto s = b.source->next(2.0)) {
    got.push_back(*s);
    if (got.size() == 18)
      break;
  }
  ASSERT_EQ(got.size(), 18u);  // t = 2.0 .. 2.5 (16 frames), the fist, the moved mapping
  EXPECT_LT((got.back().sample.X_WP.translation() - Vector3d(0.25, 0, 0.35)).norm(), 1e-6);
  got.pop_back();
  EXPECT_NEAR(got.front().sample.t, 2.0, 1e-9);
  EXPECT_LT((got.front().sample.X_WP.translation() - Vector3d(0.25, 0, 0.31)).norm(), 1e-6);
  EXPECT_GT(got.back().sample.mean_flex(), 0.8);
  EXPECT_TRUE(got.back().sample.grip_close);
  // The line recorded is the trace line of the sample.
  EXPECT_EQ(parse_trace_sample(got.back().line, {"test", 1, ""}).t, got.back().sample.t);
  for (int i = 0; i < 100 && acks < frames + 6; ++i)
    b.source->next(0.01);
  const SourceCounts c = b.source->counts();
  EXPECT_EQ(c.received, static_cast<std::uint64_t>(frames + 6));
  EXPECT_EQ(c.used, 18u);
  EXPECT_EQ(c.drops[DropReason::Malformed], 2u);
  EXPECT_EQ(c.drops[DropReason::Late], 1u);
  EXPECT_EQ(acks, frames + 6);
  EXPECT_EQ(statuses, 1);
  mg_close_connection(ws);
}

// The page link: a page that connects gets the status, the scene and the
// latest state; later states reach it; its commands are queued for the
// teaching loop, and any message it sends counts as heard.
TEST(BrowserSource, PagesGetTheSceneAndStatesAndTheirCommandsAreQueued) {
  Opened b = open_browser("browser:0");
  ASSERT_GT(b.port, 0);
  PageLink* page = b.source->page();
  ASSERT_NE(page, nullptr);
  EXPECT_FALSE(page->last_message());
  page->set_scene(R"({"type":"scene","n":1})");
  page->send_state(R"({"type":"state","n":1})");
  page->send_state(R"({"type":"state","n":2})");
  test::WebSocketClient ws(b.port, "/ws?token=" + b.token, false);
  ASSERT_TRUE(ws.ok()) << ws.status_line();
  EXPECT_NE(ws.receive_text().find(R"("type":"status")"), std::string::npos);
  EXPECT_EQ(ws.receive_text(), R"({"type":"scene","n":1})");
  EXPECT_EQ(ws.receive_text(), R"({"type":"state","n":2})");
  page->send_state(R"({"type":"state","n":3})");
  EXPECT_EQ(ws.receive_text(), R"({"type":"state","n":3})");

  ws.send_text(R"({"type": "command", "command": "verify"})");
  const Json ack = Json::parse(ws.receive_text());
  EXPECT_EQ(ack["type"], "ack");
  EXPECT_EQ(ack["command"], "verify");
  EXPECT_FALSE(ack.contains("error"));
  ws.send_text(R"({"type": "command", "command": "save"})");
  ws.receive_text();
  EXPECT_EQ(page->next_command(), PageCommand::Verify);
  EXPECT_EQ(page->next_command(), PageCommand::Save);
  EXPECT_FALSE(page->next_command());
  EXPECT_TRUE(page->last_message());
  page->send(R"({"type":"answer"})");
  EXPECT_EQ(ws.receive_text(), R"({"type":"answer"})");
  EXPECT_EQ(b.source->counts().drops.total(), 0u);
}

// The page's WebGL library and the emulated headset are served from
// web/vendor like MediaPipe (when scripts/install-deps.sh has installed them).
TEST(BrowserSource, ServesThreeJsAndIwerFromTheVendorFolder) {
  const std::filesystem::path vendor = test::web_vendor_modules();
  if (!std::filesystem::exists(vendor / "three/build/three.module.js") ||
      !std::filesystem::exists(vendor / "iwer/build/iwer.min.js"))
    GTEST_SKIP() << "three or iwer not in web/vendor (run scripts/install-deps.sh)";
  Opened b = open_browser("browser:0");
  EXPECT_EQ(http_status(b.port, "/three/three.module.js?token=" + b.token), 200);
  EXPECT_EQ(http_status(b.port, "/xr/iwer.min.js?token=" + b.token), 200);
  EXPECT_EQ(http_status(b.port, "/cell.js?token=" + b.token), 200);
  EXPECT_EQ(http_status(b.port, "/three/three.module.js"), 403);
  EXPECT_EQ(http_status(b.port, "/three/..%2F..%2Fiwer%2Fpackage.json?token=" + b.token), 404);
}

// --tls: https and wss through the TLS relay, with the same token rules.
TEST(BrowserSource, TlsServesThePageAndTheWebSocketWithTheToken) {
  const test::TempDir dir;
  const test::TlsBrowserSource b = test::open_tls_browser_source(dir.path());
  ASSERT_GT(b.port, 0);
  const auto& source = b.source;
  const int port = b.port;
  const std::string token = b.token;
  EXPECT_EQ(source->describe(), "browser:127.0.0.1:" + std::to_string(port));
  EXPECT_EQ(test::http_status_line(port, "/?token=" + token, true), "HTTP/1.1 200 OK");
  EXPECT_EQ(test::http_status_line(port, "/app.js?token=" + token, true), "HTTP/1.1 200 OK");
  EXPECT_NE(test::http_status_line(port, "/", true).find(" 403 "), std::string::npos);
  EXPECT_EQ(test::http_status_line(port, "/?token=" + token, false), "");  // no plain http
  test::WebSocketClient refused(port, "/ws?token=bad", true);
  EXPECT_FALSE(refused.ok()) << refused.status_line();
  EXPECT_NE(refused.status_line().find(" 403 "), std::string::npos) << refused.status_line();

  // The status on opening (the URI's mapping), then a landmark message over wss is answered.
  test::WebSocketClient ws(port, "/ws?token=" + token, true);
  ASSERT_TRUE(ws.ok()) << ws.status_line();
  const Json status = Json::parse(ws.receive_text());
  EXPECT_EQ(status["type"], "status");
  EXPECT_EQ(status["scale"], 1.0);
  EXPECT_EQ(status["offset_mm"], Json::array({0.0, 0.0, 0.0}));
  ASSERT_TRUE(ws.send_text(
      test::mediapipe_message(0.0, test::palm_facing_camera(0.5), test::uniform_flex(0))));
  const Json ack = Json::parse(ws.receive_text());
  EXPECT_EQ(ack["type"], "ack");
  EXPECT_EQ(ack["calibrated"], false);
  EXPECT_GT(ack["progress"].get<double>(), -1);
  const SourceCounts c = source->counts();
  EXPECT_EQ(c.drops[DropReason::Token], 2u);
  EXPECT_EQ(c.received, 3u);
}

// A missing, unreadable or mismatched certificate or key names its file.
TEST(BrowserSource, BadTlsFilesAreRefusedNamingTheFile) {
  const test::TempDir dir;
  const test::TlsFiles a = test::make_self_signed_certificate(dir.path(), "a");
  const test::TlsFiles b = test::make_self_signed_certificate(dir.path(), "b");
  const std::string garbage = dir.file("garbage.pem");
  std::ofstream(garbage) << "not a certificate\n";
  const std::string missing = dir.file("missing.pem");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {missing, a.key}, {a.cert, missing}, {garbage, a.key}, {a.cert, garbage}, {a.cert, b.key}};
  for (const auto& [cert, key] : cases) {
    SourceOptions options;
    options.tls_cert = cert;
    options.tls_key = key;
    options.announce = [](const std::string&) {};
    const std::string at_fault = cert == a.cert ? key : cert;
    try {
      open_sample_source("browser:0", options);
      ADD_FAILURE() << "no error for " << cert << " " << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, at_fault) << e.what();
      EXPECT_EQ(e.where().field, "--tls") << e.what();
    }
  }
  // TLS on another address still needs --allow-remote.
  SourceOptions options;
  options.tls_cert = a.cert;
  options.tls_key = a.key;
  options.announce = [](const std::string&) {};
  try {
    open_sample_source("browser:192.0.2.1:0", options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--allow-remote"), std::string::npos) << e.what();
  }
}

TEST(BrowserSource, BadUrisAreRefused) {
  for (const std::string uri : {"browser:", "browser:99999", "browser:x", "browser8765",
                                "browser:0?zoom=2", "browser:0?scale=-1", "browser:0?offset=1,2",
                                "browser:0?cert=a.pem", "browser:192.0.2.1:0"}) {
    SourceOptions options;
    options.announce = [](const std::string&) {};
    EXPECT_THROW(open_sample_source(uri, options), InputError) << uri;
  }
}

}  // namespace
}  // namespace vdt::hand

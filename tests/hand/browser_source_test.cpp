// The browser source (`browser[:PORT]`) on loopback, driven by civetweb's own
// HTTP and WebSocket client: the URL line, the token on every request (403
// and counted without it), files served and refused, and landmark messages
// becoming hand samples through the stream's gate (calibration first).

#include <civetweb.h>
#include <gtest/gtest.h>

#include <atomic>
#include <regex>

#include "support/landmark_builder.hpp"
#include "vdt/core/environment_error.hpp"
#include "vdt/core/error.hpp"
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

std::atomic<int> acks{0};
int on_ack(mg_connection*, int, char*, size_t, void*) {
  ++acks;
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
  std::vector<LiveSample> got;
  while (auto s = b.source->next(2.0)) {
    got.push_back(*s);
    if (got.size() == 17)
      break;
  }
  ASSERT_EQ(got.size(), 17u);  // t = 2.0 .. 2.5 (16 frames) and the fist
  EXPECT_NEAR(got.front().sample.t, 2.0, 1e-9);
  EXPECT_LT((got.front().sample.X_WP.translation() - Vector3d(0.25, 0, 0.31)).norm(), 1e-6);
  EXPECT_GT(got.back().sample.mean_flex(), 0.8);
  EXPECT_TRUE(got.back().sample.grip_close);
  // The line recorded is the trace line of the sample.
  EXPECT_EQ(parse_trace_sample(got.back().line, {"test", 1, ""}).t, got.back().sample.t);
  for (int i = 0; i < 100 && acks < frames + 3; ++i)
    b.source->next(0.01);
  const SourceCounts c = b.source->counts();
  EXPECT_EQ(c.received, static_cast<std::uint64_t>(frames + 3));
  EXPECT_EQ(c.used, 17u);
  EXPECT_EQ(c.drops[DropReason::Malformed], 1u);
  EXPECT_EQ(c.drops[DropReason::Late], 1u);
  EXPECT_EQ(acks, frames + 3);
  mg_close_connection(ws);
}

// Debian's civetweb 1.15 crashes on TLS connections (docs/hand.md), so --tls
// is refused as an environment failure rather than served.
TEST(BrowserSource, TlsIsRefusedWithTheReason) {
  SourceOptions options;
  options.tls_cert = "cert.pem";
  options.tls_key = "key.pem";
  options.announce = [](const std::string&) {};
  try {
    open_sample_source("browser:0", options);
    ADD_FAILURE() << "no error";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("civetweb"), std::string::npos) << e.what();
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

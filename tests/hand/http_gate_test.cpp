// The browser source's server hardened (issue 27): idle or slow connections
// without the token cannot keep the page from the token-holder, HEAD has no
// body, WebSocket pings get pongs, fragments make one message, an unmasked
// client frame ends the connection, and IPv6 loopback listens. Plus the
// request head reader and the message assembler on their own.

#include "vdt/hand/http_gate.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <regex>
#include <vector>

#include "support/temp_dir.hpp"
#include "support/web_client.hpp"
#include "vdt/core/error.hpp"
#include "vdt/hand/sample_source.hpp"

namespace vdt::hand {
namespace {

using internal::find_head_end;
using internal::parse_request_head;
using internal::WebSocketAssembler;

struct Opened {
  std::unique_ptr<SampleSource> source;
  int port = 0;
  std::string token;
};

Opened open_browser(const std::string& uri = "browser:0") {
  Opened o;
  std::string line;
  SourceOptions options;
  options.announce = [&](const std::string& l) { line = l; };
  o.source = open_sample_source(uri, options);
  std::smatch m;
  const std::regex re(R"re(^\{"url": "http://[^ ]*:(\d+)/\?token=([0-9a-f]{32})"\}$)re");
  EXPECT_TRUE(std::regex_match(line, m, re)) << line;
  if (m.size() == 3) {
    o.port = std::stoi(m[1].str());
    o.token = m[2].str();
  }
  return o;
}

// A socket connecting to 127.0.0.1:port without waiting (an idle client).
int idle_connection(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  [[maybe_unused]] const int r = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  return fd;
}

// Issue 27, item 3: four idle connections (civetweb's four workers) kept
// the page from the token-holder; 500 idle ones, as well.
TEST(HttpGate, IdleConnectionsDoNotStarveTheTokenHolder) {
  Opened b = open_browser();
  ASSERT_GT(b.port, 0);
  std::vector<int> idle;
  for (int i = 0; i < 500; ++i)
    idle.push_back(idle_connection(b.port));
  // And slow ones, that send a head a byte at a time and stop.
  for (int i = 0; i < 4; ++i) {
    const int fd = idle_connection(b.port);
    pollfd p{fd, POLLOUT, 0};
    ::poll(&p, 1, 1000);
    [[maybe_unused]] const ssize_t n = ::send(fd, "GET /", 5, MSG_NOSIGNAL);
    idle.push_back(fd);
  }
  EXPECT_EQ(test::http_status_line(b.port, "/?token=" + b.token), "HTTP/1.1 200 OK");
  EXPECT_EQ(test::http_status_line(b.port, "/"), "HTTP/1.1 403 Forbidden");
  EXPECT_GE(b.source->counts().drops[DropReason::Token], 1u);
  for (int fd : idle)
    ::close(fd);
}

// Issue 27, item 3: with --tls, 40 idle connections made the relay refuse
// everyone. At its cap the oldest unanswered connection makes way.
TEST(HttpGate, IdleConnectionsDoNotStarveTheTlsRelay) {
  const test::TempDir dir;
  const test::TlsBrowserSource b = test::open_tls_browser_source(dir.path());
  ASSERT_GT(b.port, 0);
  const int port = b.port;
  // One at a time, each connected before the next (the listening queue is
  // short): more than the relay's cap, none starting its handshake.
  std::vector<int> idle;
  for (int i = 0; i < 40; ++i) {
    idle.push_back(idle_connection(port));
    pollfd p{idle.back(), POLLOUT, 0};
    ASSERT_EQ(::poll(&p, 1, 5000), 1);
  }
  EXPECT_EQ(test::http_status_line(port, "/?token=" + b.token, true), "HTTP/1.1 200 OK");
  for (int fd : idle)
    ::close(fd);
}

// A connection that never completes its head is closed (kHeadDeadlineMs).
TEST(HttpGate, ASlowHeadIsCutOff) {
  Opened b = open_browser();
  test::WebConnection slow(b.port, false);
  ASSERT_TRUE(slow.ok());
  ASSERT_TRUE(slow.write("GET /?token=" + b.token));
  std::string got;
  // read_some returns false on the close (or after 5 s of silence): a few
  // rounds are more than the deadline.
  bool closed = false;
  for (int i = 0; i < 4 && !closed; ++i)
    closed = !slow.read_some(got);
  EXPECT_TRUE(closed);
  EXPECT_EQ(got, "");
}

// Issue 27, item 9: HEAD returned a body.
TEST(HttpGate, HeadHasNoBody) {
  Opened b = open_browser();
  test::WebConnection c(b.port, false);
  ASSERT_TRUE(c.write("HEAD /?token=" + b.token + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  std::string got;
  ASSERT_TRUE(c.read_until(got, "\r\n\r\n"));
  while (c.read_some(got)) {
  }
  EXPECT_EQ(got.rfind("HTTP/1.1 200 OK", 0), 0u) << got;
  EXPECT_NE(got.find("Content-Length: "), std::string::npos);
  EXPECT_EQ(got.substr(got.find("\r\n\r\n") + 4), "");
}

// A raw WebSocket client: frames built by hand, masked or not.
class RawWebSocket {
 public:
  RawWebSocket(int port, const std::string& token) : c_(port, false) {
    c_.write("GET /ws?token=" + token +
             " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
             "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
    c_.read_until(buffer_, "\r\n\r\n");
    ok_ = buffer_.rfind("HTTP/1.1 101", 0) == 0;
    buffer_.erase(0, buffer_.find("\r\n\r\n") + 4);
  }
  bool ok() const { return ok_; }
  // One frame (payload under 126 bytes).
  bool send(int opcode, bool fin, const std::string& payload, bool masked = true) {
    std::string f;
    f += static_cast<char>((fin ? 0x80 : 0) | opcode);
    f += static_cast<char>((masked ? 0x80 : 0) | static_cast<int>(payload.size()));
    const char key[4] = {0x11, 0x22, 0x33, 0x44};
    if (masked)
      f.append(key, 4);
    for (size_t i = 0; i < payload.size(); ++i)
      f += masked ? static_cast<char>(payload[i] ^ key[i % 4]) : payload[i];
    return c_.write(f);
  }
  // The next server frame: opcode and payload; opcode -1 on close or timeout.
  std::pair<int, std::string> receive() {
    for (;;) {
      if (buffer_.size() >= 2) {
        const auto b1 = static_cast<unsigned char>(buffer_[1]);
        size_t header = 2, length = b1 & 0x7f;
        if (length == 126 && buffer_.size() >= 4) {
          length = (static_cast<unsigned char>(buffer_[2]) << 8) |
                   static_cast<unsigned char>(buffer_[3]);
          header = 4;
        }
        if ((b1 & 0x7f) != 126 || buffer_.size() >= 4) {
          if (buffer_.size() >= header + length) {
            const int opcode = static_cast<unsigned char>(buffer_[0]) & 0x0f;
            std::string payload = buffer_.substr(header, length);
            buffer_.erase(0, header + length);
            return {opcode, payload};
          }
        }
      }
      if (!c_.read_some(buffer_))
        return {-1, ""};
    }
  }
  // Frames until one of `opcode` (skipping others); -1 when none came.
  std::pair<int, std::string> receive(int opcode) {
    for (;;) {
      auto f = receive();
      if (f.first == opcode || f.first == -1)
        return f;
    }
  }

 private:
  test::WebConnection c_;
  std::string buffer_;
  bool ok_ = false;
};

constexpr int kText = 1, kContinuation = 0, kClose = 8, kPing = 9, kPong = 10;

// Issue 27, item 9: WebSocket pings got no pong.
TEST(HttpGate, APingGetsAPong) {
  Opened b = open_browser();
  RawWebSocket ws(b.port, b.token);
  ASSERT_TRUE(ws.ok());
  ASSERT_TRUE(ws.send(kPing, true, "are you there"));
  EXPECT_EQ(ws.receive(kPong), std::make_pair(kPong, std::string("are you there")));
}

// Issue 27, item 9: fragmented messages were counted as malformed.
TEST(HttpGate, AFragmentedMessageIsOneMessage) {
  Opened b = open_browser();
  RawWebSocket ws(b.port, b.token);
  ASSERT_TRUE(ws.ok());
  const std::string message = R"({"type": "mapping", "scale": 1, "offset_mm": [0, 0, 50]})";
  ASSERT_TRUE(ws.send(kText, false, message.substr(0, 20)));
  ASSERT_TRUE(ws.send(kPing, true, "between"));  // control frames may come in between
  ASSERT_TRUE(ws.send(kContinuation, false, message.substr(20, 10)));
  ASSERT_TRUE(ws.send(kContinuation, true, message.substr(30)));
  const auto ack = ws.receive(kText);
  std::string reply = ack.second;
  // The first text frame is the server's hello (status); the ack follows.
  if (reply.find("\"ack\"") == std::string::npos)
    reply = ws.receive(kText).second;
  EXPECT_NE(reply.find("\"ack\""), std::string::npos) << reply;
  EXPECT_EQ(reply.find("error"), std::string::npos) << reply;
  const SourceCounts c = b.source->counts();
  EXPECT_EQ(c.received, 1u);
  EXPECT_EQ(c.drops[DropReason::Malformed], 0u);
}

// Issue 27, item 9: unmasked client frames were accepted; RFC 6455 5.1
// says the server closes the connection.
TEST(HttpGate, AnUnmaskedClientFrameEndsTheConnection) {
  Opened b = open_browser();
  RawWebSocket ws(b.port, b.token);
  ASSERT_TRUE(ws.ok());
  ASSERT_TRUE(ws.send(kText, true, R"({"type": "mapping"})", /*masked=*/false));
  const auto close = ws.receive(kClose);
  EXPECT_EQ(close.first, kClose);
  EXPECT_EQ(close.second, std::string("\x03\xea", 2));  // 1002: protocol error
  EXPECT_EQ(ws.receive().first, -1);  // then closed
  EXPECT_EQ(b.source->counts().received, 0u);
}

// Issue 27, item 9: browser:[::1]:0 failed with "(port in use?)".
TEST(HttpGate, ListensOnIpv6Loopback) {
  std::string line;
  SourceOptions options;
  options.announce = [&](const std::string& l) { line = l; };
  std::unique_ptr<SampleSource> source;
  try {
    source = open_sample_source("browser:[::1]:0", options);
  } catch (const InputError& e) {
    // A machine without IPv6 says so by errno, not "port in use".
    EXPECT_EQ(std::string(e.what()).find("port in use"), std::string::npos) << e.what();
    GTEST_SKIP() << "no IPv6 loopback here: " << e.what();
  }
  EXPECT_NE(line.find("http://[::1]:"), std::string::npos) << line;
  EXPECT_NE(source->describe().find("browser:[::1]:"), std::string::npos);
}

TEST(HttpHead, ReadsTheRequestLineAndTheUpgrade) {
  const std::string head =
      "GET /ws?token=ab HTTP/1.1\r\nHost: x\r\nupgrade:  WebSocket \r\n\r\nrest";
  EXPECT_EQ(find_head_end(head), head.size() - 4);
  EXPECT_EQ(find_head_end("GET / HTTP/1.1\r\nHost: x\r\n"), std::string::npos);
  EXPECT_EQ(find_head_end("GET / HTTP/1.1\n\n"), 16u);
  const auto h = parse_request_head(head.substr(0, find_head_end(head)));
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->method, "GET");
  EXPECT_EQ(h->target, "/ws?token=ab");
  EXPECT_TRUE(h->websocket);
  for (const std::string& bad : std::vector<std::string>{
           "GET /\r\n\r\n", "GET  / HTTP/1.1\r\n\r\n", "get / HTTP/1.1\r\n\r\n",
        "GET x HTTP/1.1\r\n\r\n", "GET / HTTP/2\r\n\r\n", "GET / HTTP/1.1\r\nno colon\r\n\r\n",
        std::string("\0\0\0", 3)})
    EXPECT_FALSE(parse_request_head(bad).has_value()) << bad;
}

TEST(WebSocketAssembler, JoinsFragmentsAndBoundsTheMessage) {
  WebSocketAssembler a(8);
  EXPECT_FALSE(a.add(false, 1, "ab").has_value());
  EXPECT_FALSE(a.add(false, 0, "cd").has_value());
  EXPECT_EQ(a.add(true, 0, "ef"), "abcdef");
  EXPECT_FALSE(a.add(true, 0, "lost").has_value());  // a continuation of nothing
  EXPECT_FALSE(a.add(true, 2, "binary").has_value());
  EXPECT_EQ(a.add(true, 1, "0123456789abc"), "012345678");  // kept to the bound + 1
}

}  // namespace
}  // namespace vdt::hand

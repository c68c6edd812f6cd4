#include "support/web_client.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <openssl/ssl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cstdlib>
#include <regex>

namespace vdt::test {

namespace {

// How long a read waits [s].
constexpr int kReadTimeoutS = 5;
// Bytes read at once.
constexpr size_t kReadChunk = 4096;

// One client context for all TLS connections of the test program.
SSL_CTX* client_context() {
  static SSL_CTX* const context = [] {
    SSL_CTX* c = SSL_CTX_new(TLS_client_method());
    SSL_CTX_set_verify(c, SSL_VERIFY_NONE, nullptr);
    return c;
  }();
  return context;
}

}  // namespace

WebConnection::WebConnection(int port, bool tls) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const timeval timeout{kReadTimeoutS, 0};
  if (fd_ < 0 || ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout) != 0 ||
      ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
    return;
  if (tls) {
    SSL* ssl = SSL_new(client_context());
    ssl_ = ssl;
    if (ssl == nullptr || SSL_set_fd(ssl, fd_) != 1 || SSL_connect(ssl) != 1)
      return;
  }
  ok_ = true;
}

WebConnection::~WebConnection() {
  if (ssl_ != nullptr) {
    SSL_shutdown(static_cast<SSL*>(ssl_));
    SSL_free(static_cast<SSL*>(ssl_));
  }
  if (fd_ >= 0)
    ::close(fd_);
}

bool WebConnection::write(std::string_view bytes) {
  if (!ok_)
    return false;
  while (!bytes.empty()) {
    const long n = ssl_ != nullptr ? SSL_write(static_cast<SSL*>(ssl_), bytes.data(),
                                               static_cast<int>(bytes.size()))
                                   : ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n <= 0)
      return false;
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return true;
}

bool WebConnection::read_some(std::string& bytes) {
  if (!ok_)
    return false;
  char chunk[kReadChunk];
  const long n = ssl_ != nullptr ? SSL_read(static_cast<SSL*>(ssl_), chunk, sizeof chunk)
                                 : ::recv(fd_, chunk, sizeof chunk, 0);
  if (n <= 0)
    return false;
  bytes.append(chunk, static_cast<size_t>(n));
  return true;
}

bool WebConnection::read_until(std::string& bytes, std::string_view until) {
  while (bytes.find(until) == std::string::npos)
    if (!read_some(bytes))
      return false;
  return true;
}

std::string http_status_line(int port, const std::string& path, bool tls) {
  WebConnection c(port, tls);
  std::string reply;
  if (c.write("GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"))
    c.read_until(reply, "\r\n");
  return reply.substr(0, reply.find('\r'));
}

WebSocketClient::WebSocketClient(int port, const std::string& path, bool tls)
    : connection_(port, tls) {
  // A fixed key: the server's accept value is not checked here.
  const std::string request =
      "GET " + path +
      " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
      "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
      "Sec-WebSocket-Version: 13\r\n\r\n";
  if (!connection_.write(request) || !connection_.read_until(buffer_, "\r\n\r\n"))
    return;
  const auto end = buffer_.find("\r\n\r\n") + 4;
  status_ = buffer_.substr(0, buffer_.find('\r'));
  buffer_.erase(0, end);
  ok_ = status_.find(" 101 ") != std::string::npos;
}

bool WebSocketClient::send_text(std::string_view text) {
  // FIN + text opcode, the mask bit and the length (7 bits, 16 or 64), a mask.
  std::string frame(1, '\x81');
  const size_t n = text.size();
  if (n < 126) {
    frame += static_cast<char>(0x80 | n);
  } else if (n < 65536) {
    frame += '\xfe';
    frame += static_cast<char>(n >> 8);
    frame += static_cast<char>(n & 0xff);
  } else {
    frame += '\xff';
    for (int shift = 56; shift >= 0; shift -= 8)
      frame += static_cast<char>((n >> shift) & 0xff);
  }
  const char mask[4] = {0x12, 0x34, 0x56, 0x78};
  frame.append(mask, 4);
  for (size_t i = 0; i < n; ++i)
    frame += static_cast<char>(text[i] ^ mask[i % 4]);
  return connection_.write(frame);
}

std::string WebSocketClient::receive_text() {
  for (;;) {
    // A server frame is unmasked: 2 header bytes, then 0, 2 or 8 length bytes.
    while (buffer_.size() < 2)
      if (!connection_.read_some(buffer_))
        return "";
    const auto byte = [&](size_t i) { return static_cast<unsigned char>(buffer_[i]); };
    size_t header = 2, length = byte(1) & 0x7f;
    const size_t extra = length == 126 ? 2 : length == 127 ? 8 : 0;
    while (buffer_.size() < header + extra)
      if (!connection_.read_some(buffer_))
        return "";
    if (extra != 0) {
      length = 0;
      for (size_t i = 0; i < extra; ++i)
        length = (length << 8) | byte(2 + i);
      header += extra;
    }
    while (buffer_.size() < header + length)
      if (!connection_.read_some(buffer_))
        return "";
    const int opcode = byte(0) & 0x0f;
    std::string payload = buffer_.substr(header, length);
    buffer_.erase(0, header + length);
    if (opcode == 0x1)
      return payload;
    if (opcode == 0x8)
      return "";
  }
}

TlsBrowserSource open_tls_browser_source(const std::filesystem::path& dir) {
  const TlsFiles tls = make_self_signed_certificate(dir);
  hand::SourceOptions options;
  options.tls_cert = tls.cert;
  options.tls_key = tls.key;
  std::string line;
  options.announce = [&](const std::string& l) { line = l; };
  TlsBrowserSource out;
  out.source = hand::open_sample_source("browser:0", options);
  std::smatch m;
  const std::regex re(R"re(^\{"url": "https://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]{32})"\}$)re");
  if (!std::regex_match(line, m, re)) {
    ADD_FAILURE() << "not the URL line of a TLS browser source: " << line;
    return out;
  }
  out.port = std::stoi(m[1].str());
  out.token = m[2].str();
  return out;
}

TlsFiles make_self_signed_certificate(const std::filesystem::path& dir, const std::string& name) {
  TlsFiles files{(dir / (name + "_cert.pem")).string(), (dir / (name + "_key.pem")).string()};
  const std::string command =
      "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 "
      "-subj /CN=127.0.0.1 -addext subjectAltName=IP:127.0.0.1 -keyout '" +
      files.key + "' -out '" + files.cert + "' 2>/dev/null";
  if (std::system(command.c_str()) != 0) {
    ADD_FAILURE() << "openssl could not make a certificate: " << command;
    return {};
  }
  return files;
}

}  // namespace vdt::test

#pragma once
// A small HTTP, HTTPS and WebSocket client for the tests of the browser
// page's server (plain sockets, OpenSSL for TLS), and a self-signed
// certificate made with the openssl command for the TLS tests.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "vdt/hand/sample_source.hpp"

namespace vdt::test {

/// One connection to 127.0.0.1:port, plain or TLS. TLS does not check the
/// server's certificate (the tests' certificates are self-signed).
class WebConnection {
 public:
  WebConnection(int port, bool tls);
  ~WebConnection();
  WebConnection(const WebConnection&) = delete;
  WebConnection& operator=(const WebConnection&) = delete;

  /// Connected (and, for TLS, the handshake done).
  bool ok() const { return ok_; }
  bool write(std::string_view bytes);
  /// Reads until `bytes` holds `until` (appending to it) or the peer closes
  /// or 5 s pass; true when it was found.
  bool read_until(std::string& bytes, std::string_view until);
  /// Reads what arrives within 5 s (appending); false on close or timeout.
  bool read_some(std::string& bytes);

 private:
  int fd_ = -1;
  void* ssl_ = nullptr;  // SSL*, TLS only
  bool ok_ = false;
};

/// The status line of GET `path` ("" when no answer), e.g. "HTTP/1.1 200 OK".
std::string http_status_line(int port, const std::string& path, bool tls = false);

/// A WebSocket on `path` (with its query) of 127.0.0.1:port: upgraded when
/// ok(); sends text frames and reads the server's text frames.
class WebSocketClient {
 public:
  WebSocketClient(int port, const std::string& path, bool tls);
  /// True when the server answered the upgrade with 101.
  bool ok() const { return ok_; }
  /// The upgrade's status line.
  const std::string& status_line() const { return status_; }
  bool send_text(std::string_view text);
  /// The next text frame's payload ("" on close or after 5 s).
  std::string receive_text();

 private:
  WebConnection connection_;
  std::string buffer_;  // bytes read past the last frame
  std::string status_;
  bool ok_ = false;
};

/// A self-signed certificate for 127.0.0.1 and its private key (PEM), made
/// with the openssl command as docs/hand.md describes.
struct TlsFiles {
  std::string cert, key;
};
/// Makes DIR/NAME_cert.pem and DIR/NAME_key.pem; adds a test failure and
/// returns empty names when the openssl command fails.
TlsFiles make_self_signed_certificate(const std::filesystem::path& dir,
                                      const std::string& name = "vdt");

/// A browser source (`browser:0`) served over https with a fresh self-signed
/// certificate made in `dir`, and the port and token of the URL line it
/// printed (0 and "", with a test failure, when the line is not as
/// docs/hand.md gives it).
struct TlsBrowserSource {
  std::unique_ptr<hand::SampleSource> source;
  int port = 0;
  std::string token;
};
TlsBrowserSource open_tls_browser_source(const std::filesystem::path& dir);

}  // namespace vdt::test

#pragma once
// What the end-to-end tests of the browser page share (tests/cli's
// browser_cli_test, tests/gui's gui_app_browser_test): headless Chromium on
// the page, the requests it made, and a recorded landmark sequence for the
// page's replay mode.

#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/vdt_process.hpp"

namespace vdt::test {

class WebSocketClient;

/// Debian's chromium.
inline const char* const kChromium = "/usr/bin/chromium";

/// Why the browser tests cannot run here ("" when they can): no chromium,
/// or no MediaPipe Hands, three.js or IWER in the source tree's web/vendor.
std::string browser_test_unavailable();

/// The source tree's web/vendor/node_modules (npm's, scripts/install-deps.sh).
std::filesystem::path web_vendor_modules();

/// Headless Chromium on `url` with a fake camera, its profile and network log
/// (NAME.netlog) in `dir`, page console lines on its stderr. `ignore_cert`
/// accepts a self-signed certificate (the tests' https); `extra_flags` are
/// added to the tests' one list of browser flags.
std::unique_ptr<ChildProcess> headless_chromium(const std::string& url,
                                                const std::filesystem::path& dir,
                                                const std::string& name, bool ignore_cert = false,
                                                const std::vector<std::string>& extra_flags = {});

/// Ends a browser started by headless_chromium (its whole process group).
void stop_browser(ChildProcess& browser);

/// Waits up to `seconds` for the page's "vdt-page: replay finished ..."
/// line, expects it to report `sent` frames sent and `acked` answered (a
/// gtest failure otherwise), stops the browser and returns the line (the
/// page's frame rate and latency). The bound is generous: with the 3-D view
/// under SwiftShader on a loaded 2-core machine the page sent 4 to 10
/// frames a second (docs/hand.md); the replay's content, not its pace, is
/// what the tests check.
std::string finish_replay(ChildProcess& page, int sent, int acked, double seconds = 120);

/// What the page asked for, from Chromium's network log: the URLs of the
/// requests made in the page's context (network isolation key of the page's
/// site, 127.0.0.1), and those of them that went to another host. Chromium's
/// own requests (its updater, sign-in) carry another key and are left out.
struct PageRequests {
  std::set<std::string> urls, foreign;
};
PageRequests page_requests(const std::filesystem::path& netlog);

/// Waits for the {"url": ...} line of a vdt serving the page over http;
/// returns the URL (with its token), or "" after adding a test failure.
std::string wait_for_page_url(ChildProcess& vdt, double seconds = 10);
/// The port and the token of such a URL.
int url_port(const std::string& url);
std::string url_token(const std::string& url);

/// The next message of `type` vdt sent over `ws` (others skipped, at most
/// 2000: a replay's acks and states), or null when none came.
nlohmann::json next_message_of(WebSocketClient& ws, const std::string& type);

/// Frames of write_grasp_replay's file.
inline constexpr int kGraspReplayFrames = 132;

/// A recorded landmark file for ?replay=: a still open hand at 50 cm for
/// 2.4 s (the calibration), a grasp over 1 s, then the fist moves 3 cm up,
/// 30 MediaPipe frames a second (kGraspReplayFrames in all).
void write_grasp_replay(const std::filesystem::path& file);

}  // namespace vdt::test

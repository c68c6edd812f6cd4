#include "support/browser_page.hpp"

#include <signal.h>

#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "support/landmark_builder.hpp"
#include "support/web_client.hpp"
#include "vdt/core/json_reader.hpp"

namespace vdt::test {

namespace fs = std::filesystem;

namespace {
// Largest network log read [bytes].
constexpr size_t kMaxNetlogBytes = size_t{256} << 20;
}  // namespace

std::string browser_test_unavailable() {
  if (!fs::exists(kChromium))
    return std::string("no ") + kChromium + " (Debian package chromium)";
  for (const char* file :
       {"@mediapipe/hands/hands.js", "three/build/three.module.js", "iwer/build/iwer.min.js"})
    if (!fs::exists(web_vendor_modules() / file))
      return std::string("no ") + file + " in web/vendor (run scripts/install-deps.sh)";
  return "";
}

fs::path web_vendor_modules() {
  return fs::path(VDT_SOURCE_DIR) / "web/vendor/node_modules";
}

std::unique_ptr<ChildProcess> headless_chromium(const std::string& url, const fs::path& dir,
                                                const std::string& name, bool ignore_cert,
                                                const std::vector<std::string>& extra_flags) {
  std::vector<std::string> args{"--headless",
                                "--no-sandbox",
                                "--use-fake-device-for-media-stream",
                                "--use-fake-ui-for-media-stream",
                                "--enable-unsafe-swiftshader",
                                "--user-data-dir=" + (dir / (name + "_profile")).string(),
                                "--log-net-log=" + (dir / (name + ".netlog")).string(),
                                "--enable-logging=stderr",
                                "--v=0",
                                "--no-first-run",
                                "--disable-background-networking",
                                "--disable-component-update",
                                "--disable-sync",
                                "--disable-default-apps",
                                "--disable-domain-reliability"};
  if (ignore_cert)
    args.push_back("--ignore-certificate-errors");
  args.insert(args.end(), extra_flags.begin(), extra_flags.end());
  args.push_back(url);
  return std::make_unique<ChildProcess>(kChromium, args, dir, name, /*own_group=*/true);
}

void stop_browser(ChildProcess& browser) {
  browser.signal(SIGTERM);
  browser.wait();
}

std::string finish_replay(ChildProcess& page, int sent, int acked, double seconds) {
  const std::string stats = page.wait_for_stderr(R"(vdt-page: replay finished[^"]*)", seconds);
  EXPECT_NE(stats.find("sent=" + std::to_string(sent) + " acked=" + std::to_string(acked)),
            std::string::npos)
      << stats << "\n"
      << page.err();
  stop_browser(page);
  return stats;
}

PageRequests page_requests(const fs::path& netlog) {
  // One event a line; a request's start names its key and URL.
  std::istringstream in(read_text_file(netlog.string(), kMaxNetlogBytes));
  const std::regex key_re(R"re("network_isolation_key":"([^"]*)")re");
  const std::regex url_re(R"re("url":"(([a-z-]+)://([^/":]*)[^"]*)")re");
  PageRequests out;
  std::string line;
  while (std::getline(in, line)) {
    std::smatch key, url;
    if (line.find("\"network_isolation_key\"") == std::string::npos ||
        !std::regex_search(line, key, key_re) || !std::regex_search(line, url, url_re) ||
        key[1].str().find("127.0.0.1") == std::string::npos)
      continue;
    out.urls.insert(url[1].str());
    if (url[3].str() != "127.0.0.1")
      out.foreign.insert(url[1].str());
  }
  return out;
}

std::string wait_for_page_url(ChildProcess& vdt, double seconds) {
  return vdt.wait_for_stderr(R"re(\{"url": "(http://127\.0\.0\.1:\d+/\?token=[0-9a-f]{32})"\})re",
                             seconds);
}

int url_port(const std::string& url) {
  return std::stoi(url.substr(url.rfind(':') + 1));
}

std::string url_token(const std::string& url) {
  return url.substr(url.find("token=") + 6);
}

nlohmann::json next_message_of(WebSocketClient& ws, const std::string& type) {
  constexpr int kMostSkipped = 2000;
  for (int i = 0; i < kMostSkipped; ++i) {
    const std::string text = ws.receive_text();
    if (text.empty())
      return nullptr;
    nlohmann::json j = nlohmann::json::parse(text);
    if (j.value("type", "") == type)
      return j;
  }
  return nullptr;
}

void write_grasp_replay(const fs::path& file) {
  std::ofstream out(file);
  constexpr double kRate = 30;  // frames a second, a webcam's
  const Isometry3d X_CP0 = palm_facing_camera(0.5);
  int frame = 0;
  auto emit = [&](const Isometry3d& X_CP, double flex) {
    out << mediapipe_message(frame++ / kRate, X_CP, uniform_flex(flex)) << "\n";
  };
  for (int i = 0; i < 2.4 * kRate; ++i)
    emit(X_CP0, 0.0);
  for (int i = 1; i <= kRate; ++i)
    emit(X_CP0, 0.95 * i / kRate);
  for (int i = 1; i <= kRate; ++i)
    emit(make_pose(Vector3d(0, -0.03 * i / kRate, 0)) * X_CP0, 0.95);
}

}  // namespace vdt::test

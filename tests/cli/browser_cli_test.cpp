// vdt teach --live browser:PORT end to end in headless Chromium (Debian's
// `chromium`, fake camera): the page loads with the token and is refused
// without it; MediaPipe Hands initialises from vdt's own files (Chromium's
// network log holds no request to any host but 127.0.0.1); and a recorded
// landmark sequence played by the page's ?replay= mode arrives and teaches a
// grasp, whose saved trace teaches the same program again. Skipped (with the
// reason) only when chromium or the npm files are absent. About 20 s.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "support/vdt_process.hpp"
#include "support/landmark_builder.hpp"
#include "vdt/core/json_reader.hpp"

namespace vdt {
namespace {

namespace fs = std::filesystem;
using test::ChildProcess;
using test::VdtProcess;

const fs::path kSource = fs::path(VDT_TEST_DATA_DIR) / ".." / "..";
const char* const kChromium = "/usr/bin/chromium";

// The status line of GET `path` from 127.0.0.1:port ("" when no answer).
std::string http_status_line(int port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string reply;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    const std::string request =
        "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
    if (::send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
      char buf[256];
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      reply.assign(buf, n > 0 ? static_cast<size_t>(n) : 0);
    }
  }
  ::close(fd);
  return reply.substr(0, reply.find('\r'));
}

// A still open hand for the calibration, a grasp, then the fist moves up 3 cm.
void write_grasp_replay(const fs::path& file) {
  std::ofstream out(file);
  constexpr double kRate = 30;  // frames a second, a webcam's
  const Isometry3d X_CP0 = test::palm_facing_camera(0.5);
  int frame = 0;
  auto emit = [&](const Isometry3d& X_CP, double flex) {
    out << test::mediapipe_message(frame++ / kRate, X_CP, test::uniform_flex(flex)) << "\n";
  };
  for (int i = 0; i < 2.4 * kRate; ++i)
    emit(X_CP0, 0.0);
  for (int i = 1; i <= kRate; ++i)
    emit(X_CP0, 0.95 * i / kRate);
  for (int i = 1; i <= kRate; ++i)
    emit(make_pose(Vector3d(0, -0.03 * i / kRate, 0)) * X_CP0, 0.95);
}

// What the page asked for, from Chromium's network log: the URLs of the
// requests made in the page's context (network isolation key of the page's
// site, 127.0.0.1), and those of them that went to another host. Chromium's
// own requests (its updater, sign-in) carry another key and are left out.
struct PageRequests {
  std::set<std::string> urls, foreign;
};

PageRequests page_requests(const fs::path& netlog) {
  // One event a line; a request's start names its key and URL.
  std::istringstream in(read_text_file(netlog.string(), size_t{256} << 20));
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

class BrowserCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kChromium))
      GTEST_SKIP() << "no " << kChromium << " (Debian package chromium)";
    if (!fs::exists(kSource / "web/vendor/node_modules/@mediapipe/hands/hands.js"))
      GTEST_SKIP() << "no MediaPipe Hands in web/vendor (run scripts/install-deps.sh)";
    dir_ = fs::temp_directory_path() / ("vdt_browser_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "replay");
  }
  void TearDown() override {
    if (!dir_.empty())
      fs::remove_all(dir_);
  }
  // Headless Chromium on `url` with a fake camera, its network log in NAME.netlog.
  std::unique_ptr<ChildProcess> chromium(const std::string& url, const std::string& name) {
    return std::make_unique<ChildProcess>(
        kChromium,
        std::vector<std::string>{"--headless", "--no-sandbox", "--use-fake-device-for-media-stream",
                                 "--use-fake-ui-for-media-stream", "--enable-unsafe-swiftshader",
                                 "--user-data-dir=" + (dir_ / (name + "_profile")).string(),
                                 "--log-net-log=" + (dir_ / (name + ".netlog")).string(),
                                 "--enable-logging=stderr", "--v=0", "--no-first-run",
                                 "--disable-background-networking", "--disable-component-update",
                                 "--disable-sync", "--disable-default-apps",
                                 "--disable-domain-reliability", url},
        dir_, name, /*own_group=*/true);
  }
  void stop(ChildProcess& browser) {
    browser.signal(SIGTERM);
    browser.wait();
  }
  fs::path dir_;
  const std::string scene_ = (kSource / "scenes/pick_and_place.json").string();
};

TEST_F(BrowserCli, PageLoadsMediaPipeLocallyAndAReplayTeachesAGrasp) {
  write_grasp_replay(dir_ / "replay" / "grasp.jsonl");
  VdtProcess vdt({"teach", "--scene", scene_, "--live", "browser:0", "--replay-dir",
                  (dir_ / "replay").string(), "--save-trace", (dir_ / "rec.jsonl").string(),
                  "--duration", "55", "--out", (dir_ / "live.json").string()},
                 dir_, "vdt");
  const std::string url =
      vdt.wait_for_stderr(R"re(\{"url": "(http://127\.0\.0\.1:\d+/\?token=[0-9a-f]{32})"\})re");
  ASSERT_FALSE(url.empty());
  const int port = std::stoi(url.substr(url.rfind(':') + 1));
  const std::string token = url.substr(url.find("token=") + 6);

  // The page with the token; 403 without it or with another.
  EXPECT_EQ(http_status_line(port, "/?token=" + token), "HTTP/1.1 200 OK");
  EXPECT_NE(http_status_line(port, "/").find(" 403 "), std::string::npos);
  EXPECT_NE(http_status_line(port, "/?token=" + std::string(32, '0')).find(" 403 "),
            std::string::npos);

  // Webcam mode: MediaPipe initialises (its wasm, graph and models loaded)
  // from vdt's files. (Its first inference on the fake camera takes 10-30 s
  // under SwiftShader, so the test does not wait for one.)
  {
    auto browser = chromium(url + "&mode=webcam", "webcam");
    browser->wait_for_stderr("vdt-page: mediapipe ready", 40);
    stop(*browser);
    EXPECT_EQ(browser->err().find("vdt-page: error"), std::string::npos) << browser->err();
    const PageRequests requests = page_requests(dir_ / "webcam.netlog");
    EXPECT_EQ(requests.foreign, std::set<std::string>{});
    const std::string mp = "http://127.0.0.1:" + std::to_string(port) + "/mp/";
    for (const char* file : {"hands.js", "hands_solution_simd_wasm_bin.wasm",
                             "hands_solution_packed_assets.data", "hand_landmark_full.tflite"})
      EXPECT_EQ(requests.urls.count(mp + file + "?token=" + token), 1u) << file;
  }
  // Replay mode: the recorded landmarks arrive and are taught.
  {
    auto browser = chromium(url + "&replay=grasp.jsonl", "replay");
    const std::string stats = browser->wait_for_stderr(R"(vdt-page: replay finished[^"]*)", 30);
    std::printf("%s\n", stats.c_str());  // the page's rate and latency
    EXPECT_NE(stats.find("sent=132 acked=132"), std::string::npos) << stats;
    stop(*browser);
    EXPECT_EQ(page_requests(dir_ / "replay.netlog").foreign, std::set<std::string>{});
  }
  vdt.signal(SIGTERM);
  vdt.wait();
  const Json summary = Json::parse(vdt.out());
  EXPECT_GE(summary["bindings"].get<int>(), 1) << summary.dump();
  EXPECT_GE(summary["samples"].get<int>(), 50);
  EXPECT_EQ(summary["dropped"]["token"].get<int>(), 2);
  EXPECT_EQ(summary["dropped"]["malformed"].get<int>(), 0);

  // The saved trace teaches the same program again.
  VdtProcess again({"teach", "--scene", scene_, "--input", (dir_ / "rec.jsonl").string(), "--out",
                    (dir_ / "again.json").string()},
                   dir_, "again");
  again.wait();
  const Json replayed = Json::parse(again.out());
  EXPECT_EQ(replayed["bindings"], summary["bindings"]);
  EXPECT_EQ(replayed["waypoints"], summary["waypoints"]);
  Json live = Json::parse(read_text_file((dir_ / "live.json").string()));
  Json file = Json::parse(read_text_file((dir_ / "again.json").string()));
  live.erase("source");
  file.erase("source");
  EXPECT_EQ(live, file);
}

}  // namespace
}  // namespace vdt

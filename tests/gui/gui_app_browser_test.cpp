// `vdt gui --input browser` end to end: the window (under this test's
// display) serves the page; headless Chromium plays a recorded grasp in the
// page's replay mode; the window's hand binds to the robot's and teaches it,
// and the trace the window saved teaches the same program with `vdt teach
// --filter`. SIGTERM ends the window's run as closing it does (program and
// trace saved). Skipped (with the reason) when chromium or MediaPipe's files
// are absent. About 8 s.

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "gui_test_util.hpp"
#include "support/browser_page.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "support/vdt_process.hpp"
#include "support/web_client.hpp"
#include "vdt/core/json_reader.hpp"

namespace vdt::gui {
namespace {

namespace fs = std::filesystem;

// The last line of `text`.
std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty())
      last = line;
  return last;
}

TEST(GuiBrowserInput, AReplayInThePageDrivesTheWindowsHandAndTeaches) {
  if (const std::string why = test::browser_test_unavailable(); !why.empty())
    GTEST_SKIP() << why;
  const test::TempDir dir;
  fs::create_directories(dir.path() / "replay");
  test::write_grasp_replay(dir.path() / "replay" / "grasp.jsonl");
  const std::string program = dir.file("gui.json"), saved = dir.file("gui_trace.jsonl");
  test::VdtProcess gui(
      {"gui", "--scene", test::default_scene_path(), "--input",
       "browser:0?replay=" + (dir.path() / "replay").string(), "--size", "320x180", "--shadow-map",
       "0", "--save-program", program, "--save-trace", saved, "--report-fps"},
      dir.path(), "gui");
  const std::string url =
      gui.wait_for_stderr(R"re(\{"url": "(http://127\.0\.0\.1:\d+/\?token=[0-9a-f]{32})"\})re", 30);
  ASSERT_FALSE(url.empty()) << gui.err();
  {
    auto page = test::headless_chromium(url + "&replay=grasp.jsonl&rate=3", dir.path(), "page");
    test::finish_replay(*page, test::kGraspReplayFrames, test::kGraspReplayFrames);
  }
  // Every sample was queued before its answer; a few frames take the last.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  gui.signal(SIGTERM);
  ASSERT_EQ(gui.wait(), 0) << gui.err();

  // The window used the page's samples and its hand moved the robot.
  const Json report = Json::parse(last_line(gui.out()));
  EXPECT_NE(report["live"]["source"].get<std::string>().find("browser:127.0.0.1:"),
            std::string::npos)
      << report.dump();
  EXPECT_GE(report["live"]["used"].get<int>(), 50) << report.dump();
  EXPECT_EQ(report["live"]["dropped"].get<int>(), 0) << report.dump();
  const Json taught_in_window = Json::parse(read_text_file(program));
  ASSERT_GE(taught_in_window["waypoints"].size(), 2u) << report.dump();

  // The window's trace teaches the same program.
  const test::CliRun t =
      test::run_vdt("teach --filter --scene " + test::default_scene_path() + " --input " + saved +
                        " --out " + dir.file("taught.json"),
                    dir.path());
  // Exit 1: taught, with the scene's goal unmet (the replay only lifts the hand).
  ASSERT_TRUE(t.code == 0 || t.code == 1) << t.code << t.out << t.err;
  const Json summary = Json::parse(t.out);
  EXPECT_EQ(summary["bindings"].get<int>(), 1) << t.out;
  EXPECT_EQ(summary["samples"].get<int>(), report["live"]["used"].get<int>()) << t.out;
  const Json taught = Json::parse(read_text_file(dir.file("taught.json")));
  EXPECT_EQ(taught["waypoints"], taught_in_window["waypoints"]);
  EXPECT_EQ(taught["events"], taught_in_window["events"]);
}

// The window's browser input shows the cell on its page, as `vdt teach
// --live browser` does: the scene and state messages when the page
// connects, and states that follow the window's session; the page's undo is
// the window's. Over the page's WebSocket, without a browser.
TEST(GuiBrowserInput, ThePageIsSentTheCellAndItsStatesAndItsUndoIsTheWindows) {
  const test::TempDir dir;
  test::VdtProcess gui({"gui", "--scene", test::default_scene_path(), "--input", "browser:0",
                        "--size", "320x180", "--shadow-map", "0"},
                       dir.path(), "gui");
  const std::string url = test::wait_for_page_url(gui, 30);
  ASSERT_FALSE(url.empty()) << gui.err();
  test::WebSocketClient ws(test::url_port(url), "/ws?token=" + test::url_token(url), false);
  ASSERT_TRUE(ws.ok()) << ws.status_line();
  const Json scene = test::next_message_of(ws, "scene");
  ASSERT_FALSE(scene.is_null()) << gui.err();
  const Json start = test::next_message_of(ws, "state");
  ASSERT_FALSE(start.is_null()) << gui.err();
  EXPECT_EQ(start["poses"].size(), 7 * scene["solids"].size());
  EXPECT_EQ(start["status"]["samples"].get<int>(), 0);

  // A recorded grasp (calibration, a fist, 3 cm up): the states follow the session.
  test::write_grasp_replay(dir.path() / "grasp.jsonl");
  std::ifstream replay(dir.path() / "grasp.jsonl");
  for (std::string line; std::getline(replay, line);)
    ASSERT_TRUE(ws.send_text(line));
  constexpr double kLastFrameT = (test::kGraspReplayFrames - 1) / 30.0;  // [s]
  Json last;
  while (!(last = test::next_message_of(ws, "state")).is_null())
    if (last["status"]["t"].get<double>() >= kLastFrameT - 1e-3)
      break;
  ASSERT_FALSE(last.is_null()) << gui.err();
  EXPECT_TRUE(last["status"]["bound"].get<bool>()) << last["status"].dump();
  EXPECT_GE(last["status"]["waypoints"].get<int>(), 1) << last["status"].dump();
  // The robot's hand lifted with the fist: some robot solid moved over 1 cm.
  double most = 0;
  for (int i = scene["groups"]["robot"][0]; i < scene["groups"]["robot"][1]; ++i)
    for (int k = 0; k < 3; ++k)
      most = std::max(most, std::abs(last["poses"][7 * i + k].get<double>() -
                                     start["poses"][7 * i + k].get<double>()));
  EXPECT_GT(most, 0.01);

  // The page's undo is the window's: the taught segment goes, and so do its waypoints.
  ASSERT_TRUE(ws.send_text(R"({"type": "command", "command": "undo"})"));
  const Json answer = test::next_message_of(ws, "answer");
  ASSERT_FALSE(answer.is_null()) << gui.err();
  EXPECT_EQ(answer["command"], "undo");
  EXPECT_TRUE(answer["ok"].get<bool>()) << answer.dump();
  const Json undone = test::next_message_of(ws, "state");
  ASSERT_FALSE(undone.is_null()) << gui.err();
  EXPECT_EQ(undone["status"]["waypoints"].get<int>(), 0) << undone["status"].dump();
  gui.signal(SIGTERM);
  EXPECT_EQ(gui.wait(), 0) << gui.err();
}

}  // namespace
}  // namespace vdt::gui

// The page's undo in `vdt teach --live browser`, over its WebSocket as the
// page sends it: a recorded grasp teaches a segment, "undo" takes it back
// (TeachWorkspace::undo, as the window's undo does), the answer says so, and
// the state that follows shows the robot back where it started with no
// waypoints. The journal is written anew without them.

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>

#include "support/browser_page.hpp"
#include "support/bundled_files.hpp"
#include "support/temp_dir.hpp"
#include "support/vdt_process.hpp"
#include "support/web_client.hpp"
#include "vdt/core/json_reader.hpp"

namespace vdt {
namespace {

// The grasp replay's last frame's time [s] (30 frames a second).
constexpr double kLastFrameT = (test::kGraspReplayFrames - 1) / 30.0;
// A robot solid back "where it started": its position within this [m].
constexpr double kSamePosition = 1e-4;

// The largest distance between the positions of solids [begin, end) of two states [m].
double largest_move(const Json& a, const Json& b, int begin, int end) {
  double most = 0;
  for (int i = begin; i < end; ++i)
    for (int k = 0; k < 3; ++k)
      most = std::max(most, std::abs(a["poses"][7 * i + k].get<double>() -
                                     b["poses"][7 * i + k].get<double>()));
  return most;
}

TEST(BrowserUndo, UndoFromThePageTakesBackTheTaughtSegmentAndTheRobotMovesBack) {
  const test::TempDir dir("browser_undo");
  const std::string journal = (dir.path() / "out.json.journal").string();
  test::VdtProcess vdt({"teach", "--scene", test::default_scene_path(), "--live", "browser:0",
                        "--duration", "120", "--out", (dir.path() / "out.json").string()},
                       dir.path(), "vdt");
  const std::string url = test::wait_for_page_url(vdt);
  ASSERT_FALSE(url.empty());
  test::WebSocketClient ws(test::url_port(url), "/ws?token=" + test::url_token(url), false);
  ASSERT_TRUE(ws.ok()) << ws.status_line();
  const Json scene = test::next_message_of(ws, "scene");
  const Json start = test::next_message_of(ws, "state");
  ASSERT_FALSE(start.is_null());
  const int robot_begin = scene["groups"]["robot"][0], robot_end = scene["groups"]["robot"][1];

  // The recorded grasp: calibration, a fist on the robot's hand, 3 cm up.
  test::write_grasp_replay(dir.path() / "grasp.jsonl");
  std::ifstream replay(dir.path() / "grasp.jsonl");
  for (std::string line; std::getline(replay, line);)
    ASSERT_TRUE(ws.send_text(line));
  Json taught;
  while (!(taught = test::next_message_of(ws, "state")).is_null())
    if (taught["status"]["t"].get<double>() >= kLastFrameT - 1e-3)
      break;
  ASSERT_FALSE(taught.is_null()) << vdt.err();
  ASSERT_GE(taught["status"]["waypoints"].get<int>(), 1) << taught["status"].dump();
  ASSERT_GT(largest_move(start, taught, robot_begin, robot_end), 0.01);

  // Undo: answered, and the next state shows the robot back, no waypoints.
  ASSERT_TRUE(ws.send_text(R"({"type": "command", "command": "undo"})"));
  const Json answer = test::next_message_of(ws, "answer");
  ASSERT_FALSE(answer.is_null());
  EXPECT_EQ(answer["command"], "undo");
  EXPECT_TRUE(answer["ok"].get<bool>()) << answer.dump();
  EXPECT_NE(answer["message"].get<std::string>().find("undone"), std::string::npos);
  const Json undone = test::next_message_of(ws, "state");
  ASSERT_FALSE(undone.is_null());
  EXPECT_EQ(undone["status"]["waypoints"].get<int>(), 0) << undone["status"].dump();
  EXPECT_FALSE(undone["status"]["bound"].get<bool>());
  EXPECT_LT(largest_move(start, undone, robot_begin, robot_end), kSamePosition);
  // The journal now holds its header only.
  std::ifstream in(journal);
  int lines = 0;
  for (std::string line; std::getline(in, line);)
    ++lines;
  EXPECT_EQ(lines, 1);

  // A second undo has nothing left to take back.
  ASSERT_TRUE(ws.send_text(R"({"type": "command", "command": "undo"})"));
  const Json nothing = test::next_message_of(ws, "answer");
  ASSERT_FALSE(nothing.is_null());
  EXPECT_FALSE(nothing["ok"].get<bool>()) << nothing.dump();
  vdt.signal(SIGTERM);
  vdt.wait();
}

}  // namespace
}  // namespace vdt

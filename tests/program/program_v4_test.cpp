// Program format version 4 (issue 26): every joint of any arm and each tcp's
// quaternion [w, x, y, z]; older files get the quaternion of their joints.
// (program_io.hpp's format; the version-1..3 tests are in program_io_test.cpp.)

#include <gtest/gtest.h>

#include "support/input_error.hpp"
#include "support/test_arms.hpp"
#include "test_programs.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt {
namespace {

using test::read_text;
using test::temp_path;
using test::write_text;

/// How close a read quaternion is to the forward kinematics' [rad]: its 12
/// written decimals.
constexpr double kQuaternionReadTolerance = 1e-11;

// The quaternion [w, x, y, z] a waypoint object of a file holds.
Quaterniond file_quaternion(const Json& waypoint) {
  const Json& u = waypoint["tcp"]["quaternion"];
  return Quaterniond(u[0].get<double>(), u[1].get<double>(), u[2].get<double>(),
                     u[3].get<double>());
}

// `text` with the first `from` after `after` replaced by `to` (the test fails
// when either is not there).
std::string replaced(std::string text, const std::string& from, const std::string& to,
                     const std::string& after = "") {
  const size_t start = after.empty() ? 0 : text.find(after);
  EXPECT_NE(start, std::string::npos) << after;
  const size_t pos = text.find(from, start == std::string::npos ? 0 : start);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos)
    text.replace(pos, from.size(), to);
  return text;
}

// Saves `program`, loads it, saves it again: the two files' bytes.
std::pair<std::string, std::string> save_load_save(const Program& program, const std::string& tag) {
  const std::string a = temp_path(tag + "_a.json"), b = temp_path(tag + "_b.json");
  save_program(a, program);
  save_program(b, load_program(a));
  return {read_text(a), read_text(b)};
}

class ProgramV4 : public ::testing::Test {
 protected:
  RobotModel rv_m1 = load_robot_model("rv-m1");

  // What loading `text` as prog.json says.
  std::string load_error(const std::string& text) {
    const std::string path = temp_path("v4_prog.json");
    write_text(path, text);
    return test::input_error_of([&] { load_program(path); }, "(no error)");
  }
};

TEST_F(ProgramV4, AnRvM1ProgramIsWrittenAsVersion4WithTheQuaternionOfItsJoints) {
  const Program p = test::pick_and_place(rv_m1);
  const std::string path = temp_path("v4_rv_m1.json");
  save_program(path, p);
  const Json file = Json::parse(read_text(path));
  EXPECT_EQ(file["version"], 4);
  EXPECT_EQ(kProgramFormatVersion, 4);
  ASSERT_EQ(file["waypoints"].size(), p.waypoints.size());
  for (size_t i = 0; i < p.waypoints.size(); ++i) {
    const Quaterniond written = file_quaternion(file["waypoints"][i]);
    const Quaterniond fk = tool_pose5(rv_m1, p.waypoints[i].q).quaternion;
    EXPECT_GE(written.w(), 0) << i << ": one of q and -q, w >= 0";
    EXPECT_NEAR(std::abs(written.norm() - 1), 0, 1e-11) << i;
    EXPECT_LT(written.angularDistance(fk), kQuaternionReadTolerance) << i;
  }
}

// A version-3 file (the golden pick and place as version 3 wrote it, without
// quaternions) reads with the quaternion of its joints and saves as version 4,
// then save -> load -> save is byte-identical.
TEST_F(ProgramV4, AVersion3FileGetsTheQuaternionOfItsJoints) {
  const Program v3 = load_program(test::data_path("program_v3.golden"));
  ASSERT_EQ(Json::parse(read_text(test::data_path("program_v3.golden")))["version"], 3);
  ASSERT_EQ(v3.waypoints.size(), 7u);
  for (const Waypoint& w : v3.waypoints)
    EXPECT_LT(w.pose.quaternion.angularDistance(tool_pose5(rv_m1, w.q).quaternion), 1e-12);
  const auto [first, second] = save_load_save(v3, "v3");
  EXPECT_EQ(first, second);
  EXPECT_EQ(first, read_text(test::data_path("program.golden")));
}

TEST_F(ProgramV4, AQuaternionThatIsNotTheJointsIsRefused) {
  const std::string path = temp_path("v4_wrong_q.json");
  save_program(path, test::pick_and_place(rv_m1));
  const std::string text = read_text(path);
  // Waypoint 3's tool turned 180 deg about its own approach: a unit
  // quaternion, but not the joints'.
  const Json file = Json::parse(text);
  const Quaterniond q3 = file_quaternion(file["waypoints"][3]);
  const Quaterniond turned = q3 * Quaterniond(0, 1, 0, 0);
  const std::string written = file["waypoints"][3]["tcp"]["quaternion"].dump();
  const std::string wrong = Json::array({turned.w() < 0 ? -turned.w() : turned.w(),
                                         turned.w() < 0 ? -turned.x() : turned.x(),
                                         turned.w() < 0 ? -turned.y() : turned.y(),
                                         turned.w() < 0 ? -turned.z() : turned.z()})
                                .dump();
  const std::string msg = load_error(replaced(text, written, wrong, "\"t\":3,"));
  EXPECT_NE(msg.find("v4_prog.json:12: waypoints[3].tcp.quaternion: differs by 180"),
            std::string::npos)
      << msg;
}

TEST_F(ProgramV4, ANonUnitQuaternionIsRefused) {
  const std::string path = temp_path("v4_norm.json");
  save_program(path, test::pick_and_place(rv_m1));
  const std::string text = read_text(path);
  const std::string written =
      Json::parse(text)["waypoints"][0]["tcp"]["quaternion"].dump();  // [0.5,-0.5,-0.5,0.5] or so
  const std::string msg = load_error(replaced(text, written, "[1,0.1,0,0]"));
  EXPECT_NE(msg.find("waypoints[0].tcp.quaternion: not a unit quaternion"), std::string::npos)
      << msg;
  EXPECT_NE(load_error(replaced(text, written, "[0,0,0,0]")).find("waypoints[0].tcp.quaternion"),
            std::string::npos);
  EXPECT_NE(load_error(replaced(text, written, "[1,0,0]")).find("waypoints[0].tcp.quaternion"),
            std::string::npos);
}

// A program taught on the UR5: six joints a waypoint, the URDF (absolute)
// and the tool link in the robot header, and the same bytes saved again.
TEST_F(ProgramV4, AUr5ProgramRoundTripsByteIdentically) {
  const RobotModel ur5 = test::load_test_arm(test::kUr5Urdf, test::kUr5ToolLink);
  ASSERT_EQ(ur5.dof(), 6);
  const Program p = test::program_at_joints(
      ur5,
      {test::joints_at_boundary(ur5, {10, -80, 70, -60, -90, 30}),
       test::joints_at_boundary(ur5, {10, -70, 75, -95, -90, 30}),
       test::joints_at_boundary(ur5, {-35.5, -80, 70, -80, -90, 12.25}),
       test::joints_at_boundary(ur5, {-35.5, -72, 77, -95, -90, 12.25}),
       test::joints_at_boundary(ur5, {0.123456789, -90, 0, -90, 0, 0}),
       // tool0 straight down, where roll is ill-conditioned
       test::joints_at_boundary(ur5, {0, -90, 90, -90, -90, 0})},
      0.03, "test: UR5 pick and place");
  const auto [first, second] = save_load_save(p, "ur5");
  EXPECT_EQ(first, second);

  const Json file = Json::parse(first);
  EXPECT_EQ(file["version"], 4);
  EXPECT_EQ(file["robot"]["urdf"], test::test_arm_path(test::kUr5Urdf));
  EXPECT_EQ(file["robot"]["tool_link"], "tool0");
  EXPECT_EQ(file["robot"]["name"], ur5.name);
  const Program loaded = load_program(temp_path("ur5_a.json"));
  ASSERT_EQ(loaded.waypoints.size(), p.waypoints.size());
  for (size_t i = 0; i < p.waypoints.size(); ++i) {
    EXPECT_EQ(file["waypoints"][i]["joints"].size(), 6u) << i;
    ASSERT_EQ(loaded.waypoints[i].q.size(), 6u) << i;
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(loaded.waypoints[i].q[j], p.waypoints[i].q[j], 1e-12) << i << " Q" << j + 1;
    EXPECT_LT(loaded.waypoints[i].pose.quaternion.angularDistance(p.waypoints[i].pose.quaternion),
              kQuaternionReadTolerance)
        << i;
  }
  EXPECT_EQ(loaded.robot_urdf, p.robot_urdf);
  EXPECT_EQ(loaded.tool_link, "tool0");
}

TEST_F(ProgramV4, FiveJointsForTheUr5AreRefused) {
  const RobotModel ur5 = test::load_test_arm(test::kUr5Urdf, test::kUr5ToolLink);
  const Program p = test::program_at_joints(
      ur5,
      {test::joints_at_boundary(ur5, {10, -80, 70, -60, -90, 30}),
       test::joints_at_boundary(ur5, {10, -70, 75, -95, -90, 30}),
       test::joints_at_boundary(ur5, {-35, -80, 70, -80, -90, 12}),
       test::joints_at_boundary(ur5, {-35, -72, 77, -95, -90, 12})},
      0.03, "test: UR5");
  const std::string path = temp_path("v4_ur5_five.json");
  save_program(path, p);
  const std::string msg = load_error(
      replaced(read_text(path), "\"joints\":[10,-80,70,-60,-90,30]", "\"joints\":[10,-80,70,-60,-90]"));
  EXPECT_NE(msg.find("waypoints[0].joints: 5 joint values, but"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has 6"), std::string::npos) << msg;
}

// The Panda's seven joints round-trip as well (its default tool link).
TEST_F(ProgramV4, APandaProgramRoundTripsByteIdentically) {
  const RobotModel panda = test::load_test_arm(test::kPandaUrdf);
  ASSERT_EQ(panda.dof(), 7);
  const Program p = test::panda_program(panda);
  const auto [first, second] = save_load_save(p, "panda");
  EXPECT_EQ(first, second);
  EXPECT_EQ(Json::parse(first)["waypoints"][0]["joints"].size(), 7u);
  EXPECT_EQ(Json::parse(first)["robot"]["tool_link"], "panda_hand_tcp");
}

}  // namespace
}  // namespace vdt

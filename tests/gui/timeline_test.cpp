// The timeline, the view and the panels show the same time: after a scrub the
// replay's play head is there, the Robot tab's joints are the program's then,
// and the view drew the robot as the cell simulation poses it then. Runs a
// GuiApp in this process (a window under the test's xvfb display).

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "gui_app.hpp"
#include "gui_test_util.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/program/timing.hpp"
#include "vdt/viz/program_state.hpp"

namespace vdt::gui {
namespace {

TEST(Timeline, TheViewAndThePanelsShowTheScrubbedTime) {
  if (!std::getenv("DISPLAY"))
    GTEST_SKIP() << "no DISPLAY: run through ctest (xvfb-run -a)";
  GuiOptions options;
  options.scene = test::default_scene_path();
  options.frames = 1;
  options.width = 480;
  options.height = 270;
  options.shadow_map_size = 0;
  // A program taught without a window: the scripted pick-and-place.
  const std::string golden = (std::filesystem::temp_directory_path() /
                              ("vdt_timeline_" + std::to_string(::getpid()) + ".json"))
                                 .string();
  {
    TeachController taught(options.scene);
    OperatorInput input;
    const test::GuiScript script =
        test::pick_and_place_script(taught.scene(), taught.robot(), "object2", "object1", "");
    input.set_palm(palm_on_robot_hand(taught.session()));
    test::run_without_window(parse_script(script.text, "script"), script.frames, input, taught);
    taught.save_program(golden);
  }
  GuiApp app(options);
  app.execute({"load_program", golden});
  Command scrub("scrub");
  scrub.time = 2.5;
  app.execute(scrub);
  ASSERT_NE(app.replay(), nullptr) << app.ui().status;
  EXPECT_DOUBLE_EQ(app.replay()->time(), 2.5);
  EXPECT_TRUE(app.ui().show_replay);
  ASSERT_EQ(app.run(), 0);

  // The timeline is the unit's time at SP 5 (vdt verify's default speed):
  // it lasts what the unit takes, and 2.5 s on it is the program time the
  // unit is at then.
  const Program program = load_program(golden);
  const viz::UnitClock clock(program, kTimelineUnitSpeed);
  EXPECT_NEAR(app.replay()->end(), unit_program_duration(program, 5), 1e-12);
  const double t = clock.program_time(2.5);
  EXPECT_DOUBLE_EQ(app.replay()->program_time(), t);
  EXPECT_NE(t, 2.5);

  // The program then, as sim poses it: the replay's (the Robot tab's) joints.
  const Scene scene = app.controller().program_scene();
  const RobotModel robot = app.controller().program_robot();
  std::vector<Isometry3d> X_WO;
  const viz::ProgramInstant at = viz::program_state_at(robot, program, scene, t, X_WO);
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_NEAR(app.replay()->instant().q[j], at.q[j], 1e-12) << j;

  // The view drew that robot: the same list as one built from that state.
  viz::StaticState state;
  state.q = at.q;
  state.finger_travel = at.finger_travel;
  state.X_WO = X_WO;
  state.held = at.held;
  RobotFrames frames;
  render::DrawList expected;
  viz::VizOptions viz;
  viz::build_draw_list(robot, scene, state, viz, frames, expected);
  const render::DrawList& drawn = app.view_list();
  ASSERT_EQ(drawn.solids.size(), expected.solids.size());
  for (size_t i = 0; i < drawn.solids.size(); ++i)
    EXPECT_TRUE(drawn.solids[i].X_WG.isApprox(expected.solids[i].X_WG, 1e-9)) << i;
  std::filesystem::remove(golden);
}

}  // namespace
}  // namespace vdt::gui

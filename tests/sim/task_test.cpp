// A task: program, scene and robot loaded in one place, the scene embedded or given.

#include "vdt/sim/task.hpp"

#include <gtest/gtest.h>

#include "support/program_builder.hpp"
#include "support/temp_dir.hpp"
#include "vdt/core/error.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt {
namespace {

TEST(Task, LoadsTheEmbeddedSceneAndWarnsOfAChangedRobot) {
  const test::TempDir dir;
  const Scene scene = load_scene(std::string(VDT_TEST_DATA_DIR) + "/scenes/open_box.json");
  const RobotModel robot = load_scene_robot(scene);
  Program p = test::empty_program_for(robot, scene.json);
  save_program(dir.file("p.json"), p);
  const Task task = load_task(dir.file("p.json"));
  ASSERT_TRUE(task.scene.has_value());
  EXPECT_EQ(task.scene->objects.size(), scene.objects.size());
  EXPECT_TRUE(task.warnings.empty());
  p.robot_hash = "0000";
  p.scene = nlohmann::json();
  save_program(dir.file("q.json"), p);
  const Task changed = load_task(dir.file("q.json"));
  EXPECT_EQ(changed.warnings.size(), 1u);
  EXPECT_THROW(task_scene(changed, "q.json"), InputError);
}

// A program taught with an earlier file of rv-m1.json (versions 1 and 2,
// which read as the same model, tests/data/robot) does not warn.
TEST(Task, AnEarlierFileOfTheSameDescriptionDoesNotWarn) {
  const test::TempDir dir;
  const Scene scene = load_scene(std::string(VDT_TEST_DATA_DIR) + "/scenes/open_box.json");
  const RobotModel robot = load_scene_robot(scene);
  for (int version : {1, 2}) {
    Program p = test::empty_program_for(robot, scene.json);
    p.robot_hash = load_robot_model(std::string(VDT_TEST_DATA_DIR) + "/robot/rv-m1.v" +
                                    std::to_string(version) + ".json")
                       .content_hash;
    save_program(dir.file("old.json"), p);
    EXPECT_TRUE(load_task(dir.file("old.json")).warnings.empty()) << version;
  }
}

}  // namespace
}  // namespace vdt

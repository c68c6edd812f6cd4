// The teaching workspace and the edits of its program (workflow/edit.hpp,
// workspace.hpp, session_file.hpp): taught segments and edits are one undo
// step each, undo of teaching takes back the last segment (not the whole
// binding), edits are checked by IK and by replay, and a session file gives
// back the same program and undo history.

#include "vdt/workflow/workspace.hpp"

#include <gtest/gtest.h>

#include "support/scene_builder.hpp"
#include "support/temp_dir.hpp"
#include "support/trace_builder.hpp"
#include "vdt/core/error.hpp"
#include "vdt/movemaster/export.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/verify/verify.hpp"
#include "vdt/workflow/edit.hpp"
#include "vdt/workflow/session_file.hpp"

namespace vdt {
namespace {

using workflow::EditKind;
using workflow::TeachWorkspace;

// The arm bent forward over the table; a pillar 150 mm to its left.
const Joints kQ0{0.0, 0.5, -1.2, -0.9, 0.0};

Scene pillar_scene() {
  Json objects = Json::array();
  objects.push_back(test::box_json("pillar", {40, 40, 300}, {0, 250, 0}, false));
  return test::build_scene(test::scene_json(kQ0, objects));
}

std::string text_of(const Program& p) {
  return program_to_json(p).dump();
}

class WorkspaceTest : public ::testing::Test {
 protected:
  WorkspaceTest()
      : scene_(pillar_scene()),
        robot_(load_scene_robot(scene_)),
        workspace_(scene_, robot_, TeachOptions{}) {}

  // Binds, moves 40 mm up, closes the gripper (an event: a new segment),
  // moves 40 mm forward, lets go.
  void teach_two_segments() {
    test::TraceBuilder trace(robot_, kQ0, 60);
    const Isometry3d X_WT0 = tool_pose(robot_, kQ0);
    Isometry3d up = X_WT0, forward = X_WT0;
    up.translation().z() += 0.04;
    forward.translation() += Vector3d(0.04, 0, 0.04);
    trace.hold(0.2, 1.0).move_to(up, 0.5, 1.0).key(true, 1.0).move_to(forward, 0.5, 1.0);
    trace.hold(0.2, 0.0);
    for (const hand::HandSample& s : trace.samples())
      workspace_.step(s);
  }

  Scene scene_;
  RobotModel robot_;
  TeachWorkspace workspace_;
};

TEST(EditKind, NamesReadBack) {
  for (EditKind k : {EditKind::DeleteWaypoint, EditKind::SetWaypoint, EditKind::InsertWaypoint,
                     EditKind::MoveEvent, EditKind::SetMotion, EditKind::Teach}) {
    EditKind back = EditKind::Teach;
    ASSERT_TRUE(workflow::edit_kind_from_string(to_string(k), &back));
    EXPECT_EQ(back, k);
  }
  EditKind unused;
  EXPECT_FALSE(workflow::edit_kind_from_string("teleport", &unused));
}

TEST_F(WorkspaceTest, UndoOfTeachingTakesBackTheLastSegmentNotTheBinding) {
  teach_two_segments();
  const Program taught = workspace_.program();
  ASSERT_EQ(taught.events.size(), 1u);
  ASSERT_EQ(workspace_.edits().undo_steps().size(), 2u);
  EXPECT_EQ(workspace_.edits().undo_steps()[1].kind, EditKind::Teach);

  // The second segment (the close and the move after it) goes; the first stays.
  ASSERT_NE(workspace_.undo(), nullptr);
  EXPECT_TRUE(workspace_.program().events.empty());
  EXPECT_GT(workspace_.program().waypoints.size(), 1u);
  EXPECT_LT(workspace_.program().waypoints.size(), taught.waypoints.size());
  EXPECT_TRUE(workspace_.session().state().bound);

  // Redo feeds the segment's samples again: the same program.
  ASSERT_NE(workspace_.redo(), nullptr);
  EXPECT_EQ(text_of(workspace_.program()), text_of(taught));
}

TEST_F(WorkspaceTest, AnEditWhileRecordingAppliesToTheProgramBeingRecorded) {
  // Bind and move up: recording; delete a waypoint while still bound.
  test::TraceBuilder trace(robot_, kQ0, 60);
  const Isometry3d X_WT0 = tool_pose(robot_, kQ0);
  Isometry3d up = X_WT0, forward = X_WT0;
  up.translation().z() += 0.04;
  forward.translation() += Vector3d(0.04, 0, 0.04);
  trace.hold(0.2, 1.0).move_to(up, 0.5, 1.0);
  const size_t first_part = trace.samples().size();
  trace.move_to(forward, 0.5, 1.0).hold(0.2, 0.0);
  const std::vector<hand::HandSample> samples = trace.samples();
  for (size_t k = 0; k < first_part; ++k)
    workspace_.step(samples[k]);
  const Program before = workspace_.program();
  const size_t n = before.waypoints.size();
  ASSERT_GE(n, 3u);
  ASSERT_TRUE(workspace_.delete_waypoint(1).ok);
  EXPECT_TRUE(workspace_.recording());
  EXPECT_EQ(workspace_.program().waypoints.size(), n - 1);

  // Teaching goes on: the later waypoints follow the edited program.
  for (size_t k = first_part; k < samples.size(); ++k)
    workspace_.step(samples[k]);
  EXPECT_TRUE(workspace_.recording());
  const Program& taught = workspace_.program();
  const size_t session_n = workspace_.session().program().waypoints.size();
  ASSERT_GT(session_n, n);
  EXPECT_EQ(taught.waypoints.size(), session_n - 1);
  EXPECT_EQ(taught.waypoints[1].q, before.waypoints[2].q);
  EXPECT_EQ(taught.waypoints.back().q, workspace_.session().program().waypoints.back().q);
  for (size_t i = 1; i < taught.waypoints.size(); ++i)
    EXPECT_GE(taught.waypoints[i].t, taught.waypoints[i - 1].t) << i;

  // Undo: the segment taught after the edit, then the edit; stop freezes it all.
  const auto& steps = workspace_.edits().undo_steps();
  ASSERT_GE(steps.size(), 3u);
  EXPECT_EQ(steps[steps.size() - 2].kind, EditKind::DeleteWaypoint);
  ASSERT_EQ(workspace_.undo()->kind, EditKind::Teach);
  EXPECT_EQ(workspace_.program().waypoints.size(), n - 1);
  ASSERT_EQ(workspace_.undo()->kind, EditKind::DeleteWaypoint);
  EXPECT_EQ(text_of(workspace_.program()), text_of(before));
  ASSERT_NE(workspace_.redo(), nullptr);
  ASSERT_NE(workspace_.redo(), nullptr);
  EXPECT_EQ(workspace_.program().waypoints.size(), session_n - 1);
  const Program edited = workspace_.program();
  workspace_.stop();
  EXPECT_EQ(text_of(workspace_.program()), text_of(edited));
  EXPECT_TRUE(verify_program(edited, scene_, robot_).ok());

  // Recording again after stop goes on from the program as it stands.
  ASSERT_TRUE(workspace_.delete_waypoint(1).ok);
  workspace_.record();
  EXPECT_EQ(workspace_.program().waypoints.size(), session_n - 2);
}

TEST_F(WorkspaceTest, DeleteMoveUndoRedoAndTheProgramVerifies) {
  teach_two_segments();
  workspace_.stop();
  const Program taught = workspace_.program();
  const int n = static_cast<int>(taught.waypoints.size());
  ASSERT_GE(n, 4);
  const int event_at = taught.events[0].waypoint;
  const int victim = event_at == 1 ? 2 : 1;

  // Delete one, move another 10 mm down.
  ASSERT_TRUE(workspace_.delete_waypoint(victim).ok);
  EXPECT_EQ(static_cast<int>(workspace_.program().waypoints.size()), n - 1);
  Pose5 pose = workspace_.program().waypoints[n - 2].pose;
  pose.p_WT.z() -= 0.01;
  const workflow::EditResult moved = workspace_.set_waypoint_pose(n - 2, pose);
  ASSERT_TRUE(moved.ok) << moved.reason;
  EXPECT_NEAR(workspace_.program().waypoints[n - 2].pose.p_WT.z(), pose.p_WT.z(), 1e-9);
  const Program edited = workspace_.program();

  // Undo the move, undo the delete, redo both.
  ASSERT_EQ(workspace_.undo()->kind, EditKind::SetWaypoint);
  ASSERT_EQ(workspace_.undo()->kind, EditKind::DeleteWaypoint);
  EXPECT_EQ(text_of(workspace_.program()), text_of(taught));
  ASSERT_NE(workspace_.redo(), nullptr);
  ASSERT_NE(workspace_.redo(), nullptr);
  EXPECT_EQ(text_of(workspace_.program()), text_of(edited));
  EXPECT_EQ(workspace_.redo(), nullptr);

  // The edited program verifies in its scene.
  const VerifyReport report = verify_program(edited, scene_, robot_);
  EXPECT_TRUE(report.ok()) << report_to_json(report, scene_).dump(2);
}

TEST_F(WorkspaceTest, AnUnreachableOrCollidingEditIsRefusedWithItsReason) {
  teach_two_segments();
  workspace_.stop();
  const std::string before = text_of(workspace_.program());
  const size_t steps = workspace_.edits().undo_steps().size();
  Pose5 far = workspace_.program().waypoints[1].pose;
  far.p_WT = Vector3d(2.0, 0, 0.2);
  const workflow::EditResult r = workspace_.set_waypoint_pose(1, far);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("unreachable"), std::string::npos) << r.reason;

  // Into the pillar: the replay finds a collision naming it.
  Pose5 into = workspace_.program().waypoints[1].pose;
  into.p_WT = Vector3d(0.0, 0.25, 0.15);
  const workflow::EditResult c = workspace_.set_waypoint_pose(1, into);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.reason.find("collision"), std::string::npos) << c.reason;
  EXPECT_NE(c.reason.find("pillar"), std::string::npos) << c.reason;

  // Deleting the event's waypoint is refused; nothing changed.
  EXPECT_FALSE(workspace_.delete_waypoint(workspace_.program().events[0].waypoint).ok);
  EXPECT_EQ(text_of(workspace_.program()), before);
  EXPECT_EQ(workspace_.edits().undo_steps().size(), steps);
}

TEST_F(WorkspaceTest, InsertMoveEventAndStraightMotion) {
  teach_two_segments();
  workspace_.stop();
  const int n = static_cast<int>(workspace_.program().waypoints.size());
  ASSERT_TRUE(workspace_.insert_waypoint(0).ok);
  ASSERT_EQ(static_cast<int>(workspace_.program().waypoints.size()), n + 1);
  // The robot's present joints, after waypoint 0.
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_DOUBLE_EQ(workspace_.program().waypoints[1].q[j], workspace_.session().state().q[j]);
  const int event_at = workspace_.program().events[0].waypoint;
  ASSERT_TRUE(workspace_.move_event(0, event_at + 1).ok);
  EXPECT_EQ(workspace_.program().events[0].waypoint, event_at + 1);
  ASSERT_TRUE(workspace_.set_motion(n, Motion::Straight).ok);
  EXPECT_EQ(workspace_.program().waypoints[n].motion, Motion::Straight);
  EXPECT_FALSE(workspace_.set_motion(0, Motion::Straight).ok);
}

TEST_F(WorkspaceTest, ASavedSessionOpensWithTheSameProgramAndHistory) {
  teach_two_segments();
  workspace_.stop();
  ASSERT_TRUE(workspace_.delete_waypoint(1).ok || workspace_.delete_waypoint(2).ok);
  ASSERT_NE(workspace_.undo(), nullptr);  // one step to redo
  const test::TempDir dir;
  const std::string path = dir.file("session.json");
  workflow::save_session(path, workspace_, "pillar.json");

  const workflow::SessionFile file = workflow::load_session(path);
  const auto opened = workflow::open_session(file, TeachOptions{}, path);
  EXPECT_EQ(text_of(opened->program()), text_of(workspace_.program()));
  EXPECT_EQ(opened->history().size(), workspace_.history().size());
  const auto& a = workspace_.edits().undo_steps();
  const auto& b = opened->edits().undo_steps();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind);
    EXPECT_EQ(a[i].description, b[i].description);
    EXPECT_EQ(a[i].samples.size(), b[i].samples.size());
  }
  ASSERT_EQ(opened->edits().redo_steps().size(), 1u);
  EXPECT_EQ(text_of(opened->edits().redo_steps()[0].after),
            text_of(workspace_.edits().redo_steps()[0].after));
  // Saved again, it is the same file.
  EXPECT_EQ(workflow::session_to_text(*opened, "pillar.json"),
            workflow::session_to_text(workspace_, "pillar.json"));
}

// Issue 30: the export's metadata lists the edits made since teaching, each
// with its kind, waypoint and time from the start of teaching; a session
// file keeps them.
TEST_F(WorkspaceTest, TheEditsSinceTeachingGoIntoTheExportsMetadata) {
  teach_two_segments();
  workspace_.stop();
  const double end_of_teaching = workspace_.session().state().t - workspace_.session().start_time();
  ASSERT_TRUE(workspace_.set_motion(2, Motion::Straight).ok);
  const int deleted = workspace_.delete_waypoint(1).ok   ? 1
                      : workspace_.delete_waypoint(3).ok ? 3
                                                         : -1;
  ASSERT_GE(deleted, 1);
  const std::vector<ExportEdit> edits = workflow::edits_since_teaching(workspace_.edits());
  ASSERT_EQ(edits.size(), 2u);  // the taught segments are not listed
  EXPECT_EQ(edits[0].kind, "set_motion");
  EXPECT_EQ(edits[0].waypoint, 2);
  EXPECT_EQ(edits[1].kind, "delete_waypoint");
  EXPECT_EQ(edits[1].waypoint, deleted);
  EXPECT_EQ(edits[1].description, "delete waypoint " + std::to_string(deleted));
  for (const ExportEdit& e : edits)
    EXPECT_NEAR(e.t, end_of_teaching, 1e-9);

  ExportOptions options;
  options.edits = edits;
  const ExportResult exported = export_program(workspace_.program(), robot_, options);
  ASSERT_TRUE(exported.ok()) << exported.failure;
  const Json meta = Json::parse(exported.meta);
  EXPECT_EQ(meta["version"], 3);
  ASSERT_EQ(meta["edits"].size(), 2u);
  EXPECT_EQ(meta["edits"][1]["kind"], "delete_waypoint");
  EXPECT_EQ(meta["edits"][1]["waypoint"], deleted);
  EXPECT_NEAR(meta["edits"][1]["t"].get<double>(), end_of_teaching, 1e-3);
  // Without edits the list is empty.
  EXPECT_TRUE(Json::parse(export_program(workspace_.program(), robot_).meta)["edits"].empty());

  // A saved and opened session has the same edits.
  const test::TempDir dir;
  const std::string path = dir.file("session.json");
  workflow::save_session(path, workspace_, "pillar.json");
  const auto opened = workflow::open_session(workflow::load_session(path), TeachOptions{}, path);
  const std::vector<ExportEdit> again = workflow::edits_since_teaching(opened->edits());
  ASSERT_EQ(again.size(), edits.size());
  for (size_t i = 0; i < edits.size(); ++i) {
    EXPECT_EQ(again[i].kind, edits[i].kind);
    EXPECT_EQ(again[i].waypoint, edits[i].waypoint);
    EXPECT_NEAR(again[i].t, edits[i].t, 1e-9);
  }
}

TEST(SessionFile, TheFuzzersSeedReads) {
  // fuzz/seeds/session/small.json: the golden program with one step to undo.
  const workflow::SessionFile f = workflow::load_session(std::string(VDT_SOURCE_DATA_DIR) +
                                                         "/../fuzz/seeds/session/small.json");
  EXPECT_EQ(f.history.size(), 1u);
  EXPECT_EQ(f.program.waypoints.size(), 7u);
  ASSERT_EQ(f.undo.size(), 1u);
  EXPECT_EQ(f.undo[0].kind, EditKind::DeleteWaypoint);
  // A version-1 file: its steps have no waypoint or time.
  EXPECT_EQ(f.undo[0].waypoint, -1);
  EXPECT_EQ(f.undo[0].t, 0.0);
}

TEST(SessionFile, MalformedInputIsRefusedNamingTheField) {
  const auto refuses = [](const std::string& text, const std::string& field) {
    try {
      workflow::parse_session(text, "bad.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "bad.json");
      EXPECT_NE(e.where().field.find(field), std::string::npos) << e.what();
    }
  };
  refuses(R"({"format": "vdt-program", "version": 1})", "format");
  refuses(R"({"format": "vdt-teach-session", "version": 7})", "version");
  refuses(R"({"format": "vdt-teach-session", "version": 1,
              "units": {"length": "m", "angle": "deg", "time": "s"}})",
          "units");
  refuses(R"({"format": "vdt-teach-session", "version": 1,
              "units": {"length": "mm", "angle": "deg", "time": "s"},
              "scene_path": "", "scene": {}, "trace": [{"t": "x"}]})",
          "trace[0]");
}

}  // namespace
}  // namespace vdt

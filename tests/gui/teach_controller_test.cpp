// TeachController: the pick-and-place taught through it verifies; undo takes
// back the last segment exactly; a live trace replays to the same program;
// record / stop freezes; refine, export, save and load work on program().

#include "teach_controller.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "gui_test_util.hpp"
#include "support/file_bytes.hpp"
#include "support/input_error.hpp"
#include "support/temp_dir.hpp"
#include "vdt/core/atomic_file.hpp"
#include "vdt/core/error.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt::gui {
namespace {

namespace fs = std::filesystem;

class Controller : public ::testing::Test {
 protected:
  // The pick-and-place of the default scene, taught without a window.
  void teach(TeachController& controller, OperatorInput& input, const std::string& tail = "") {
    const test::GuiScript script = test::pick_and_place_script(
        controller.scene(), controller.robot(), "object2", "object1", tail);
    input.set_palm(palm_on_robot_hand(controller.session()));
    test::run_without_window(parse_script(script.text, "script"), script.frames, input, controller);
  }

  test::TempDir temp_dir_;  // removed with the fixture
  const fs::path dir_ = temp_dir_.path();
};

TEST_F(Controller, PickAndPlaceVerifiesAndMeetsTheGoal) {
  TeachController controller(test::default_scene_path());
  EXPECT_TRUE(controller.session().options().filter);
  OperatorInput input;
  teach(controller, input);
  const Program& program = controller.program();
  ASSERT_EQ(program.events.size(), 2u);
  EXPECT_EQ(program.events[0].object, "object2");
  EXPECT_EQ(program.events[1].action, GripperAction::Open);
  const VerifyReport report = controller.verify().report;
  EXPECT_TRUE(report.ok()) << report_to_json(report, controller.scene()).dump();
  ASSERT_EQ(report.goals.size(), 1u);
  EXPECT_TRUE(report.goals[0].met) << report.goals[0].detail;
  // Taught segments: to the close, to the open (and on to the release).
  EXPECT_GE(controller.workspace().edits().undo_steps().size(), 2u);
}

TEST_F(Controller, UndoTakesBackTheLastSegmentExactly) {
  TeachController controller(test::default_scene_path());
  OperatorInput input;
  teach(controller, input);
  const size_t after_first = controller.program().waypoints.size();
  const Isometry3d X_WO_placed = controller.session().object_pose(1);
  const size_t samples_first = controller.history().size();

  // A second segment: grasp again and move the robot up 30 mm.
  input.set_palm(palm_on_robot_hand(controller.session()));
  input.set_grasp_key(true);
  for (int f = 0; f < 60; ++f) {
    input.move(Vector3d(0, 0, 0.0005));
    controller.step(input.next_sample());
  }
  const size_t steps = controller.workspace().edits().undo_steps().size();
  ASSERT_GT(controller.program().waypoints.size(), after_first);

  // Undo: back to the program just before the second binding.
  const workflow::EditStep* step = controller.undo();
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->kind, workflow::EditKind::Teach);
  // (the open segment was closed by the undo, then taken back)
  EXPECT_EQ(controller.workspace().edits().undo_steps().size(), steps);
  EXPECT_EQ(controller.program().waypoints.size(), after_first);
  EXPECT_EQ(controller.history().size(),
            samples_first);  // the second grasp bound on its first sample
  EXPECT_FALSE(controller.session().state().bound);
  EXPECT_TRUE(controller.session().object_pose(1).isApprox(X_WO_placed, 1e-12));

  // Redo: the segment again, the same program.
  ASSERT_NE(controller.redo(), nullptr);
  EXPECT_GT(controller.program().waypoints.size(), after_first);
  ASSERT_NE(controller.undo(), nullptr);

  // Undo every segment: the scene's start, no program.
  while (controller.undo() != nullptr) {
  }
  EXPECT_TRUE(controller.program().waypoints.empty());
  EXPECT_TRUE(
      controller.session().object_pose(1).isApprox(controller.scene().objects[1].X_WO, 1e-12));
}

TEST_F(Controller, ALiveTraceReplaysToTheSameProgram) {
  const std::string trace = (dir_ / "live.trace.jsonl").string();
  TeachController live(test::default_scene_path());
  live.start_trace(trace);
  EXPECT_TRUE(live.tracing());
  OperatorInput input;
  teach(live, input);
  live.stop_trace();

  TeachController played(test::default_scene_path());
  played.play_trace(trace);
  ASSERT_TRUE(played.playing_trace());
  EXPECT_NEAR(played.trace_start_time(), kFramePeriod, 1e-9);
  // Fed over "frames" of the trace's clock, as the window does.
  double t = played.trace_start_time() - kFramePeriod;
  while (played.playing_trace())
    played.advance_trace(t += kFramePeriod);
  const Program& a = live.program();
  const Program& b = played.program();
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  ASSERT_EQ(a.events.size(), b.events.size());
  // The trace holds 1e-6 mm and 1e-9 quaternions, so the replay agrees closely, not bit for bit.
  for (size_t i = 0; i < a.waypoints.size(); ++i)
    for (int j = 0; j < kNumJoints; ++j)
      ASSERT_NEAR(a.waypoints[i].q[j], b.waypoints[i].q[j], 1e-6) << i;
  EXPECT_THROW(played.play_trace((dir_ / "missing.jsonl").string()), InputError);
}

// Issue 27, item 1: the window's trace was opened with std::ofstream, which
// truncated the file behind a symlink and kept no rule of core/file_rules.hpp.
// It is recorded as `--save-trace` records: PATH.partial, renamed over PATH.
TEST_F(Controller, TheWindowsTraceFollowsTheOutputRules) {
  // A symlink at the trace's path is replaced, the file behind it kept.
  const std::string kept = (dir_ / "kept.jsonl").string();
  const std::string link = (dir_ / "link.jsonl").string();
  write_file_atomically(kept, "not a trace\n");
  ASSERT_EQ(::chmod(kept.c_str(), 0600), 0);
  fs::create_symlink(kept, link);
  TeachController live(test::default_scene_path());
  live.start_trace(link);
  OperatorInput input;
  for (int f = 0; f < 5; ++f)
    live.step(input.next_sample());
  EXPECT_TRUE(fs::exists(link + ".partial"));
  live.stop_trace();
  EXPECT_FALSE(live.tracing());
  EXPECT_FALSE(fs::exists(link + ".partial"));
  ASSERT_FALSE(fs::is_symlink(link));
  EXPECT_EQ(hand::read_trace_file(link).size(), 5u);
  EXPECT_EQ(test::file_bytes(kept), "not a trace\n");

  // Replacing a 0600 trace keeps it 0600.
  live.start_trace(kept);
  live.step(input.next_sample());
  live.stop_trace();
  EXPECT_EQ(fs::status(kept).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);

  // A killed session's PATH.partial is kept: the window refuses to start.
  const std::string killed = (dir_ / "killed.jsonl").string();
  write_file_atomically(killed + ".partial", "a killed session's samples\n");
  EXPECT_THROW(live.start_trace(killed), InputError);
  EXPECT_FALSE(live.tracing());
  EXPECT_EQ(test::file_bytes(killed + ".partial"), "a killed session's samples\n");

  // A FIFO or a directory is refused at once, naming it.
  const std::string fifo = (dir_ / "fifo.jsonl").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(test::input_error_of([&] { live.start_trace(fifo); }).find("a FIFO"),
            std::string::npos);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_THROW(live.start_trace(dir_.string()), InputError);
}

// Issue 27, item 7: the window saved sessions it could not reopen (26k
// samples made 18.5 MB, and sessions were read up to 16 MiB).
TEST_F(Controller, ASessionOf26kSamplesSavesAndReopens) {
  constexpr size_t kSamples = 26000;
  TeachController controller(test::default_scene_path());
  OperatorInput input;
  // Taught all along (the robot's hand held, moved back and forth 20 mm),
  // so that the session holds a waypoint for each sample, as the did.
  input.set_palm(palm_on_robot_hand(controller.session()));
  input.set_grasp_key(true);
  for (size_t i = 0; i < kSamples; ++i) {
    input.move(Vector3d(i % 80 < 40 ? 0.0005 : -0.0005, 0, 0));
    controller.step(input.next_sample());
  }
  const std::string path = (dir_ / "long.session.json").string();
  controller.save_session(path);
  EXPECT_GT(fs::file_size(path), std::uintmax_t{16} << 20);
  TeachController reopened(test::default_scene_path());
  reopened.open_session(path);
  EXPECT_EQ(reopened.history().size(), kSamples);
}

TEST_F(Controller, StopFreezesRefineExportSaveAndLoad) {
  TeachController controller(test::default_scene_path());
  OperatorInput input;
  teach(controller, input);
  const size_t n = controller.program().waypoints.size();
  controller.stop();
  EXPECT_FALSE(controller.recording());
  // More samples do not change the frozen copy.
  input.set_grasp_key(true);
  input.set_palm(palm_on_robot_hand(controller.session()));
  for (int f = 0; f < 20; ++f) {
    input.move(Vector3d(0, 0, 0.001));
    controller.step(input.next_sample());
  }
  EXPECT_EQ(controller.program().waypoints.size(), n);
  EXPECT_GT(controller.session().program().waypoints.size(), n);
  controller.record();
  EXPECT_GT(controller.program().waypoints.size(), n);
  controller.stop();

  // Refine keeps the events and verifies.
  RefineOptions o;
  const RefineResult r = controller.refine(o);
  EXPECT_LT(r.points_after, r.points_before);
  EXPECT_EQ(controller.program().waypoints.size(), static_cast<size_t>(r.points_after));
  EXPECT_EQ(controller.program().events.size(), 2u);
  EXPECT_TRUE(controller.verify().ok());

  // Export in the three formats; save and load round trip.
  for (const auto& [format, file] :
       {std::pair{ExportFormat::Movemaster, "p.txt"}, std::pair{ExportFormat::Csv, "p.csv"},
        std::pair{ExportFormat::Json, "p.export.json"}}) {
    const ExportResult e = controller.export_to((dir_ / file).string(), format);
    EXPECT_TRUE(e.ok()) << e.failure;
    EXPECT_TRUE(fs::exists(dir_ / file));
  }
  EXPECT_TRUE(fs::exists(dir_ / "p.txt.meta.json"));
  const std::string saved = (dir_ / "refined.json").string();
  controller.save_program(saved);
  TeachController other(test::default_scene_path());
  other.load_program(saved);
  EXPECT_FALSE(other.recording());
  EXPECT_EQ(other.program().waypoints.size(), controller.program().waypoints.size());
  EXPECT_TRUE(other.verify().ok());
  EXPECT_THROW(other.load_program((dir_ / "missing.json").string()), InputError);

  // The scene saves as read and opens again.
  const std::string scene = (dir_ / "scene.json").string();
  controller.save_scene(scene);
  other.open_scene(scene);
  EXPECT_EQ(other.scene().objects.size(), 2u);
  EXPECT_TRUE(other.recording());
  EXPECT_TRUE(other.program().waypoints.empty());
}

}  // namespace
}  // namespace vdt::gui

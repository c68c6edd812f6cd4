#include "vdt/viz/page_messages.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "support/bundled_files.hpp"
#include "support/trace_builder.hpp"
#include "viz_test_util.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/hand/trace.hpp"
#include "vdt/viz/program_state.hpp"

namespace vdt::viz {
namespace {

// Keeps what a publisher sends.
class RecordingPage final : public hand::PageLink {
 public:
  void set_scene(std::string message) override { scenes.push_back(std::move(message)); }
  void send_state(std::string message) override { states.push_back(std::move(message)); }
  void send(std::string message) override { others.push_back(std::move(message)); }
  std::optional<hand::PageCommand> next_command() override { return std::nullopt; }
  std::optional<std::chrono::steady_clock::time_point> last_message() const override {
    return std::nullopt;
  }
  std::vector<std::string> scenes, states, others;
};

class PageMessages : public ::testing::Test {
 protected:
  void SetUp() override {
    const Scene scene = load_scene(test::default_scene_path());
    session_ = std::make_unique<TeachSession>(load_scene_robot(scene), scene);
    std::ifstream in(test::default_trace_path());
    hand::TraceReader reader(in, "pick_and_place.trace.jsonl");
    while (auto s = reader.next())
      samples_.push_back(*s);
  }
  std::unique_ptr<TeachSession> session_;
  std::vector<hand::HandSample> samples_;
};

TEST_F(PageMessages, TheSceneGivesEverySolidAndTheStateEveryPose) {
  session_->step(samples_.at(0));
  render::DrawList list;
  const DrawLayout layout = build_draw_list(*session_, {}, list);
  const render::Camera camera;
  const Json scene = Json::parse(scene_message(list, layout, camera));
  EXPECT_EQ(scene["type"], "scene");
  EXPECT_EQ(scene["version"], kPageMessageVersion);
  ASSERT_EQ(scene["solids"].size(), list.solids.size());
  for (size_t i = 0; i < list.solids.size(); ++i) {
    const Json& s = scene["solids"][i];
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(s["size"][k].get<double>(), list.solids[i].size[k], 1e-5);
    EXPECT_NEAR(s["color"][0].get<double>(), list.solids[i].color.r, 1e-4);
  }
  EXPECT_EQ(scene["groups"]["robot"], Json::array({layout.robot.begin, layout.robot.end}));
  EXPECT_EQ(scene["groups"]["hand"][1].get<int>() - scene["groups"]["hand"][0].get<int>(), 19);
  EXPECT_NEAR(scene["camera"]["fov_y_deg"].get<double>(), 40.0, 1e-9);

  std::string text;
  state_message(list, page_status(*session_), text);
  const Json state = Json::parse(text);
  ASSERT_EQ(state["poses"].size(), 7 * list.solids.size());
  for (size_t i = 0; i < list.solids.size(); ++i) {
    const Isometry3d& X = list.solids[i].X_WG;
    const Eigen::Quaterniond q(X.linear());
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(state["poses"][7 * i + k].get<double>(), X.translation()[k], 5e-6);
    // q and -q are the same rotation
    const double dot = q.w() * state["poses"][7 * i + 3].get<double>() +
                       q.x() * state["poses"][7 * i + 4].get<double>() +
                       q.y() * state["poses"][7 * i + 5].get<double>() +
                       q.z() * state["poses"][7 * i + 6].get<double>();
    EXPECT_NEAR(std::abs(dot), 1.0, 1e-3) << i;
  }
  EXPECT_EQ(state["lines"].size(), list.lines.size());
  EXPECT_EQ(state["status"]["samples"], 1);
  EXPECT_EQ(state["status"]["bound"], session_->state().bound);
}

TEST_F(PageMessages, TheStatusFollowsTheSession) {
  // Teach the whole bundled trace: it binds, grasps and releases.
  bool held_seen = false;
  for (const auto& s : samples_) {
    session_->step(s);
    const PageStatus status = page_status(*session_);
    if (!status.held.empty()) {
      held_seen = true;
      EXPECT_EQ(status.held, session_->scene().objects[session_->state().gripper.held].name);
      EXPECT_TRUE(status.closed);
    }
    EXPECT_EQ(status.bound, session_->state().bound);
  }
  EXPECT_TRUE(held_seen);
  const PageStatus end = page_status(*session_);
  EXPECT_EQ(end.waypoints, session_->counters().waypoints);
  EXPECT_EQ(end.problems, static_cast<int>(session_->problems().size()));
  std::string text;
  render::DrawList list;
  build_draw_list(*session_, {}, list);
  state_message(list, end, text);
  const Json status = Json::parse(text)["status"];
  EXPECT_EQ(status["waypoints"], end.waypoints);
  EXPECT_NEAR(status["gripper"]["opening_mm"].get<double>(), 1e3 * end.opening, 0.01);
}

TEST_F(PageMessages, ANewSceneOnlyWhenTheShapesChange) {
  RecordingPage page;
  PagePublisher publisher(page, *session_);
  publisher.publish(*session_);  // no sample yet: no hand
  EXPECT_EQ(page.scenes.size(), 1u);
  EXPECT_EQ(page.states.size(), 1u);
  session_->step(samples_.at(0));
  publisher.publish(*session_);  // the hand appears
  EXPECT_EQ(page.scenes.size(), 2u);
  for (size_t i = 1; i < 40; ++i) {
    session_->step(samples_.at(i));
    publisher.publish(*session_);
  }
  EXPECT_EQ(page.scenes.size(), 2u);
  EXPECT_EQ(page.states.size(), 41u);
  EXPECT_TRUE(page.others.empty());
}

TEST_F(PageMessages, TheCameraFramesTheCellAsVdtRenderIso) {
  RecordingPage page;
  PagePublisher publisher(page, *session_);
  // vdt render's list: start joints, fingers open, the hand on the robot's hand.
  const RobotModel& robot = session_->robot();
  StaticState start;
  start.q = session_->scene().initial_joints;
  start.finger_travel = {0.5 * robot.max_opening, 0.5 * robot.max_opening};
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, start.q, start.finger_travel, frames);
  const hand::HandPose resting = hand_on_robot(robot, frames);
  start.hand = &resting;
  render::DrawList list;
  build_draw_list(robot, session_->scene(), start, {}, frames, list);
  const render::Camera iso = render::parse_camera("iso", list.bounds(), kPageViewAspect);
  EXPECT_LT((publisher.camera().eye - iso.eye).norm(), 1e-12);
  EXPECT_LT((publisher.camera().target - iso.target).norm(), 1e-12);
}

TEST_F(PageMessages, SameShapesComparesShapesNotPoses) {
  render::DrawList a;
  a.add_box(Isometry3d::Identity(), Vector3d(0.1, 0.1, 0.1), {1, 0, 0, 1});
  render::DrawList b = a;
  b.solids[0].X_WG.translation() = Vector3d(1, 2, 3);
  EXPECT_TRUE(same_shapes(a, b));
  b.solids[0].size.x() = 0.2;
  EXPECT_FALSE(same_shapes(a, b));
  b = a;
  b.solids[0].color.g = 0.5f;
  EXPECT_FALSE(same_shapes(a, b));
  b = a;
  b.add_sphere(Vector3d::Zero(), 0.1, {1, 1, 1, 1});
  EXPECT_FALSE(same_shapes(a, b));
}

// `list` as draw lists were before meshes had poses of their own: every
// mesh's triangles posed in W.
render::DrawList with_meshes_as_triangles(const render::DrawList& list) {
  render::DrawList out = list;
  out.meshes.clear();
  for (const render::MeshSolid& m : list.meshes)
    for (const Eigen::Vector3i& t : m.triangles)
      out.add_triangle(m.X_WG * m.vertices_G[t[0]], m.X_WG * m.vertices_G[t[1]],
                       m.X_WG * m.vertices_G[t[2]], m.color);
  return out;
}

// What the publisher sent for a sample before meshes had poses of their
// own: a scene whenever a mesh's triangles in W changed, then the state.
// `shown` is the list of the last scene.
size_t bytes_sent_before(const TeachSession& session, render::DrawList& shown) {
  render::DrawList list;
  const DrawLayout layout = build_draw_list(session, {}, list);
  const render::DrawList legacy = with_meshes_as_triangles(list);
  size_t bytes = 0;
  if (!same_shapes(legacy, shown)) {
    bytes += scene_message(legacy, layout, render::Camera{}).size();
    shown = legacy;
  }
  std::string state;
  state_message(legacy, page_status(session), state);
  return bytes + state.size();
}

// A URDF arm whose links are STL meshes (the UR5 of tests/data/robots) lifts
// its tool 50 mm: the scene goes out once (and once more when the operator's
// hand appears), not at every motion; each sample then costs a state only.
// Prints the bytes a sample sends while the arm moves.
TEST(PageMessagesOfAMeshArm, AMovingMeshLinkSendsItsPoseNotItsTriangles) {
  const Scene scene = test::ur5_mesh_scene();
  TeachSession session(load_scene_robot(scene), scene);
  RecordingPage page;
  PagePublisher publisher(page, session);
  publisher.publish(session);
  ASSERT_EQ(page.scenes.size(), 1u);
  Json first = Json::parse(page.scenes[0]);
  EXPECT_GT(first["meshes"].size(), 0u) << "the UR5's links are meshes";
  EXPECT_TRUE(first["triangles"]["positions"].empty());

  // Grasp the robot's hand, then lift the tool 50 mm in half a second.
  test::TraceBuilder trace(session.robot(), session.state().q);
  const Isometry3d X_WT0 = session.frames().X_WT;
  trace.hold(0.05, 1.0);
  const size_t grasped = trace.samples().size();
  trace.move_to(make_pose(X_WT0.translation() + Vector3d(0, 0, 0.05), X_WT0.linear()), 0.5, 1.0);
  size_t bytes = 0, bytes_before = 0, frames = 0;
  render::DrawList shown_before;
  for (size_t n = 0; n < trace.samples().size(); ++n) {
    const size_t scenes = page.scenes.size(), states = page.states.size();
    session.step(trace.samples()[n]);
    publisher.publish(session);
    const size_t before = bytes_sent_before(session, shown_before);
    if (n < grasped)
      continue;  // the hand appears and binds
    bytes_before += before;
    EXPECT_TRUE(session.state().bound) << n;
    for (size_t i = scenes; i < page.scenes.size(); ++i)
      bytes += page.scenes[i].size();
    for (size_t i = states; i < page.states.size(); ++i)
      bytes += page.states[i].size();
    ++frames;
  }
  ASSERT_GT(frames, 10u);
  EXPECT_GT((session.frames().X_WT.translation() - X_WT0.translation()).norm(), 0.04)
      << "the arm did not move";
  const double per_frame = static_cast<double>(bytes) / static_cast<double>(frames);
  std::printf("mesh arm moving: %zu frames, %zu scenes in all, %.0f bytes a frame (%.0f with "
              "the meshes' triangles posed in W)\n",
              frames, page.scenes.size(), per_frame,
              static_cast<double>(bytes_before) / static_cast<double>(frames));
  EXPECT_EQ(page.scenes.size(), 2u) << "a scene at the start and when the hand appeared";
  EXPECT_LT(per_frame, 2.5 * page.states.back().size());

  // The last state poses each mesh where the draw list puts it.
  render::DrawList list;
  build_draw_list(session, {}, list);
  Json state = Json::parse(page.states.back());
  ASSERT_EQ(state["mesh_poses"].size(), 7 * list.meshes.size());
  for (size_t i = 0; i < list.meshes.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(state["mesh_poses"][7 * i + k].get<double>(), list.meshes[i].X_WG.translation()[k],
                  5e-6);
}

}  // namespace
}  // namespace vdt::viz

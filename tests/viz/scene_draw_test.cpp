#include "vdt/viz/scene_draw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>

#include "support/scene_builder.hpp"
#include "vdt/core/units.hpp"
#include "vdt/render/renderer.hpp"
#include "vdt/viz/program_state.hpp"
#include "viz_test_util.hpp"

namespace vdt::viz {
namespace {

constexpr int kRobotSolids = 9;  // rv-m1: nine components, one shape each

// First solid of robot component `component` (components in order, each
// geometry in order).
int component_solid(const RobotModel& robot, int component) {
  int index = 0;
  for (int i = 0; i < component; ++i)
    index += static_cast<int>(robot.components[i].geometry.size());
  return index;
}

bool near(const Isometry3d& a, const Isometry3d& b, double tol = 1e-12) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() < tol;
}

bool inside_box(const render::Solid& s, const Vector3d& p_W) {
  const Vector3d p_G = s.X_WG.inverse() * p_W;
  return (p_G.cwiseAbs().array() <= 0.5 * s.size.array() + 1e-12).all();  // faces included
}

class SceneDraw : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = load_scene(test::default_scene_path());
    robot_ = load_scene_robot(scene_);
    state_.q = scene_.initial_joints;
    state_.finger_travel = {0.5 * robot_.max_opening, 0.5 * robot_.max_opening};
    frames_.resize(robot_);
    forward_kinematics(robot_, state_.q, state_.finger_travel, frames_);
    hand_ = hand_on_robot(robot_, frames_);
    state_.hand = &hand_;
  }

  // A scene of one shaft (cylinder) and one block with a blind hole.
  static Scene peg_scene() {
    Scene s;
    const SceneObject peg =
        test::cylinder_object("peg", 0.008, 0.05, make_pose(Vector3d(0.2, 0.25, 0)));
    const SceneObject block =
        test::block_with_hole_object("block", Vector3d(0.06, 0.05, 0.04), 0.0085, 0.03,
                                     make_pose(Vector3d(0.3, 0.2, 0), rot_z(0.3)), true);
    s.objects = {peg, block};
    return s;
  }

  Scene scene_;
  RobotModel robot_;
  StaticState state_;
  RobotFrames frames_;
  hand::HandPose hand_;
  VizOptions options_;
  render::DrawList list_;
};

TEST_F(SceneDraw, DefaultSceneHasTheExpectedItems) {
  const DrawLayout layout = build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  // Robot 9, two cubes, the 19 hand parts, the grasp zone; boxes have no lines.
  EXPECT_EQ(layout.robot.size(), kRobotSolids);
  EXPECT_EQ(layout.objects.size(), 2);
  EXPECT_EQ(layout.operator_hand.size(), hand::kHandPartCount);
  EXPECT_EQ(layout.grasp_zone.size(), 1);
  EXPECT_EQ(list_.solids.size(), static_cast<size_t>(kRobotSolids + 2 + 19 + 1));
  EXPECT_TRUE(list_.lines.empty());
  ASSERT_TRUE(list_.table.has_value());
  // The table covers the reach rectangle and both cubes.
  const Eigen::Vector2d half = 0.5 * list_.table->size_xy;
  for (const SceneObject& o : scene_.objects) {
    const Eigen::Vector2d d = (o.X_WO.translation().head<2>() - list_.table->center_xy).cwiseAbs();
    EXPECT_TRUE((d.array() < half.array()).all()) << o.name;
  }
  EXPECT_GE(list_.table->size_xy.x(), 1.4);
  // Only the grasp zone is translucent.
  for (int i = 0; i < static_cast<int>(list_.solids.size()); ++i)
    EXPECT_EQ(list_.solids[i].color.translucent(), i == layout.grasp_zone.begin) << i;

  // Everything optional hidden: robot and cubes only, no table.
  options_.show_hand = options_.show_grasp_zone = options_.show_table = false;
  build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  EXPECT_EQ(list_.solids.size(), static_cast<size_t>(kRobotSolids + 2));
  EXPECT_FALSE(list_.table.has_value());
}

TEST_F(SceneDraw, RobotHandBoxIsWhereForwardKinematicsPutsIt) {
  build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  // Every component's shape sits at X_WL * X_LG with its size and colour.
  for (int c = 0; c < static_cast<int>(robot_.components.size()); ++c) {
    const Geometry& g = robot_.components[c].geometry.front();
    const render::Solid& s = list_.solids[component_solid(robot_, c)];
    EXPECT_TRUE(near(s.X_WG, frames_.X_WL[c] * g.X_LG)) << robot_.components[c].name;
  }
  // The hand box: centred half its length along T's approach axis from the
  // flange, which is tool_length behind T.
  const render::Solid& hand = list_.solids[component_solid(robot_, robot_.hand_index)];
  const Geometry& g = robot_.components[robot_.hand_index].geometry.front();
  const Isometry3d X_WT = tool_pose(robot_, state_.q);
  const Vector3d p_WF = X_WT * Vector3d(-robot_.dims.tool_length, 0, 0);
  const Vector3d expected = p_WF + X_WT.linear().col(0) * (0.5 * g.size.x());
  EXPECT_LT((hand.X_WG.translation() - expected).norm(), 1e-9);
  EXPECT_TRUE(hand.size.isApprox(g.size));
  EXPECT_FLOAT_EQ(hand.color.r, static_cast<float>(robot_.components[robot_.hand_index].color.x()));
  // The start pose points the hand down: its box lies above the TCP.
  EXPECT_GT(hand.X_WG.translation().z(), X_WT.translation().z());
}

TEST_F(SceneDraw, CubesSitOnTheirBottomFaces) {
  const DrawLayout layout = build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  for (int i = 0; i < 2; ++i) {
    const render::Solid& s = list_.solids[layout.objects.begin + i];
    const SceneObject& o = scene_.objects[i];
    EXPECT_TRUE(s.size.isApprox(o.size));
    EXPECT_NEAR(s.X_WG.translation().z(), 0.5 * o.size.z(), 1e-12);
    EXPECT_TRUE(s.X_WG.translation().head<2>().isApprox(o.X_WO.translation().head<2>()));
  }
}

// Issue 15's shapes: a sphere stands on its bottom point, a compound draws
// each part in the object's frame, a mesh at the object's pose.
TEST_F(SceneDraw, SphereCompoundAndMeshAreDrawn) {
  const std::string dir = std::string(VDT_SOURCE_DATA_DIR) + "/../scenes/";
  for (const char* name : {"tray_and_ball", "mesh_parts"}) {
    const Scene scene = load_scene(dir + name + ".json");
    for (const SceneObject& o : scene.objects) {
      render::DrawList list;
      add_object(o, o.X_WO, options_, list);
      EXPECT_EQ(static_cast<int>(list.solids.size()), object_solid_count(o, options_)) << o.name;
      if (o.shape == ObjectShape::Sphere) {
        ASSERT_EQ(list.solids.size(), 1u);
        EXPECT_EQ(list.solids[0].shape, render::Shape::kSphere);
        EXPECT_NEAR(list.solids[0].X_WG.translation().z(), o.radius, 1e-12);
      } else if (o.shape == ObjectShape::Compound) {
        ASSERT_EQ(list.solids.size(), o.parts.size());
        const Vector3d p_W = o.X_WO * (o.parts[1].X_OP * Vector3d(0, 0, 0.5 * o.parts[1].size.z()));
        EXPECT_TRUE(list.solids[1].X_WG.translation().isApprox(p_W, 1e-12)) << o.name;
      } else if (o.shape == ObjectShape::Mesh) {
        ASSERT_TRUE(o.mesh);
        // One mesh at the object's pose, sharing the object's triangles in O.
        ASSERT_EQ(list.meshes.size(), 1u);
        EXPECT_TRUE(list.triangles.empty());
        EXPECT_EQ(list.meshes[0].triangles.data(), o.mesh->triangles.data());
        EXPECT_EQ(list.meshes[0].vertices_G.size(), o.mesh->vertices_O.size());
        EXPECT_TRUE(list.meshes[0].X_WG.isApprox(o.X_WO, 1e-12));
        // The bounds hold the mesh: the cube's top 30 mm above the table.
        if (o.name == "cube") {
          EXPECT_NEAR(list.bounds().max().z(), 0.030, 1e-9);
        }
      }
    }
  }
}

TEST_F(SceneDraw, CylinderBlockWithHoleAndTheirAuxLines) {
  const Scene scene = peg_scene();
  options_.show_hand = options_.show_grasp_zone = false;
  state_.hand = nullptr;
  const DrawLayout layout = build_draw_list(robot_, scene, state_, options_, frames_, list_);
  const int block_solids = 4 + 2 * options_.hole_strips;
  EXPECT_EQ(object_solid_count(scene.objects[1], options_), block_solids);
  EXPECT_EQ(layout.objects.size(), 1 + block_solids);
  // The lines drawn are object_aux_lines' in W: the peg's two, yellow, then
  // the hole's one, cyan.
  ASSERT_EQ(list_.lines.size(), 3u);
  int line = 0;
  for (const SceneObject& o : scene.objects) {
    for (const Segment& s : object_aux_lines(o, options_.aux).segments) {
      EXPECT_LT((list_.lines[line].p_WA - o.X_WO * s.a).norm(), 1e-12);
      EXPECT_LT((list_.lines[line].p_WB - o.X_WO * s.b).norm(), 1e-12);
      const render::Rgba want = o.has_hole() ? options_.hole_line : options_.shaft_line;
      EXPECT_FLOAT_EQ(list_.lines[line].color.b, want.b);
      EXPECT_FLOAT_EQ(list_.lines[line].width_px, options_.line_width_px);
      ++line;
    }
  }
  // Captured: the peg's and the hole's lines turn magenta and wider.
  state_.held = 0;
  state_.captured_hole = 1;
  build_draw_list(robot_, scene, state_, options_, frames_, list_);
  for (const render::Line& l : list_.lines) {
    EXPECT_FLOAT_EQ(l.color.g, options_.captured_line.g);
    EXPECT_FLOAT_EQ(l.width_px, options_.captured_line_width_px);
  }
  // Lines off: none.
  options_.show_aux_lines = false;
  build_draw_list(robot_, scene, state_, options_, frames_, list_);
  EXPECT_TRUE(list_.lines.empty());
}

TEST_F(SceneDraw, HoleIsOpenDownToItsBottomAndTheBlockIsSolidAround) {
  const Scene scene = peg_scene();
  const SceneObject& block = scene.objects[1];
  render::DrawList list;
  add_object(block, block.X_WO, options_, list);
  ASSERT_EQ(static_cast<int>(list.solids.size()), object_solid_count(block, options_));
  const auto covered = [&](const Vector3d& p_O) {
    for (const render::Solid& s : list.solids)
      if (inside_box(s, block.X_WO * p_O))
        return true;
    return false;
  };
  const double h = block.size.z(), z0 = h - block.hole_depth, r = block.hole_radius;
  // Inside the round hole nothing is drawn, at any depth and direction.
  for (double z = z0 + 0.001; z < h; z += 0.004)
    for (int k = 0; k < 36; ++k) {
      const double a = 2 * kPi * k / 36;
      EXPECT_FALSE(covered(Vector3d(0.98 * r * std::cos(a), 0.98 * r * std::sin(a), z)))
          << "angle " << a << " z " << z;
    }
  // Around it (beyond the strips' steps) and under it the block is solid.
  const double step = 2 * r / options_.hole_strips;
  for (int k = 0; k < 36; ++k) {
    const double a = 2 * kPi * k / 36, rr = r + 2 * step;
    EXPECT_TRUE(covered(Vector3d(rr * std::cos(a), rr * std::sin(a), 0.5 * (z0 + h)))) << a;
  }
  EXPECT_TRUE(covered(Vector3d(0, 0, 0.5 * z0)));
  EXPECT_TRUE(covered(Vector3d(0.029, 0.024, h - 0.001)));  // a top corner
  // The darker disc at the bottom is the last solid.
  EXPECT_EQ(list.solids.back().shape, render::Shape::kCylinder);
  EXPECT_LT(list.solids.back().color.r, static_cast<float>(block.color.x()));
}

TEST_F(SceneDraw, StatusOutlinesTheMovingLinksAndContactsAreOutlined) {
  build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  const render::DrawList free_list = list_;
  for (const render::Solid& s : free_list.solids)
    EXPECT_FALSE(s.outlined());
  for (const RobotStatus status : {RobotStatus::Bound, RobotStatus::Rejected}) {
    state_.status = status;
    build_draw_list(robot_, scene_, state_, options_, frames_, list_);
    const render::Rgba want =
        state_color(status == RobotStatus::Bound ? StateMark::Bound : StateMark::Rejected);
    for (int c = 0; c < static_cast<int>(robot_.components.size()); ++c) {
      const render::Solid& s = list_.solids[component_solid(robot_, c)];
      const bool base = robot_.components[c].parent < 0;
      // The state is the outline's; the link keeps its own colour.
      EXPECT_FLOAT_EQ(s.color.r, free_list.solids[component_solid(robot_, c)].color.r);
      EXPECT_FLOAT_EQ(s.color.g, free_list.solids[component_solid(robot_, c)].color.g);
      EXPECT_EQ(s.outlined(), !base) << robot_.components[c].name;
      if (!base) {
        EXPECT_FLOAT_EQ(s.outline.r, want.r) << robot_.components[c].name;
        EXPECT_FLOAT_EQ(s.outline.g, want.g) << robot_.components[c].name;
        EXPECT_FLOAT_EQ(s.outline.b, want.b) << robot_.components[c].name;
      }
    }
  }
  // The tint is still there when asked for: rejected turns the links red.
  VizOptions tinted = options_;
  tinted.tint_robot = true;
  build_draw_list(robot_, scene_, state_, tinted, frames_, list_);
  const int forearm = component_solid(robot_, robot_.hand_index);
  EXPECT_LT(list_.solids[forearm].color.g - free_list.solids[forearm].color.g, -0.05f);
  // The held object is outlined as held.
  state_.status = RobotStatus::Free;
  state_.held = 1;
  DrawLayout held_layout = build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  EXPECT_FLOAT_EQ(list_.solids[held_layout.objects.begin + 1].outline.b,
                  state_color(StateMark::Held).b);
  EXPECT_FALSE(list_.solids[held_layout.objects.begin].outlined());
  state_.held = -1;
  // A contact between the hand component and object2 outlines exactly those.
  state_.status = RobotStatus::Free;
  const int object2_body = static_cast<int>(robot_.components.size()) + 1;
  const ContactPair contacts[] = {{robot_.hand_index, object2_body}, {object2_body, kTable}};
  state_.contacts = contacts;
  const DrawLayout layout = build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  std::set<int> outlined;
  for (int i = 0; i < static_cast<int>(list_.solids.size()); ++i)
    if (list_.solids[i].highlight) {
      outlined.insert(i);
      EXPECT_FLOAT_EQ(list_.solids[i].outline.g, state_color(StateMark::Contact).g);
    }
  EXPECT_EQ(outlined,
            (std::set<int>{component_solid(robot_, robot_.hand_index), layout.objects.begin + 1}));
}

TEST_F(SceneDraw, ObjectPosesOverrideTheScenes) {
  const std::vector<Isometry3d> poses = {make_pose(Vector3d(0.1, 0.3, 0.05)),
                                         scene_.objects[1].X_WO};
  state_.X_WO = poses;
  const DrawLayout layout = build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  EXPECT_TRUE(
      list_.solids[layout.objects.begin].X_WG.translation().isApprox(Vector3d(0.1, 0.3, 0.065)));
}

TEST_F(SceneDraw, RefillingKeepsTheListsCapacity) {
  build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  const auto* solids = list_.solids.data();
  const size_t capacity = list_.solids.capacity();
  for (int k = 0; k < 5; ++k) {
    state_.q[0] += 0.1;
    build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  }
  EXPECT_EQ(list_.solids.data(), solids);
  EXPECT_EQ(list_.solids.capacity(), capacity);
}

TEST_F(SceneDraw, SessionStateIsDrawnBoundAndWithTheHand) {
  Scene scene = scene_;
  TeachSession session(robot_, std::move(scene));
  // Before the first sample: no operator hand yet.
  DrawLayout layout = build_draw_list(session, options_, list_);
  EXPECT_EQ(layout.robot.size(), kRobotSolids);
  EXPECT_EQ(layout.operator_hand.size(), 0);
  const render::Rgba free_color = list_.solids[component_solid(robot_, robot_.hand_index)].color;

  // Grasp the robot's hand for 0.1 s: bound, outlined, hand drawn.
  hand::HandSample sample;
  sample.X_WP = session.frames().X_WL[robot_.hand_index] * make_pose(Vector3d(0.03, 0, 0));
  sample.flex_count = 5;
  for (int k = 0; k < 5; ++k)
    sample.flex[k] = 1.0;
  for (int k = 1; k <= 12; ++k) {
    sample.t = k / 120.0;
    session.step(sample);
  }
  ASSERT_TRUE(session.state().bound);
  layout = build_draw_list(session, options_, list_);
  EXPECT_EQ(layout.operator_hand.size(), hand::kHandPartCount);
  EXPECT_EQ(layout.grasp_zone.size(), 1);
  // Bound: the moving links outlined in the bound colour, their own colour kept.
  const render::Solid& hand_solid = list_.solids[component_solid(robot_, robot_.hand_index)];
  EXPECT_EQ(hand_solid.color.g, free_color.g);
  EXPECT_EQ(hand_solid.outline.b, state_color(StateMark::Bound).b);
  EXPECT_EQ(hand_solid.outline.r, state_color(StateMark::Bound).r);
  EXPECT_TRUE(list_.solids[layout.operator_hand.begin + hand::kPalmPart].X_WG.isApprox(
      session.state().hand.X_WG[hand::kPalmPart]));
}

TEST_F(SceneDraw, SessionOutlinesPartsInContact) {
  // object2 moved to touch the robot's right finger from outside.
  Scene scene = scene_;
  const Isometry3d X_WT = tool_pose(robot_, scene.initial_joints);
  const Component& finger = robot_.components[robot_.finger_index[1]];
  const Vector3d p_WQ =
      frames_.X_WL[robot_.finger_index[1]] * finger.geometry.front().X_LG.translation();
  // The finger's outer face is 4 mm beyond its centre along -y of T.
  // The cube turned to face it, 10 um away (closer than the contact margin).
  const Vector3d out = -X_WT.linear().col(1);
  Isometry3d X_WO = make_pose(Vector3d::Zero(), rot_z(kPi / 2 + scene.initial_joints[0]));
  X_WO.translation() = p_WQ + out * (0.004 + 0.010 + 1e-5);
  X_WO.translation().z() = p_WQ.z() - 0.010;
  scene.objects[1].X_WO = X_WO;
  TeachSession session(robot_, std::move(scene));
  const DrawLayout layout = build_draw_list(session, options_, list_);
  EXPECT_TRUE(list_.solids[component_solid(robot_, robot_.finger_index[1])].highlight);
  EXPECT_TRUE(list_.solids[layout.objects.begin + 1].highlight);
  EXPECT_FALSE(list_.solids[layout.objects.begin].highlight);
  options_.show_contacts = false;
  build_draw_list(session, options_, list_);
  for (const render::Solid& s : list_.solids)
    EXPECT_FALSE(s.highlight);
}

// Rendering checks, headless (Mesa llvmpipe without a GPU).
class SceneRender : public SceneDraw {
 protected:
  void SetUp() override {
    SceneDraw::SetUp();
    context_ = std::make_unique<render::HeadlessContext>();
    renderer_ = std::make_unique<render::Renderer>();
  }
  void TearDown() override {
    renderer_.reset();
    context_.reset();
  }

  static int difference(const std::uint8_t* a, const std::uint8_t* b) {
    return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
  }

  std::unique_ptr<render::HeadlessContext> context_;
  std::unique_ptr<render::Renderer> renderer_;
};

TEST_F(SceneRender, FrontViewShowsTheRobotWhereForwardKinematicsPutsIt) {
  constexpr int kW = 640, kH = 360;
  options_.show_hand = options_.show_grasp_zone = false;
  const DrawLayout layout = build_draw_list(robot_, scene_, state_, options_, frames_, list_);
  const render::Camera camera =
      render::camera_preset(render::CameraView::kFront, list_.bounds(), double(kW) / kH);
  const render::Image image = renderer_->render_to_image(list_, camera, kW, kH);

  // Not blank: many distinct colours.
  std::set<std::uint32_t> colours;
  for (size_t i = 0; i < image.rgba.size(); i += 4)
    colours.insert(image.rgba[i] << 16 | image.rgba[i + 1] << 8 | image.rgba[i + 2]);
  EXPECT_GT(colours.size(), 200u);

  // The same view without the robot, to tell the robot's pixels.
  render::DrawList no_robot = list_;
  no_robot.solids.erase(no_robot.solids.begin() + layout.robot.begin,
                        no_robot.solids.begin() + layout.robot.end);
  const render::Image empty = renderer_->render_to_image(no_robot, camera, kW, kH);

  // The robot's hand (its box centre, from FK) is drawn there, grey like the hand.
  const Vector3d p_W_hand =
      list_.solids[component_solid(robot_, robot_.hand_index)].X_WG.translation();
  const auto px = camera.project_to_pixel(p_W_hand, kW, kH);
  ASSERT_TRUE(px.has_value());
  const int x = static_cast<int>(px->x()), y = static_cast<int>(px->y());
  ASSERT_TRUE(x >= 0 && x < kW && y >= 0 && y < kH) << x << ", " << y;
  const std::uint8_t* p = image.pixel(x, y);
  EXPECT_GT(difference(p, empty.pixel(x, y)), 40)
      << "hand pixel looks like the scene without robot";
  const std::uint8_t* bg = image.pixel(2, 2);
  EXPECT_GT(difference(p, bg), 40);
  EXPECT_LT(std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}), 40) << "hand is grey";

  // The upper arm (its box centre) is orange.
  const Vector3d p_W_arm =
      list_.solids[component_solid(robot_, robot_.find("upper_arm"))].X_WG.translation();
  const auto pa = camera.project_to_pixel(p_W_arm, kW, kH);
  ASSERT_TRUE(pa.has_value());
  const std::uint8_t* a = image.pixel(static_cast<int>(pa->x()), static_cast<int>(pa->y()));
  EXPECT_GT(a[0], a[2] + 60) << int(a[0]) << " " << int(a[1]) << " " << int(a[2]);
  EXPECT_GT(a[0], a[1]);

  // The red cube object2 is red where it is.
  const Vector3d p_W_cube = list_.solids[layout.objects.begin + 1].X_WG.translation();
  const auto pc = camera.project_to_pixel(p_W_cube, kW, kH);
  ASSERT_TRUE(pc.has_value());
  const std::uint8_t* c = image.pixel(static_cast<int>(pc->x()), static_cast<int>(pc->y()));
  EXPECT_GT(c[0], c[1] + 60);
  EXPECT_GT(c[0], c[2] + 60);
}

TEST_F(SceneRender, HoleIsDarkFromAbove) {
  constexpr int kW = 320, kH = 320;
  const Scene scene = peg_scene();
  const SceneObject& block = scene.objects[1];
  render::DrawList list;
  add_object(block, block.X_WO, options_, list);
  const render::Camera camera = render::camera_preset(render::CameraView::kTop, list.bounds(), 1.0);
  const render::Image image = renderer_->render_to_image(list, camera, kW, kH);
  const auto brightness = [&](const Vector3d& p_O) {
    const auto px = camera.project_to_pixel(block.X_WO * p_O, kW, kH);
    EXPECT_TRUE(px.has_value());
    const std::uint8_t* p = image.pixel(static_cast<int>(px->x()), static_cast<int>(px->y()));
    return p[0] + p[1] + p[2];
  };
  const double h = block.size.z();
  const int hole = brightness(Vector3d(0, 0, h - block.hole_depth));
  const int rim = brightness(Vector3d(0.02, 0.018, h));
  EXPECT_LT(hole + 100, rim) << "hole " << hole << " rim " << rim;
}

}  // namespace
}  // namespace vdt::viz

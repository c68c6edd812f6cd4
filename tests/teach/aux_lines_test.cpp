#include "vdt/teach/aux_lines.hpp"

#include <gtest/gtest.h>

#include "support/scene_builder.hpp"
#include "support/trace_builder.hpp"
#include "vdt/core/units.hpp"
#include "vdt/movemaster/export.hpp"
#include "vdt/program/refine.hpp"
#include "vdt/teach/session.hpp"

namespace vdt {
namespace {

using test::TraceBuilder;

constexpr double kMm = 1e-3;
constexpr double kDown = -kPi / 2;

// ---------------------------------------------------------------- segment_distance

TEST(SegmentDistance, HandComputedCases) {
  double s = -1, t = -1;
  // Crossing perpendicular segments 2 apart in z, closest at their midpoints.
  EXPECT_NEAR(segment_distance(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), Vector3d(0, -1, 2),
                               Vector3d(0, 1, 2), &s, &t),
              2.0, 1e-12);
  EXPECT_NEAR(s, 0.5, 1e-12);
  EXPECT_NEAR(t, 0.5, 1e-12);
  // Parallel, overlapping, 3 apart.
  EXPECT_NEAR(segment_distance(Vector3d(0, 0, 0), Vector3d(0, 0, 1), Vector3d(3, 0, 0.5),
                               Vector3d(3, 0, 2)),
              3.0, 1e-12);
  // Collinear, a gap of 1 between the ends.
  EXPECT_NEAR(segment_distance(Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(2, 0, 0),
                               Vector3d(5, 0, 0), &s, &t),
              1.0, 1e-12);
  EXPECT_NEAR(s, 1.0, 1e-12);
  EXPECT_NEAR(t, 0.0, 1e-12);
  // End of one to the interior of the other: (0,0,0)-(1,0,0) and (3,-1,4)-(3,1,4): (1,0,0)-(3,0,4).
  EXPECT_NEAR(segment_distance(Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(3, -1, 4),
                               Vector3d(3, 1, 4), &s, &t),
              std::sqrt(4.0 + 16.0), 1e-12);
  EXPECT_NEAR(s, 1.0, 1e-12);
  EXPECT_NEAR(t, 0.5, 1e-12);
  // Degenerate: two points 3-4-5.
  EXPECT_NEAR(
      segment_distance(Vector3d(0, 0, 0), Vector3d(0, 0, 0), Vector3d(3, 4, 0), Vector3d(3, 4, 0)),
      5.0, 1e-12);
  // A point against a segment: perpendicular foot inside.
  EXPECT_NEAR(segment_distance(Vector3d(1, 2, 0), Vector3d(1, 2, 0), Vector3d(0, 0, 0),
                               Vector3d(4, 0, 0), &s, &t),
              2.0, 1e-12);
  EXPECT_NEAR(t, 0.25, 1e-12);
  // Symmetric in its arguments.
  const Vector3d a0(0.1, 0.2, 0.3), a1(1.1, -0.4, 0.9), b0(-0.5, 0.7, 0.2), b1(0.8, 0.1, -0.6);
  EXPECT_NEAR(segment_distance(a0, a1, b0, b1), segment_distance(b0, b1, a0, a1), 1e-12);
}

// ---------------------------------------------------------------- scenes by hand

// A movable cylinder (28 mm across, 30 mm long by default) standing at `at` [m].
SceneObject cylinder(const std::string& name, const Vector3d& at, double radius = 14 * kMm,
                     double length = 30 * kMm) {
  return test::cylinder_object(name, radius, length, make_pose(at));
}

// The fixed 80 x 80 x 120 mm block with a 14.5 mm hole 100 mm deep.
SceneObject block_with_hole(const std::string& name, const Isometry3d& X_WO) {
  return test::block_with_hole_object(name, Vector3d(0.08, 0.08, 0.12), 14.5 * kMm, 0.100, X_WO,
                                      false);
}

Isometry3d rot_x(double deg, const Vector3d& at) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(deg_to_rad(deg), Vector3d::UnitX()).toRotationMatrix();
  X.translation() = at;
  return X;
}

const Vector3d kHoleAt(0, 0.3, 0);

// Scene: 0 = block with hole at kHoleAt, 1 = cylinder somewhere else.
Scene hole_scene(const Isometry3d& X_WH = make_pose(kHoleAt)) {
  Scene s;
  s.objects.push_back(block_with_hole("block", X_WH));
  s.objects.push_back(cylinder("shaft", Vector3d(0.15, 0.25, 0)));
  return s;
}

std::vector<Isometry3d> poses(const Scene& s) {
  std::vector<Isometry3d> out;
  for (const SceneObject& o : s.objects)
    out.push_back(o.X_WO);
  return out;
}

// Distance of point p from the vertical line through the hole.
double off_axis(const Vector3d& p) {
  return (p.head<2>() - kHoleAt.head<2>()).norm();
}

// ---------------------------------------------------------------- object_aux_lines

TEST(ObjectAuxLines, CylinderHoleAndNone) {
  const AuxLineOptions options;
  const ObjectAuxLines c = object_aux_lines(cylinder("c", Vector3d::Zero()), options);
  EXPECT_FALSE(c.is_hole);
  ASSERT_EQ(c.segments.size(), 2u);
  EXPECT_LT((c.segments[0].a - Vector3d(0, 0, 0.030)).norm(), 1e-12);
  EXPECT_LT((c.segments[0].b - Vector3d(0, 0, 0.070)).norm(), 1e-12);
  EXPECT_LT((c.segments[1].a - Vector3d(0, 0, 0)).norm(), 1e-12);
  EXPECT_LT((c.segments[1].b - Vector3d(0, 0, -0.040)).norm(), 1e-12);

  const ObjectAuxLines h = object_aux_lines(block_with_hole("h", make_pose(kHoleAt)), options);
  EXPECT_TRUE(h.is_hole);
  ASSERT_EQ(h.segments.size(), 1u);
  EXPECT_LT((h.segments[0].a - Vector3d(0, 0, 0.020)).norm(), 1e-12);  // the hole's bottom
  EXPECT_LT((h.segments[0].b - Vector3d(0, 0, 0.160)).norm(), 1e-12);  // 40 mm above the mouth

  SceneObject none = cylinder("n", Vector3d::Zero());
  none.aux_mode = AuxLinesMode::None;
  EXPECT_TRUE(object_aux_lines(none, options).segments.empty());
  AuxLineOptions off;
  off.enabled = false;
  EXPECT_TRUE(object_aux_lines(cylinder("c", Vector3d::Zero()), off).segments.empty());
  // A plain box has none.
  SceneObject box;
  box.size = Vector3d(0.02, 0.02, 0.02);
  EXPECT_TRUE(object_aux_lines(box, options).segments.empty());
}

// ---------------------------------------------------------------- capture

TEST(AuxLineConstraint, CapturesWithin3mmAndNearlyParallel) {
  const Scene s = hole_scene();
  AuxLineConstraint aux(s, AuxLineOptions{});
  const Isometry3d X =
      make_pose(Vector3d(0.002, 0.3, 0.13));  // 2 mm beside the axis, above the block
  bool captured = false;
  aux.constrain(1, X, X, poses(s), &captured);
  EXPECT_TRUE(captured);
  EXPECT_NE(aux.state().mode, AuxState::Mode::Free);
  EXPECT_EQ(aux.state().hole_object, 0);
}

TEST(AuxLineConstraint, NoCapture5mmAway) {
  const Scene s = hole_scene();
  AuxLineConstraint aux(s, AuxLineOptions{});
  const Isometry3d X = make_pose(Vector3d(0.005, 0.3, 0.13));
  bool captured = true;
  const Isometry3d out = aux.constrain(1, X, X, poses(s), &captured);
  EXPECT_FALSE(captured);
  EXPECT_EQ(aux.state().mode, AuxState::Mode::Free);
  EXPECT_EQ(out.matrix(), X.matrix());  // free: the goal as given
}

TEST(AuxLineConstraint, NoCaptureTilted20Degrees) {
  const Scene s = hole_scene();
  AuxLineConstraint aux(s, AuxLineOptions{});
  const Isometry3d X = rot_x(20, Vector3d(0.001, 0.3, 0.13));  // 1 mm off, but 20 deg tilted
  bool captured = true;
  aux.constrain(1, X, X, poses(s), &captured);
  EXPECT_FALSE(captured);
  EXPECT_EQ(aux.state().mode, AuxState::Mode::Free);
}

TEST(AuxLineConstraint, AHoleTilted30DegreesGetsNoConstraint) {
  const Isometry3d X_WH = rot_x(30, Vector3d(0, 0.3, 0.03));
  const Scene s = hole_scene(X_WH);
  const std::vector<std::string> warnings = aux_line_warnings(s, AuxLineOptions{});
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind("block:", 0), 0u) << warnings[0];
  EXPECT_NE(warnings[0].find("30.0 deg"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("no auxiliary-line constraint"), std::string::npos) << warnings[0];
  // Exactly on the tilted hole's axis: still no capture.
  AuxLineConstraint aux(s, AuxLineOptions{});
  const Isometry3d X = X_WH * make_pose(Vector3d(0, 0, 0.13));
  bool captured = true;
  aux.constrain(1, X, X, poses(s), &captured);
  EXPECT_FALSE(captured);
  EXPECT_EQ(aux.state().mode, AuxState::Mode::Free);
  // An upright hole gives no warning.
  EXPECT_TRUE(aux_line_warnings(hole_scene(), AuxLineOptions{}).empty());
}

// ---------------------------------------------------------------- snapping

TEST(AuxLineConstraint, NoSnapStepMovesThePartsAxisMoreThanTheCaptureDistance) {
  const Scene s = hole_scene();
  const AuxLineOptions options;
  AuxLineConstraint aux(s, options);
  // 2.5 mm beside the axis and tilted 8 deg: a snap of several steps.
  Isometry3d now = rot_x(8, Vector3d(0.0025, 0.3, 0.13));
  bool captured = false;
  int steps = 0, captures = 0;
  // Points of the part's axis (its bottom, its top, and the ends of its lines).
  const std::vector<Vector3d> axis_points = {Vector3d(0, 0, -0.04), Vector3d(0, 0, 0),
                                             Vector3d(0, 0, 0.03), Vector3d(0, 0, 0.07)};
  for (; steps < 50 && aux.state().mode != AuxState::Mode::Constrained; ++steps) {
    const Isometry3d next = aux.constrain(1, now, now, poses(s), &captured);
    captures += captured;
    for (const Vector3d& p : axis_points)
      EXPECT_LE((next * p - now * p).norm(), options.capture_distance + 1e-9)
          << "step " << steps << " point z " << p.z();
    now = next;
  }
  EXPECT_EQ(captures, 1);
  EXPECT_GT(steps, 1);  // it took more than one step
  ASSERT_EQ(aux.state().mode, AuxState::Mode::Constrained);
  // Now coaxial and upright.
  EXPECT_LT(off_axis(now * Vector3d(0, 0, 0)), 1e-9);
  EXPECT_LT(off_axis(now * Vector3d(0, 0, 0.03)), 1e-9);
}

// Brings the shaft onto the hole's axis at height z; returns its pose.
Isometry3d constrained_at(AuxLineConstraint& aux, const Scene& s, double z) {
  Isometry3d now = make_pose(Vector3d(0.001, 0.3, z));
  for (int i = 0; i < 20 && aux.state().mode != AuxState::Mode::Constrained; ++i)
    now = aux.constrain(1, now, now, poses(s), nullptr);
  EXPECT_EQ(aux.state().mode, AuxState::Mode::Constrained);
  return now;
}

TEST(AuxLineConstraint, WhileConstrainedOnlyTheAlongAxisMotionRemains) {
  const Scene s = hole_scene();
  AuxLineConstraint aux(s, AuxLineOptions{});
  const Isometry3d now = constrained_at(aux, s, 0.13);
  EXPECT_LT(off_axis(now.translation()), 1e-12);
  // The goal 5 mm sideways and 10 mm down: only the 10 mm down remains.
  Isometry3d goal = now;
  goal.translation() += Vector3d(0.005, 0, -0.010);
  const Isometry3d out = aux.constrain(1, now, goal, poses(s), nullptr);
  EXPECT_EQ(aux.state().mode, AuxState::Mode::Constrained);
  EXPECT_LT((out.translation() - (now.translation() + Vector3d(0, 0, -0.010))).norm(), 1e-12);
  EXPECT_LT((out.linear() - now.linear()).norm(), 1e-12);
  // Sideways along y too.
  goal = out;
  goal.translation() += Vector3d(0, -0.005, 0.002);
  const Isometry3d out2 = aux.constrain(1, out, goal, poses(s), nullptr);
  EXPECT_LT((out2.translation() - (out.translation() + Vector3d(0, 0, 0.002))).norm(), 1e-12);
  // Pulling 20 mm across releases: free, the goal as given.
  goal = out2;
  goal.translation() += Vector3d(0.020, 0, 0);
  const Isometry3d out3 = aux.constrain(1, out2, goal, poses(s), nullptr);
  EXPECT_EQ(aux.state().mode, AuxState::Mode::Free);
  EXPECT_EQ(aux.state().hole_object, -1);
  EXPECT_EQ(out3.matrix(), goal.matrix());
}

TEST(AuxLineConstraint, NothingHeldOrAHoleHeldIsFree) {
  const Scene s = hole_scene();
  AuxLineConstraint aux(s, AuxLineOptions{});
  constrained_at(aux, s, 0.13);
  const Isometry3d X = make_pose(Vector3d(0.001, 0.3, 0.13));
  EXPECT_EQ(aux.constrain(-1, X, X, poses(s), nullptr).matrix(), X.matrix());
  EXPECT_EQ(aux.state().mode, AuxState::Mode::Free);
}

// ---------------------------------------------------------------- end to end

struct InsertionResult {
  Isometry3d X_WO;  // the cylinder's final pose
  int captures = 0;
  int contact = 0;
  Program program;  // what was taught
};

InsertionResult insert(const std::string& aux_lines) {
  Json shaft = test::cylinder_json("shaft", 14, 30, {150, 250, 0}, true);
  shaft["aux_lines"] = aux_lines;
  const Json objects = {
      shaft, test::block_with_hole_json("block", {80, 80, 120}, 14.5, 100, {0, 300, 0}, false)};
  Scene scene = parse_scene(test::scene_json_pointing_down_at(Vector3d(0.15, 0.25, 0.12), objects),
                            "aux-scene.json");
  RobotModel robot = load_scene_robot(scene);
  TeachSession session(std::move(robot), std::move(scene), TeachOptions{});
  TraceBuilder trace(session.robot(), session.state().q);
  // Grasp 10 mm below the cylinder's top (the TCP is at the fingertips).
  trace.hold(0.05, 1.0)
      .move_to(Vector3d(0.15, 0.25, 0.020), kDown, 0, 1.0, 1.0)
      .key(true, 1.0)
      .hold(1.2, 1.0)
      // Lift above the block (the cylinder's bottom at 180 mm).
      .move_to(Vector3d(0.15, 0.25, 0.200), kDown, 0, 1.0, 1.0)
      // The cylinder's axis 1.5 mm beside the hole's.
      .move_to(Vector3d(0.0015, 0.30, 0.200), kDown, 0, 1.5, 1.0)
      .hold(0.2, 1.0)
      // Lower it: its bottom 17 mm into the hole, the fingertips above the block.
      .move_to(Vector3d(0.0015, 0.30, 0.123), kDown, 0, 1.5, 1.0)
      .hold(0.2, 1.0)
      .key(false, 1.0)
      .hold(1.0, 1.0)
      .move_to(Vector3d(0.0015, 0.30, 0.22), kDown, 0, 1.0, 1.0)
      .hold(0.1, 0.0);
  for (const auto& sample : trace.samples())
    session.step(sample);
  EXPECT_EQ(session.counters().grasps, 1);
  EXPECT_EQ(session.state().gripper.held, -1);
  return {session.object_pose(0), session.counters().aux_captures, session.counters().contact,
          session.program()};
}

// The farthest the TCP comes from the hole's axis [m] over every replayed
// step (sim/motion.hpp, as verification replays it) of the program's straight
// motions, and how far down they take it [m]. The grasp is centred, so the
// TCP is on the cylinder's axis.
struct StraightPath {
  int motions = 0;
  double max_off_axis = 0;
  double top = -1, bottom = 1;
};

StraightPath straight_path(const Program& p, const RobotModel& robot) {
  StraightPath out;
  for (size_t i = 1; i < p.waypoints.size(); ++i) {
    const Waypoint& w = p.waypoints[i];
    if (w.motion != Motion::Straight)
      continue;
    ++out.motions;
    const auto failure = for_each_motion_step(
        robot, p.waypoints[i - 1].q, w.q, w.motion, MotionOptions{}, [&](const Joints& q, double) {
          const Vector3d tcp = tool_pose(robot, q).translation();
          out.max_off_axis = std::max(out.max_off_axis, off_axis(tcp));
          out.top = std::max(out.top, tcp.z());
          out.bottom = std::min(out.bottom, tcp.z());
          return true;
        });
    EXPECT_FALSE(failure.has_value()) << "waypoint " << i;
  }
  return out;
}

/// A path's figures for its own check.
constexpr double kAxisPathTolerance = 0.05e-3;  // the brief's 0.05 mm [m]

TEST(AuxLinesInSession, TheInsertionAlongTheAxisIsTaughtAsAStraightMotion) {
  const InsertionResult r = insert("auto");
  const RobotModel robot = load_robot_model("rv-m1");
  const Program& p = r.program;
  // The release happens at the bottom of a straight motion (GO records its
  // own waypoint at the same configuration, arrived at by no motion)...
  ASSERT_EQ(p.events.size(), 2u);
  const int release = p.events[1].waypoint;
  int last_straight = -1;
  for (int i = 0; i <= release; ++i)
    if (p.waypoints[i].motion == Motion::Straight)
      last_straight = i;
  ASSERT_GT(last_straight, 0);
  EXPECT_EQ(p.waypoints[last_straight].q, p.waypoints[release].q);
  // ...and the straight motions run from above the block (its top at 120 mm,
  // the cylinder's bottom 20 mm below the TCP) down to the release, on the axis.
  const StraightPath taught = straight_path(p, robot);
  EXPECT_GT(taught.motions, 10);
  EXPECT_GT(taught.top, 0.140 + 0.005);
  EXPECT_NEAR(taught.bottom, p.waypoints[release].pose.p_WT.z(), 1e-6);
  EXPECT_LT(taught.max_off_axis, kAxisPathTolerance);
  // Nothing before the capture or after the release is straight.
  EXPECT_EQ(p.waypoints[1].motion, Motion::Joint);
  for (size_t i = release; i < p.waypoints.size(); ++i)
    EXPECT_EQ(p.waypoints[i].motion, Motion::Joint) << "waypoint " << i;

  // Refinement keeps the descent straight, on the axis, in fewer points.
  const RefineResult refined = refine_program(p, RefineOptions{});
  const StraightPath reduced = straight_path(refined.program, robot);
  EXPECT_GE(reduced.motions, 1);
  EXPECT_LT(reduced.motions, taught.motions);
  EXPECT_NEAR(reduced.top, taught.top, 1e-6);
  EXPECT_NEAR(reduced.bottom, taught.bottom, 1e-6);
  EXPECT_LT(reduced.max_off_axis, kAxisPathTolerance);

  // The export moves it with MS (straight), the rest with MO.
  const ExportResult exported = export_program(refined.program, robot);
  ASSERT_TRUE(exported.ok()) << exported.failure;
  EXPECT_NE(exported.text.find("\nMS "), std::string::npos) << exported.text;
  EXPECT_NE(exported.text.find("\nMO "), std::string::npos);
}

TEST(AuxLinesInSession, WithoutAuxLinesNothingIsStraight) {
  const InsertionResult r = insert("none");
  for (const Waypoint& w : r.program.waypoints)
    EXPECT_EQ(w.motion, Motion::Joint);
}

TEST(AuxLinesInSession, ACylinderGoesIntoTheHoleWithAuxLines) {
  const InsertionResult r = insert("auto");
  EXPECT_GE(r.captures, 1);
  EXPECT_NEAR(r.X_WO.translation().z(), 0.020, 1e-5);  // at the hole's bottom
  EXPECT_LT(off_axis(r.X_WO.translation()), 1e-5);     // coaxial within 0.01 mm
  EXPECT_LT(off_axis(r.X_WO * Vector3d(0, 0, 0.03)), 1e-5);
}

TEST(AuxLinesInSession, WithoutAuxLinesTheCylinderDoesNotGetIn) {
  const InsertionResult r = insert("none");
  EXPECT_EQ(r.captures, 0);
  EXPECT_GT(r.contact, 0);                            // stopped by the block's top
  EXPECT_GE(r.X_WO.translation().z(), 0.120 - 1e-4);  // resting on it, not in the hole
}

}  // namespace
}  // namespace vdt

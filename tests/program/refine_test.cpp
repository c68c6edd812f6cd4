#include "vdt/program/refine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "test_programs.hpp"
#include "vdt/core/error.hpp"

namespace vdt {
namespace {

using test::joints_deg;
using test::make_waypoint;
using test::pick_and_place;

class Refine : public ::testing::Test {
 protected:
  RobotModel model = load_robot_model("rv-m1");

  // The pick-and-place program with every move sampled densely (joint
  // interpolation, `steps` samples per move, a little seeded noise), 1 ms apart.
  Program dense(int steps = 60, double noise_deg = 0.01) {
    const Program sparse = pick_and_place(model);
    Program p = sparse;
    p.waypoints.clear();
    p.events.clear();
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, deg_to_rad(noise_deg));
    size_t k = 0;
    for (size_t i = 0; i < sparse.waypoints.size(); ++i) {
      const Waypoint& b = sparse.waypoints[i];
      if (i > 0) {
        const Waypoint& a = sparse.waypoints[i - 1];
        for (int s = 1; s < steps; ++s) {
          const double u = static_cast<double>(s) / steps;
          Joints q;
          for (int j = 0; j < kNumJoints; ++j)
            q[j] = a.q[j] + u * (b.q[j] - a.q[j]) + noise(rng);
          p.waypoints.push_back(make_waypoint(model, p.waypoints.back().t + 0.001, q,
                                              m_to_mm(b.opening), b.held, b.motion));
        }
      }
      Waypoint w = b;
      w.t = p.waypoints.empty() ? 0 : p.waypoints.back().t + 0.001;
      p.waypoints.push_back(w);
      for (; k < sparse.events.size() && sparse.events[k].waypoint == static_cast<int>(i); ++k) {
        GripperEvent e = sparse.events[k];
        e.waypoint = static_cast<int>(p.waypoints.size()) - 1;
        e.t = w.t;
        p.events.push_back(e);
      }
    }
    return p;
  }

  static Quaterniond rotation(const Waypoint& w) {
    return Quaterniond(tool_rotation(w.q[0], w.pose.pitch, w.pose.roll));
  }

  // Every removed point measured against the final polyline (its kept
  // neighbours, found by time), independently of the implementation.
  void expect_within_tolerance(const Program& before, const RefineResult& r,
                               const RefineOptions& o) {
    std::map<double, int> kept;  // t -> index in the refined program
    for (size_t i = 0; i < r.program.waypoints.size(); ++i)
      kept[r.program.waypoints[i].t] = static_cast<int>(i);
    double worst_pos = 0, worst_ang = 0;
    for (const Waypoint& w : before.waypoints) {
      if (kept.count(w.t))
        continue;
      const auto next = kept.upper_bound(w.t);
      ASSERT_NE(next, kept.end());
      ASSERT_NE(next, kept.begin());
      const Waypoint& b = r.program.waypoints[next->second];
      const Waypoint& a = r.program.waypoints[std::prev(next)->second];
      const Vector3d d = b.pose.p_WT - a.pose.p_WT;
      const double u =
          d.squaredNorm() > 1e-24
              ? std::clamp((w.pose.p_WT - a.pose.p_WT).dot(d) / d.squaredNorm(), 0.0, 1.0)
              : 0.5;
      const double pos = (w.pose.p_WT - (a.pose.p_WT + u * d)).norm();
      const double ang = rotation(w).angularDistance(rotation(a).slerp(u, rotation(b)));
      worst_pos = std::max(worst_pos, pos);
      if (d.squaredNorm() > 1e-24)
        worst_ang = std::max(worst_ang, ang);
    }
    EXPECT_LE(worst_pos, o.tolerance_m + 1e-12);
    EXPECT_LE(worst_ang, o.tolerance_rad + 1e-9);
    EXPECT_LE(r.max_deviation_m, o.tolerance_m + 1e-12);
    EXPECT_LE(r.max_deviation_rad, o.tolerance_rad + 1e-9);
    EXPECT_NEAR(r.max_deviation_m, worst_pos, 1e-9);
  }
};

TEST_F(Refine, StraightLineCollapsesToTwoPoints) {
  Program p = pick_and_place(model);
  p.waypoints.clear();
  p.events.clear();
  // A radial line at constant pitch: J1 and the orientation stay fixed.
  Joints q{};
  for (int i = 0; i <= 200; ++i) {
    Pose5 target;
    target.p_WT = Vector3d(0, 0.25 + 0.15 * i / 200.0, 0.15);
    target.pitch = deg_to_rad(-90);
    const IkResult ik = solve_ik(model, target, q);
    ASSERT_TRUE(ik.ok()) << ik.message(model);
    q = ik.q;
    p.waypoints.push_back(make_waypoint(model, 0.01 * i, q, 30, "", Motion::Joint));
  }
  const RefineResult r = refine_program(p);
  EXPECT_EQ(r.points_before, 201);
  EXPECT_EQ(r.points_after, 2);
  EXPECT_LT(r.max_deviation_m, 1e-9);
  EXPECT_LT(r.max_deviation_rad, 1e-6);
}

TEST_F(Refine, KeepsEventsAndStateChanges) {
  const Program p = dense();
  const RefineResult r = refine_program(p);
  EXPECT_LT(r.points_after, r.points_before / 5);
  ASSERT_EQ(r.program.events.size(), p.events.size());
  for (size_t k = 0; k < p.events.size(); ++k) {
    const GripperEvent &e0 = p.events[k], &e1 = r.program.events[k];
    EXPECT_EQ(e1.action, e0.action);
    EXPECT_EQ(e1.object, e0.object);
    ASSERT_GE(e1.waypoint, 0);
    ASSERT_LT(e1.waypoint, r.points_after);
    // The event's waypoint is the same one.
    EXPECT_EQ(r.program.waypoints[e1.waypoint].t, p.waypoints[e0.waypoint].t);
  }
  // First and last kept; each change of held / opening / motion kept on both sides.
  EXPECT_EQ(r.program.waypoints.front().t, p.waypoints.front().t);
  EXPECT_EQ(r.program.waypoints.back().t, p.waypoints.back().t);
  std::map<double, int> kept;
  for (const Waypoint& w : r.program.waypoints)
    kept[w.t] = 1;
  for (size_t i = 1; i < p.waypoints.size(); ++i) {
    const Waypoint &a = p.waypoints[i - 1], &b = p.waypoints[i];
    if (a.held != b.held || a.opening != b.opening || a.motion != b.motion) {
      EXPECT_TRUE(kept.count(a.t)) << i - 1;
      EXPECT_TRUE(kept.count(b.t)) << i;
    }
  }
  EXPECT_EQ(r.program.robot_hash, p.robot_hash);
  EXPECT_EQ(r.program.scene, p.scene);
}

TEST_F(Refine, RemovedPointsLieWithinTolerance) {
  const Program p = dense(80, 0.05);
  for (const RefineOptions o : {RefineOptions{}, RefineOptions{0.0002, deg_to_rad(0.2)},
                                RefineOptions{0.005, deg_to_rad(5)}}) {
    const RefineResult r = refine_program(p, o);
    expect_within_tolerance(p, r, o);
  }
}

TEST_F(Refine, RefusingCheckKeepsPoints) {
  const Program p = dense();
  const RefineResult all = refine_program(p, {}, [](const Program&, int, int) { return false; });
  EXPECT_EQ(all.points_after, all.points_before);
  EXPECT_EQ(all.max_deviation_m, 0);
  // Refusing shortcuts over more than 4 steps keeps at least a point in 4.
  int calls = 0;
  const RefineResult some = refine_program(p, {}, [&](const Program& prog, int from, int to) {
    ++calls;
    EXPECT_EQ(&prog, &p);
    EXPECT_LT(from, to);
    return to - from <= 4;
  });
  EXPECT_GT(calls, 0);
  EXPECT_GE(some.points_after, some.points_before / 4);
  EXPECT_LT(some.points_after, some.points_before);
  expect_within_tolerance(p, some, {});
}

TEST_F(Refine, IsIdempotent) {
  const Program p = dense(80, 0.05);
  const ShortcutCheck check = joint_range_check(model);
  const RefineResult once = refine_program(p, {}, check);
  const RefineResult twice = refine_program(once.program, {}, check);
  ASSERT_EQ(twice.points_after, once.points_after);
  for (int i = 0; i < once.points_after; ++i)
    EXPECT_EQ(twice.program.waypoints[i].t, once.program.waypoints[i].t);
  ASSERT_EQ(twice.program.events.size(), once.program.events.size());
  for (size_t k = 0; k < once.program.events.size(); ++k)
    EXPECT_EQ(twice.program.events[k].waypoint, once.program.events[k].waypoint);
}

TEST_F(Refine, JointRangeCheck) {
  Program p = dense(10, 0);
  const ShortcutCheck check = joint_range_check(model);
  EXPECT_TRUE(check(p, 0, 5));
  p.waypoints[5].q[2] = deg_to_rad(10);  // J3 above its range [-110, 0]
  EXPECT_FALSE(check(p, 0, 5));
  EXPECT_FALSE(check(p, 5, 9));
  EXPECT_TRUE(check(p, 6, 9));
}

TEST_F(Refine, TinyAndEmptyPrograms) {
  Program p = pick_and_place(model);
  p.events.clear();
  p.waypoints.resize(1);
  EXPECT_EQ(refine_program(p).points_after, 1);
  p.waypoints.clear();
  EXPECT_EQ(refine_program(p).points_after, 0);
  EXPECT_THROW(refine_program(p, {-1.0, 0.1}), InputError);
}

}  // namespace
}  // namespace vdt

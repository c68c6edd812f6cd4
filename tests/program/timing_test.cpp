// The clock of a program's moves (timing.hpp): the speed levels, the ramped
// time and profile of a move, a program's duration.

#include "vdt/program/timing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "vdt/core/units.hpp"

namespace vdt {
namespace {

TEST(UnitSpeeds, FractionsOfTheTopSpeeds) {
  EXPECT_DOUBLE_EQ(unit_speed_fraction(9), 1.0);
  EXPECT_DOUBLE_EQ(unit_speed_fraction(0), 0.1);
  const Joints a{}, b{0, 0, 0, 0, 0};
  // 0.5 m at 500 mm/s, and the ramp to and from it.
  EXPECT_DOUBLE_EQ(unit_straight_move_time(a, b, 0.5, 4), 1.0 + kUnitRampTime);
}

// A move too short to reach the top speed is a triangle: half its time
// accelerating at top speed / kUnitRampTime, half braking; at the distance
// covered while ramping up and down the two rules meet.
TEST(UnitSpeeds, AShortMoveAcceleratesAndBrakesWithoutReachingTheTopSpeed) {
  const double v = 0.5;   // top speed [m/s]
  const double d = 0.01;  // [m]
  const double t = unit_ramped_time(d, v);
  EXPECT_NEAR(d, 2 * 0.5 * (v / kUnitRampTime) * (0.5 * t) * (0.5 * t), 1e-12);
  EXPECT_NEAR(unit_ramped_time(v * kUnitRampTime, v), 2 * kUnitRampTime, 1e-12);
  EXPECT_DOUBLE_EQ(unit_ramped_time(0, v), 0.0);
}

// The profile a move follows in its time: at rest at both ends, symmetric,
// at the top speed between the ramps of a long move, with its acceleration
// bounded by top speed / kUnitRampTime in a short one (property over
// durations from 1 ms to 3 s, checked by second differences).
TEST(UnitSpeeds, TheMoveProfileCoversTheMoveInItsTimeWithBoundedAcceleration) {
  for (double duration : {0.001, 0.05, 0.2, 0.4, 0.41, 1.0, 3.0}) {
    EXPECT_DOUBLE_EQ(unit_move_fraction(0, duration), 0.0);
    EXPECT_DOUBLE_EQ(unit_move_fraction(duration, duration), 1.0);
    EXPECT_NEAR(unit_move_fraction(0.5 * duration, duration), 0.5, 1e-12) << duration;
    const double ramp = std::min(kUnitRampTime, 0.5 * duration);
    // A move of distance 1 in `duration`: its top speed is 1 / (duration - ramp).
    const double top = 1.0 / (duration - ramp);
    const double h = duration / 1000;
    double previous = 0;
    for (int k = 1; k < 1000; ++k) {
      const double s = unit_move_fraction(k * h, duration);
      EXPECT_GE(s, previous);
      const double second = unit_move_fraction((k + 1) * h, duration) - 2 * s + previous;
      EXPECT_LE(std::abs(second) / (h * h), top / ramp * (1 + 1e-6) + 1e-9) << duration;
      previous = s;
    }
  }
}

TEST(UnitSpeeds, ProgramDuration) {
  Program p;
  p.waypoints.resize(3);
  p.waypoints[1].q[0] = deg_to_rad(60);  // 0.5 s at SP 9
  p.waypoints[2] = p.waypoints[1];
  p.waypoints[2].motion = Motion::Straight;
  p.waypoints[2].pose.p_WT = Vector3d(0.25, 0, 0);  // 0.25 s at 1000 mm/s
  p.events = {{0, 1, GripperAction::Close, ""}};
  // Each move with its ramp (0.2 s), GC's 0.3 s and the TI.
  const double r = kUnitRampTime;
  EXPECT_NEAR(unit_program_duration(p, 9, 0.5), 0.5 + r + 0.25 + r + 0.3 + 0.5, 1e-12);
  EXPECT_NEAR(unit_program_duration(p, 4, 0), 1.0 + r + 0.5 + r + 0.3, 1e-12);
}

// GO takes the arm's own time: the RV-M1's 0.4 s (its description's) for a
// program that names no other arm, else the one its description gives.
TEST(UnitSpeeds, AnOpeningTakesTheArmsGoTime) {
  Program p;
  p.waypoints.resize(1);
  p.events = {{0, 0, GripperAction::Open, ""}};
  EXPECT_DOUBLE_EQ(program_open_time(p), 0.4);
  EXPECT_NEAR(unit_program_duration(p, 9, 0.5), 0.4 + 0.5, 1e-12);
  p.open_time = 1.5;
  EXPECT_NEAR(unit_program_duration(p, 9, 0.5), 1.5 + 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(unit_event_time(p.events[0], 0, program_open_time(p)), 1.5);
}

}  // namespace
}  // namespace vdt

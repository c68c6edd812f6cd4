#pragma once
/// The verification panel's animation: a taught program shown at a time that
/// plays, pauses, steps from waypoint to waypoint and jumps to a problem's
/// time. The picture comes from viz::program_state_at (joints interpolated
/// between waypoints, held parts riding with the gripper); the verdict comes
/// from verify_program. Time [s].

#include <vector>

#include "vdt/program/program.hpp"
#include "vdt/viz/program_state.hpp"
#include "vdt/world/scene.hpp"

namespace vdt::gui {

/// A program, its scene and robot, and a play head.
class ProgramReplay {
 public:
  /// Takes copies; `program` must have at least one waypoint (else InputError).
  ProgramReplay(Program program, Scene scene, RobotModel robot);

  double begin() const { return program_.waypoints.front().t; }
  double end() const { return program_.waypoints.back().t; }
  double time() const { return t_; }
  /// Moves the play head to t, clamped to [begin, end].
  void seek(double t);
  /// While playing, advances the play head by `dt` * speed [s] of program
  /// time; stops at the end.
  void advance(double dt);
  /// To the next / previous waypoint's time (pauses).
  void step_forward();
  void step_back();

  bool playing = false;
  double speed = 1.0;  ///< program seconds per frame second

  /// The state at the play head and the objects' poses then [m].
  const viz::ProgramInstant& instant() const { return instant_; }
  const std::vector<Isometry3d>& X_WO() const { return X_WO_; }
  const Program& program() const { return program_; }
  const Scene& scene() const { return scene_; }
  const RobotModel& robot() const { return robot_; }

 private:
  void update();

  Program program_;
  Scene scene_;
  RobotModel robot_;
  double t_ = 0;
  viz::ProgramInstant instant_;
  std::vector<Isometry3d> X_WO_;
};

}  // namespace vdt::gui

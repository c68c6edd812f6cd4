#pragma once
/// The emulator's arm: the drive unit's motions carried out on the one
/// simulation of the cell (vdt::sim), as verification replays a program:
/// motion between points in sim/motion.hpp's steps, each configuration
/// checked for collisions with the objects and the table; GC closes the
/// fingers until they touch and attaches what they grasp, the part then moves
/// with the hand; GO releases it, it settles, and the fingers open fully
/// (sim/gripper.hpp).

#include <functional>
#include <string>
#include <vector>

#include "vdt/core/units.hpp"
#include "vdt/movemaster/drive_unit.hpp"
#include "vdt/sim/cell.hpp"
#include "vdt/sim/checks.hpp"
#include "vdt/world/scene.hpp"

namespace vdt {

/// Options of SceneArm.
struct SceneArmOptions {
  MotionOptions motion;                                  ///< step limits, as verification's
  GripperOptions gripper;                                ///< the gripper's step sizes
  double penetration_tolerance = kPenetrationTolerance;  ///< overlaps deeper than this collide [m]
};

/// Moves the arm of `robot` through a copy of `scene`, one checked step at a time.
class SceneArm : public ArmDriver {
 public:
  /// `on_step(q, t)` is called after each step with the joints and the
  /// motion's time so far [s] (for pacing and display); may be empty.
  /// `robot` must outlive the arm.
  SceneArm(const RobotModel& robot, const Scene& scene, const SceneArmOptions& options = {},
           std::function<void(const Joints&, double)> on_step = {});
  ~SceneArm() override;
  SceneArm(const SceneArm&) = delete;
  SceneArm& operator=(const SceneArm&) = delete;

  std::string move(const UnitMove& move) override;
  void grip(bool close, double duration, bool first) override;
  void dwell(double seconds) override;
  void note(int file_line, const std::string& text) override;

  /// Joints of the arm now [rad].
  const Joints& joints() const { return cell_.q; }
  /// Whether the hand is closed.
  bool closed() const { return closed_; }
  /// The scene object the hand holds, or -1.
  int held() const { return cell_.gripper.held; }
  /// The simulated cell (robot, gripper and objects at their present poses).
  const Cell& cell() const { return cell_; }
  /// Moves carried out so far.
  long moves() const { return moves_; }
  /// Simulated time so far [s].
  double time() const { return t_; }
  /// Notes received (output port changes), in order.
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  // The first collision of the posed cell, as "link collides with object", or empty.
  std::string first_collision() const;
  // Moves from a to b (joint or straight) in sim's steps; why it stopped, or empty.
  std::string step_to(const Joints& a, const Joints& b, Motion motion, double t0, double duration);

  const RobotModel& robot_;
  Scene scene_;  // the cell's scene (declared before cell_)
  SceneArmOptions options_;
  std::function<void(const Joints&, double)> on_step_;
  Cell cell_;
  bool closed_ = false;
  double t_ = 0;
  long moves_ = 0;
  std::vector<std::string> notes_;
};

}  // namespace vdt

#pragma once
/// The emulator's arm: the drive unit's motions carried out on the simulated
/// RV-M1 in a scene, checked for collisions with the objects and the table.
/// This is the one place the emulator moves the arm; it is written over the
/// kinematics and the world's collision queries until the shared motion layer
/// (issue 11's vdt::sim) exists, and is the one place to switch to it.
/// Grasping is not modelled: the fingers stay open and parts do not move.

#include <functional>
#include <memory>
#include <string>

#include "vdt/core/units.hpp"
#include "vdt/program/drive_unit.hpp"
#include "vdt/world/collision.hpp"
#include "vdt/world/scene.hpp"

namespace vdt {

/// Options of SceneArm.
struct SceneArmOptions {
  double max_joint_step = deg_to_rad(0.5);  ///< largest joint change between checks [rad]
  double penetration_tolerance = 1e-5;      ///< overlaps deeper than this collide [m]
};

/// Moves the arm of `robot` through `scene`, one checked step at a time.
class SceneArm : public ArmDriver {
 public:
  /// `on_step(q, t)` is called after each step with the joints and the
  /// motion's time so far [s] (for pacing and display); may be empty.
  SceneArm(const RobotModel& robot, const Scene& scene, const SceneArmOptions& options = {},
           std::function<void(const Joints&, double)> on_step = {});
  ~SceneArm() override;

  std::string move(const UnitMove& move) override;
  void grip(bool close, double duration, bool first) override;
  void dwell(double seconds) override;
  void note(int file_line, const std::string& text) override;

  /// Joints of the arm now [rad].
  const Joints& joints() const { return q_; }
  /// Whether the hand is closed.
  bool closed() const { return closed_; }
  /// Moves carried out so far.
  long moves() const { return moves_; }
  /// Simulated time so far [s].
  double time() const { return t_; }
  /// Notes received (output port changes), in order.
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  // The first collision at q, as "link with object", or empty.
  std::string collision_at(const Joints& q);
  std::string step_to(const Joints& a, const Joints& b, double t0, double duration);

  const RobotModel& robot_;
  SceneArmOptions options_;
  std::function<void(const Joints&, double)> on_step_;
  std::unique_ptr<CollisionWorld> world_;
  std::unique_ptr<RobotCollisionRules> rules_;
  RobotFrames frames_;
  Joints q_{};
  bool closed_ = false;
  double t_ = 0;
  long moves_ = 0;
  std::vector<std::string> notes_;
};

}  // namespace vdt

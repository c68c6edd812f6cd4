#pragma once
/// Any arm's URDF description (robot/arm.hpp) as the RobotModel that the
/// simulation, the collision world, the pictures and physics use, the RV-M1's
/// nine components being one such model: each link a component, its parent
/// joint its joint (the chain's Q1..QN revolute or prismatic, two prismatic
/// finger joints as the gripper), its <collision> shapes its geometry.
///
/// The tool frame T follows the RV-M1's convention, which the gripper and
/// the grasp zone are written in (sim/gripper.hpp): x is the approach, y the
/// line the fingers close along. For a URDF arm T is the tool link's frame
/// turned so that x is the tool link's z (REP 199's tool0: z out of the
/// flange) and y its y, moved along the approach to the fingertips
/// (kArmFingerLength beyond the finger joints' origins, or beyond the tool
/// link for the default gripper). An arm without two prismatic fingers gets
/// the default parallel gripper there: two fingers like the RV-M1's.

#include <memory>

#include "vdt/robot/arm.hpp"
#include "vdt/robot/robot_model.hpp"
#include "vdt/robot/urdf_reader.hpp"

namespace vdt {

/// Length of a finger along the approach, from its joint to its tip [m]: the
/// RV-M1's 45 mm (data/robots/rv-m1.json), used for the default gripper's
/// fingers and to place T at modelled fingers' tips.
inline constexpr double kArmFingerLength = 0.045;
/// The default gripper's finger section: 8 mm along the closing line, 20 mm
/// across it (the RV-M1's fingers).
inline constexpr double kArmFingerThickness = 0.008;
inline constexpr double kArmFingerWidth = 0.020;

/// Rotation from the tool link's frame to T's orientation (x = the link's z,
/// y = the link's y).
Matrix3d R_tool_link_T();

/// The model of `arm`. A URDF gripper that is not two prismatic finger joints
/// (one may mimic the other) is kept fixed at its zero and the default
/// gripper is added at the tool link instead.
RobotModel robot_model_from_arm(std::shared_ptr<const ArmDescription> arm);

/// Loads the URDF at `path` (robot/urdf_reader.hpp) as a model.
RobotModel load_arm_model(const std::string& path, const UrdfOptions& options = {});

/// Pose of the tool link in W for T at X_WT on `model` (built by robot_model_from_arm).
Isometry3d tool_link_pose(const RobotModel& model, const Isometry3d& X_WT);

}  // namespace vdt

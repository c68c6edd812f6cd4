#pragma once
/// Which of a robot's components are checked against each other for
/// self-collision, as an SRDF's disable_collisions leaves the rest out: the
/// RV-M1 has none (its joint ranges keep its links apart); an arm built from
/// its URDF (RobotModel::arm) has every pair of components with shapes except
/// those that cannot or may touch. The collision rule that checks them is
/// RobotCollisionRules (world/collision.hpp).

#include <vector>

#include "vdt/robot/robot_model.hpp"

namespace vdt {

class CollisionWorld;

/// A pair of robot components checked for self-collision: `distal` lies
/// further down the tree (the larger component index), so that a report
/// reads "distal penetrates proximal".
struct SelfCollisionPair {
  int distal = 0;
  int proximal = 0;
};

/// The component pairs of `robot` checked for self-collision, in component
/// order (by distal, then proximal). Empty unless `robot.arm` is set. Left
/// out: a component without shapes; two components on the same rigid group
/// (joined by fixed joints only, so they never move apart) or on groups joined
/// by one movable joint (MoveIt's "Adjacent", fixed joints merged); two
/// fingers; a finger and the tool link's group; the link pairs the
/// description allows (ArmDescription::allowed_contacts, matched by name);
/// and the pairs that overlap or touch at the arm's home joints with the
/// fingers open (MoveIt's "Default": meshes drawn overlapping
/// at a joint, or a home folded as the Panda's). `world` is a world of
/// `robot`; its poses are not used.
std::vector<SelfCollisionPair> self_collision_pairs(const RobotModel& robot,
                                                    const CollisionWorld& world);

}  // namespace vdt

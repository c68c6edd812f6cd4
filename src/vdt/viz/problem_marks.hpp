#pragma once
/// Problems made visible: the parts that penetrate each other at a state of
/// the cell (both outlined through StaticState::contacts) and a mark at the
/// contact region, in a colour set apart from every bundled object colour.

#include <string>
#include <vector>

#include "vdt/render/camera.hpp"
#include "vdt/render/draw_list.hpp"
#include "vdt/render/renderer.hpp"
#include "vdt/sim/checks.hpp"
#include "vdt/world/collision.hpp"
#include "vdt/world/scene.hpp"

namespace vdt::viz {

/// The contact region mark: hot pink, far from the bundled object colours,
/// the robot's orange and the table's grey (checked by a test).
inline constexpr render::Rgba kContactMarkColor{1.0f, 0.08f, 0.58f, 1.0f};
/// Radius and width of the mark's ring on the picture [pixels].
inline constexpr int kContactMarkRadiusPx = 14;
inline constexpr int kContactMarkWidthPx = 4;

/// Two parts penetrating each other.
struct ContactMark {
  ContactPair pair;                 ///< CollisionWorld bodies (b may be the table)
  std::string part_a, part_b;       ///< their names
  double depth = 0;                 ///< deepest overlap [m]
  Vector3d p_W = Vector3d::Zero();  ///< centre of the region where their boxes overlap [m]
};

/// The pairs penetrating deeper than `tolerance` [m] with the robot at joints
/// q and fingers `finger_travel` [m], the objects at X_WO (one per object)
/// and object `held` (-1 none) riding with the gripper, posed as a sim::Cell
/// and checked by verification's rules.
std::vector<ContactMark> penetrations_at(const RobotModel& robot, const Scene& scene,
                                         const Joints& q,
                                         const std::array<double, 2>& finger_travel,
                                         const std::vector<Isometry3d>& X_WO, int held,
                                         double tolerance = kPenetrationTolerance);

/// The same in a world already posed (a replay's cell): `rules` over `world`.
std::vector<ContactMark> penetrations_in(const CollisionWorld& world,
                                         const RobotCollisionRules& rules, int held,
                                         double tolerance = kPenetrationTolerance);

/// Draws the mark's ring around p_W's projection into `image` (seen by
/// `camera`), over whatever hides it; nothing when p_W is behind the camera.
void mark_contact(render::Image& image, const render::Camera& camera, const Vector3d& p_W,
                  render::Rgba color = kContactMarkColor);

/// The distance between two colours in RGB, [0, sqrt(3)].
double colour_distance(const render::Rgba& a, const render::Rgba& b);

}  // namespace vdt::viz

#pragma once
/// Collision and distance queries between the robot's components, the scene's
/// objects and the table (the plane z = 0), on FCL. Each body is a set of
/// convex shapes or a triangle mesh; a broad phase over the objects' boxes
/// (FCL's dynamic AABB tree, built once per world, asked for the objects near
/// the arm's box, then per component), a world-axis-aligned box per body and
/// shape and each shape pair's oriented boxes cull pairs before FCL's narrow
/// phase. Bodies are posed by the caller; queries are const, allocate nothing.

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vdt/robot/kinematics.hpp"
#include "vdt/world/scene.hpp"
#include "vdt/world/self_collision.hpp"

namespace fcl {
template <typename S>
class CollisionGeometry;
}

namespace vdt {

using Eigen::AlignedBox3d;

/// Largest overlap [m] of two bodies that still only touch (a part resting
/// on a face): 0.0001 mm. Deeper is a collision.
inline constexpr double kTouchingDepth = 1e-7;

/// Index meaning "the table" where a body index is expected.
inline constexpr int kTable = -1;

/// A shape of a body: a convex primitive, or a triangle mesh (exact
/// triangles in a bounding-volume hierarchy; a closed surface bounding a
/// solid, so a body wholly inside a mesh collides with it).
struct CollisionShape {
  std::shared_ptr<fcl::CollisionGeometry<double>> geometry;
  Isometry3d X_BG = Isometry3d::Identity();  ///< pose in the body frame
  Vector3d center_G = Vector3d::Zero();      ///< centre of its local bounding box, in G [m]
  Vector3d half_G = Vector3d::Zero();        ///< half extents of its local bounding box [m]
  std::vector<Vector3d> vertices_G;          ///< convex pieces: their vertices (for the table)
  std::shared_ptr<const TriangleMesh> mesh;  ///< Kind::Mesh: its triangles (G = O)
  bool convex_mesh = false;  ///< Kind::Mesh: its solid is convex (depths as a convex shape's)
  enum class Kind { Box, Cylinder, Convex, Sphere, Mesh } kind = Kind::Box;
};

/// Shapes of a scene object in its frame O (a block with a hole becomes
/// wedge prisms around a polygon circumscribing the hole, plus a floor; a
/// compound one shape per part; a mesh its triangles).
std::vector<CollisionShape> object_shapes(const SceneObject& object);

/// A robot component's mesh (Geometry::Shape::Mesh, in metres as URDF gives
/// it), read once per file and scale and shared. Throws InputError naming the
/// file and the link when it cannot be used.
std::shared_ptr<const TriangleMesh> component_mesh(const Component& component, const Geometry& g);
/// Shapes of a robot component in its frame L.
std::vector<CollisionShape> component_shapes(const Component& component);

/// The immutable half of a collision world (as Pinocchio's Model): each
/// body's name and convex shapes. Shared by every CollisionWorld built from it.
struct CollisionModel {
  /// A body's fixed description.
  struct BodyModel {
    std::string name;                    ///< "hand", "object2", ...
    std::vector<CollisionShape> shapes;  ///< in the body frame B
  };
  /// Bodies 0 .. robot.components.size()-1 are the robot's components, then
  /// one body per object, in the scene's order.
  CollisionModel(const RobotModel& robot, const std::vector<SceneObject>& objects);
  std::vector<BodyModel> bodies;
  int num_robot = 0;
};

namespace internal {

/// The objects' world boxes in FCL's broad phase (a DynamicAABBTreeCollisionManager,
/// built once per world), so that a query visits only the objects near a box
/// instead of all of them. An object that moved since it was last put in the
/// tree is "loose": every query returns it, and the caller tests its present
/// box; the loose ones are put back into the tree when there are more than a
/// few (so that a held part, moved at every step, costs no tree update).
/// Copying builds a new tree over the same boxes.
class ObjectIndex {
 public:
  ObjectIndex();
  ~ObjectIndex();
  ObjectIndex(const ObjectIndex& other);
  ObjectIndex& operator=(const ObjectIndex& other);
  ObjectIndex(ObjectIndex&&) noexcept;
  ObjectIndex& operator=(ObjectIndex&&) noexcept;

  /// Builds the tree over the objects' world boxes, in object order.
  void build(const std::vector<AlignedBox3d>& boxes);
  /// Object `object`'s world box is now `box`. With `refile` the loose
  /// objects are put back into the tree when there are too many (this may
  /// allocate); without, it allocates nothing.
  void moved(int object, const AlignedBox3d& box, bool refile = true);
  /// Appends to `out` every object (index) whose box in the tree comes within
  /// `margin` [m] of `box` (a superset: the caller tests the boxes exactly),
  /// and every loose object; in no particular order, each once.
  void query(const AlignedBox3d& box, double margin, std::vector<int>& out) const;

 private:
  struct Impl;
  void refile();
  std::unique_ptr<Impl> impl_;
};

}  // namespace internal

/// The robot and the objects as collision bodies: a shared CollisionModel and
/// this world's poses and bounding boxes (the Data half). Copying a world
/// copies only the poses, so probing a change is a copy, not a pose-and-restore.
class CollisionWorld {
 public:
  /// Bodies 0 .. robot.components.size()-1 are the robot's components, then
  /// one body per object, in the scene's order; objects at their scene poses.
  CollisionWorld(const RobotModel& robot, const std::vector<SceneObject>& objects);
  /// A world over an existing model, every object at `objects`' poses.
  CollisionWorld(std::shared_ptr<const CollisionModel> model,
                 const std::vector<SceneObject>& objects);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = default;
  CollisionWorld& operator=(const CollisionWorld&) = default;
  CollisionWorld(CollisionWorld&&) = default;
  CollisionWorld& operator=(CollisionWorld&&) = default;

  /// The shared shapes.
  const std::shared_ptr<const CollisionModel>& model() const { return model_; }
  /// Copies every body's pose and box from `other` (same model), allocating nothing.
  void copy_poses_from(const CollisionWorld& other);

  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  int num_robot_bodies() const { return num_robot_; }
  int object_body(int object) const { return num_robot_ + object; }
  /// Name of a body, for reports ("hand", "object2", "table").
  const std::string& name(int body) const;

  /// Poses a body (X_WB [m]) and updates its bounding boxes.
  void set_pose(int body, const Isometry3d& X_WB);
  /// Poses every robot component from forward kinematics.
  void set_robot(const RobotFrames& frames);
  const Isometry3d& pose(int body) const { return bodies_[body].X_WB; }
  /// World-axis-aligned bounding box of a body.
  const AlignedBox3d& aabb(int body) const { return bodies_[body].aabb; }
  /// Appends to `out` the object bodies whose boxes may come within `margin`
  /// [m] of `box` (a superset of those that do, from the broad phase; in no
  /// particular order). Allocates nothing once `out` has room for every object.
  void objects_near(const AlignedBox3d& box, double margin, std::vector<int>& out) const;

  /// Whether two bodies (or a body and kTable) overlap or touch.
  bool collide(int a, int b) const;
  /// Penetration depth [m] of two overlapping bodies, the deepest over their
  /// shape pairs (each pair's minimum translation distance; with a mesh, the
  /// depth of the deepest point of one inside the other), whether or not
  /// FCL's narrow phase gives the pair a contact point; 0 when apart or
  /// touching. At most kTouchingDepth is touching.
  double penetration(int a, int b) const;
  /// Deepest contact of two overlapping bodies: its depth [m] (as
  /// penetration) and the unit normal in W along which to move `a` out of
  /// `b`. False when apart or touching.
  bool deepest_contact(int a, int b, Vector3d* push_a, double* depth) const;
  /// Distance [m] between two bodies, with the nearest points in W; 0 when they
  /// overlap. b may be kTable.
  double distance(int a, int b, Vector3d* p_a = nullptr, Vector3d* p_b = nullptr) const;
  /// Height [m] of a body's lowest point above the table (negative below it).
  double table_clearance(int body) const;

 private:
  struct Body {
    Isometry3d X_WB = Isometry3d::Identity();
    AlignedBox3d aabb;
    std::vector<AlignedBox3d> shape_aabbs;
  };
  const std::vector<CollisionShape>& shapes(int body) const { return model_->bodies[body].shapes; }
  /// Calls visit(i, X_WGa, j, X_WGb) for each pair of shapes i of body a and
  /// j of body b that the bounding boxes cannot tell apart, until it returns
  /// true; returns whether one did.
  template <class Visit>
  bool any_near_shape_pair(int a, int b, const Visit& visit) const;
  std::shared_ptr<const CollisionModel> model_;
  std::vector<Body> bodies_;
  int num_robot_ = 0;
  internal::ObjectIndex object_index_;  ///< the objects' boxes in FCL's broad phase
  std::string table_name_ = "table";
};

/// A pair of bodies in contact (b may be kTable).
struct ContactPair {
  int a = 0;
  int b = 0;
};

/// Rules for what the moving robot must not touch: its components (except the
/// ones fixed to the table) against the objects and the table, an arm's
/// components against each other (self_collision_pairs: none for the RV-M1,
/// whose joint ranges keep its links apart; for an arm from its URDF every
/// pair but the adjacent, allowed and home-overlapping ones), and a held
/// object against everything but the hand and fingers. A self pair is
/// reported as ContactPair{distal, proximal}, both robot bodies.
class RobotCollisionRules {
 public:
  RobotCollisionRules(const RobotModel& robot, const CollisionWorld& world);

  /// The first pair that penetrates, with `held` (object index or -1) moving
  /// with the hand. The world must be posed.
  std::optional<ContactPair> first_collision(const CollisionWorld& world, int held) const;
  /// Every penetrating pair (deeper than kTouchingDepth) and its depth [m].
  std::vector<std::pair<ContactPair, double>> all_collisions(const CollisionWorld& world,
                                                             int held) const;
  /// The deepest penetration of the moving set: the pair, the unit direction
  /// in W that moves the moving part out, and the depth [m]. False when free.
  bool deepest_penetration(const CollisionWorld& world, int held, ContactPair* pair, Vector3d* push,
                           double* depth) const;
  /// Smallest distance [m] between the moving set and the rest (and between
  /// the self pairs), with the pair; only pairs whose boxes lie within
  /// `horizon` [m] are measured.
  double min_distance(const CollisionWorld& world, int held, double horizon,
                      ContactPair* pair = nullptr, Vector3d* p_moving = nullptr,
                      Vector3d* p_other = nullptr) const;

  /// Whether robot component `component` is checked against the table.
  bool checks_table(int component) const { return against_table_[component]; }
  /// Whether a held object is checked against robot component `component`.
  bool held_checks(int component) const { return held_against_[component]; }

 private:
  /// Visits the pairs the rules check whose boxes lie within `margin` [m]
  /// (after a broad phase over the objects' boxes): component-major, then the
  /// self pairs, then the held part's.
  template <typename Visit>
  void for_each_pair(const CollisionWorld& world, int held, double margin, Visit&& visit) const;

  std::vector<bool> against_table_;
  std::vector<bool> held_against_;
  std::vector<SelfCollisionPair> self_pairs_;  ///< self_collision_pairs(robot, world)
};

/// Refuses a scene whose start is impossible, for every arm alike: a start
/// joint outside its range (at robot.joints[k], with the joint's name and
/// range), the arm penetrating itself at its start joints (at robot.joints,
/// naming the two links and the depth in mm; the pairs self_collision_pairs
/// checks), an object below the table, two objects penetrating each other, or
/// an object inside the robot at its initial joints (fingers fully open).
/// Touching is allowed. Throws InputError naming the scene file, the field
/// and the overlap in mm.
void check_scene_start(const RobotModel& robot, const Scene& scene);

}  // namespace vdt

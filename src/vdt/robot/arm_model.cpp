#include "vdt/robot/arm_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace vdt {

namespace {

Geometry to_geometry(const LinkShape& s) {
  Geometry g;
  g.X_LG = s.X_LG;
  switch (s.kind) {
    case LinkShape::Kind::Box:
      g.shape = Geometry::Shape::Box;
      g.size = s.size;
      break;
    case LinkShape::Kind::Cylinder:
      g.shape = Geometry::Shape::Cylinder;
      g.radius = s.radius;
      g.length = s.length;
      break;
    case LinkShape::Kind::Sphere:
      g.shape = Geometry::Shape::Sphere;
      g.radius = s.radius;
      break;
    case LinkShape::Kind::Mesh:
      g.shape = Geometry::Shape::Mesh;
      g.mesh_path = s.mesh_path;
      g.mesh_scale = s.mesh_scale;
      break;
  }
  return g;
}

// The two prismatic finger joints of a modelled gripper, or none.
std::vector<int> finger_joints(const ArmDescription& arm) {
  std::vector<int> out;
  for (int j : arm.gripper.joints)
    if (arm.joints[j].type == ArmJointType::Prismatic)
      out.push_back(j);
  if (!arm.gripper.modelled || out.size() != 2 ||
      out.size() != arm.gripper.joints.size())
    return {};
  return out;
}

// Links in an order with every parent before its children: the root, then
// each joint's child in the joints' tree order.
std::vector<int> link_order(const ArmDescription& arm) {
  std::vector<int> order{arm.root_link};
  for (const ArmJoint& j : arm.joints)
    order.push_back(j.child_link);
  return order;
}

// The component of `link`, with its joint as the chain, the fingers or fixed.
Component link_component(const ArmDescription& arm, int link, const std::vector<int>& fingers,
                         const std::vector<int>& comp_of_link) {
  const ArmLink& l = arm.links[link];
  Component c;
  c.name = l.name;
  for (const LinkShape& s : l.collision)
    c.geometry.push_back(to_geometry(s));
  if (!l.visual.empty())
    c.color = l.visual.front().rgb;
  if (l.parent_joint < 0)
    return c;
  const ArmJoint& j = arm.joints[l.parent_joint];
  c.parent = comp_of_link[j.parent_link];
  c.X_PL0 = j.X_PJ;
  c.axis = j.axis;
  const auto on_chain = std::find(arm.chain.begin(), arm.chain.end(), l.parent_joint);
  if (on_chain != arm.chain.end()) {
    c.joint = j.type == ArmJointType::Prismatic ? JointType::Prismatic : JointType::Revolute;
    c.joint_index = static_cast<int>(on_chain - arm.chain.begin());
  } else if (std::count(fingers.begin(), fingers.end(), l.parent_joint)) {
    c.joint = JointType::Finger;
  }
  return c;
}

// The chain's limits, names, kinds and speeds.
void copy_chain(const ArmDescription& arm, RobotModel& model) {
  const int n = arm.dof();
  model.lower = Joints(n);
  model.upper = Joints(n);
  model.joint_speed = Joints(n);
  model.home = Joints(n);
  for (int k = 0; k < n; ++k) {
    const ArmJoint& j = arm.joints[arm.chain[k]];
    model.lower[k] = j.lower;
    model.upper[k] = j.upper;
    model.joint_speed[k] = j.max_speed;
    model.joint_names.push_back(j.name);
    model.joint_prismatic.push_back(j.type == ArmJointType::Prismatic);
    // Home: zero, or the nearest limit when zero is outside the range.
    model.home[k] = std::clamp(0.0, j.lower, j.upper);
  }
}

// Two fingers like the RV-M1's at the tool link, closing along T's y.
void add_default_fingers(RobotModel& model) {
  const char* names[2] = {"finger_left", "finger_right"};
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1 : -1;
    Component f;
    f.name = names[side];
    f.parent = model.hand_index;
    f.X_PL0 = make_pose(Vector3d::Zero(), R_tool_link_T());
    f.joint = JointType::Finger;
    f.axis = Vector3d(0, sign, 0);
    Geometry g;
    g.size = Vector3d(kArmFingerLength, kArmFingerThickness, kArmFingerWidth);
    g.X_LG = make_pose(Vector3d(0.5 * kArmFingerLength, sign * 0.5 * kArmFingerThickness, 0));
    f.geometry.push_back(g);
    f.color = Vector3d(0.25, 0.26, 0.28);
    model.finger_index[side] = static_cast<int>(model.components.size());
    model.components.push_back(std::move(f));
  }
}

// How far T lies along the approach (z) from the tool link [m]: the
// fingertips, kArmFingerLength beyond the finger joints (taken at the zero
// pose, in the tool link's frame), or beyond the tool link for the default gripper.
double tip_distance(const RobotModel& model, bool modelled) {
  if (!modelled)
    return kArmFingerLength;
  std::vector<Isometry3d> X_WL(model.components.size());
  for (size_t i = 0; i < model.components.size(); ++i) {
    const Component& c = model.components[i];
    X_WL[i] = c.parent < 0 ? c.X_PL0 : X_WL[c.parent] * c.X_PL0;
  }
  const Isometry3d X_LW = X_WL[model.hand_index].inverse();
  double base = -INFINITY;
  for (int f : model.finger_index)
    base = std::max(base, (X_LW * X_WL[f]).translation().z());
  return base + kArmFingerLength;
}

}  // namespace

Matrix3d R_tool_link_T() {
  Matrix3d R;
  // Columns: T's x, y, z in the tool link's frame.
  R.col(0) = Vector3d::UnitZ();
  R.col(1) = Vector3d::UnitY();
  R.col(2) = -Vector3d::UnitX();
  return R;
}

RobotModel robot_model_from_arm(std::shared_ptr<const ArmDescription> arm_ptr) {
  const ArmDescription& arm = *arm_ptr;
  RobotModel model;
  model.name = arm.name;
  model.source_path = std::filesystem::absolute(arm.source_path).lexically_normal().string();
  model.content_hash = arm.content_hash;
  model.ik = IkKind::Numeric;
  copy_chain(arm, model);
  const std::vector<int> fingers = finger_joints(arm);
  std::vector<int> comp_of_link(arm.links.size(), -1);
  for (int link : link_order(arm)) {
    comp_of_link[link] = static_cast<int>(model.components.size());
    model.components.push_back(link_component(arm, link, fingers, comp_of_link));
    if (model.components.back().joint == JointType::Finger)
      model.finger_index[model.finger_index[0] < 0 ? 0 : 1] = comp_of_link[link];
  }
  model.hand_index = comp_of_link[arm.tool_link];
  if (fingers.empty())
    add_default_fingers(model);
  model.max_opening = arm.gripper.stroke;
  model.finger_speed = arm.gripper.speed;
  model.go_time = arm.gripper.go_time;
  model.grip_force = arm.gripper.force;
  model.X_FT_numeric =
      make_pose(tip_distance(model, !fingers.empty()) * Vector3d::UnitZ(), R_tool_link_T());
  model.arm = std::move(arm_ptr);
  return model;
}

RobotModel load_arm_model(const std::string& path, const UrdfOptions& options) {
  return robot_model_from_arm(std::make_shared<const ArmDescription>(load_urdf_arm(path, options)));
}

Isometry3d tool_link_pose(const RobotModel& model, const Isometry3d& X_WT) {
  return X_WT * model.X_FT().inverse();
}

}  // namespace vdt
